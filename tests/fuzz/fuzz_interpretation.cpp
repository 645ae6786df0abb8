// The interpretation of transcriptions (robot/interpretation.hpp) on raw text, with the
// shipped domain's vocabulary. Understood: every meaning is a ground term that prints and
// parses back to itself. Not understood: there is a question to ask back.
#include "inference/term.hpp"
#include "robot/interpretation.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace situate;
  const Interpretation i = interpret(fuzz::shipped_domain(), fuzz::as_text(data, size));
  if (!i.understood()) {
    if (i.clarification.empty()) {
      std::fprintf(stderr, "fuzz: not understood, and nothing to ask back\n");
      std::abort();
    }
    return 0;
  }
  for (const Term& t : i.meaning) {
    const auto again = parse_term(t.str());
    if (!t.is_ground() || !again || !(*again == t)) {
      std::fprintf(stderr, "fuzz: meaning '%s' is not a ground term that reads back\n",
                   t.str().c_str());
      std::abort();
    }
  }
  return 0;
}
