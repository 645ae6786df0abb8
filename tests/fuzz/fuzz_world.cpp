// The simulator's world files, read against the shipped domain; a world that parses must
// also build a SimWorld (what situate-sim does next with it).
#include "robot/sim/world.hpp"
#include "schemas/json_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace situate;
  const Domain& domain = fuzz::shipped_domain();
  auto j = parse_json_text(fuzz::as_text(data, size), "fuzz.world.json");
  if (!j) {
    fuzz::check_error(j.error());
    return 0;
  }
  auto w = sim::parse_world(*j, domain, "fuzz.world.json");
  if (!w) {
    fuzz::check_error(w.error());
    return 0;
  }
  sim::SimWorld world(domain, std::move(w).value());
  return 0;
}
