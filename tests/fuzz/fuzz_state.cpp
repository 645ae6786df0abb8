// State files from outside, read against the shipped domain. A state that parses must
// survive the round trip parse_state(state_to_json(s)) unchanged (state_io.hpp's contract).
#include "schemas/json_io.hpp"
#include "schemas/state_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace situate;
  const Domain& domain = fuzz::shipped_domain();
  auto j = parse_json_text(fuzz::as_text(data, size), "fuzz.state.json");
  if (!j) {
    fuzz::check_error(j.error());
    return 0;
  }
  const auto s = parse_state(*j, domain, "fuzz.state.json");
  if (!s) {
    fuzz::check_error(s.error());
    return 0;
  }
  const auto written = state_to_json(*s);
  const auto again = parse_state(written, domain, "round trip");
  if (!again || state_to_json(*again) != written) {
    std::fprintf(stderr, "fuzz: state does not survive its round trip: %s\n",
                 written.dump().c_str());
    std::abort();
  }
  return 0;
}
