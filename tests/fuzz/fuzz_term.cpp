// The term / expectation parser (inference/term.hpp) on raw text. A term that parses prints
// as text that parses back to the same term.
#include "inference/term.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace situate;
  const auto t = parse_term(fuzz::as_text(data, size));
  if (!t) {
    fuzz::check_error(t.error());
    return 0;
  }
  const std::string printed = t->str();
  const auto again = parse_term(printed);
  if (!again || !(*again == *t)) {
    std::fprintf(stderr, "fuzz: term '%s' does not parse back to itself\n", printed.c_str());
    std::abort();
  }
  return 0;
}
