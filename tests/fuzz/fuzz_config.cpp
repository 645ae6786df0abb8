// The server's configuration file (server/config.hpp) and the environment override.
#include "schemas/json_io.hpp"
#include "server/config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {
const char* fake_getenv(const char* name) {
  return std::string_view(name) == "SITUATE_KIOSK_TOKEN" ? "kiosk-from-environment" : nullptr;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace situate;
  auto j = parse_json_text(fuzz::as_text(data, size), "fuzz.config.json");
  if (!j) {
    fuzz::check_error(j.error());
    return 0;
  }
  auto c = server::parse_config(*j, "fuzz.config.json");
  if (!c) {
    fuzz::check_error(c.error());
    return 0;
  }
  server::apply_env_tokens(*c, fake_getenv);
  return 0;
}
