// Domain files from outside: JSON text -> parse_json_text -> parse_domain (schema, terms,
// references, immediately_after cycles). Either a Domain or an Error; nothing else.
#include "schemas/json_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace situate;
  auto j = parse_json_text(fuzz::as_text(data, size), "fuzz.domain.json");
  if (!j) {
    fuzz::check_error(j.error());
    return 0;
  }
  const auto d = parse_domain(*j, "fuzz.domain.json");
  if (!d) fuzz::check_error(d.error());
  return 0;
}
