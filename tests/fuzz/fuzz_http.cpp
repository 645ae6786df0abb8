// The HTTP request handler (server/api.hpp) on requests built from the fuzz input:
//   METHOD TARGET\n  then  Name: value\n  lines up to an empty line, then the body.
// The Api runs against the test FakeFacade, with two known tokens and a web root in a
// temporary folder whose parent holds a secret file: a response that contains the secret has
// escaped the web root. Every error answer must be the JSON error shape.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/api.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/server/fake_facade.hpp"

namespace {

using namespace situate::server;

constexpr const char* kSecret = "SITUATE-FUZZ-SECRET-OUTSIDE-THE-WEB-ROOT";

struct Fixture {
  std::filesystem::path base;
  std::filesystem::path root;
  testing::FakeFacade app;
  std::unique_ptr<Api> api;

  Fixture() {
    char dir[] = "/tmp/situate-fuzz-http-XXXXXX";
    if (mkdtemp(dir) == nullptr) std::abort();
    base = dir;
    root = base / "web";
    std::filesystem::create_directories(root / "kiosk");
    std::ofstream(base / "secret.txt") << kSecret;
    std::ofstream(root / "index.html") << "<!doctype html><title>situate</title>";
    std::ofstream(root / "kiosk" / "index.html") << "<!doctype html><title>kiosk</title>";
    std::ofstream(root / "app.js") << "console.log('situate');";
    ServerConfig c;
    c.tokens = {{"operator-token-0123", Role::kOperator, "op"},
                {"kiosk-token-4567", Role::kKiosk, "kiosk"}};
    c.allowed_origins = {"http://dashboard.example"};
    c.limits.body_bytes = 1024;
    c.web_root = root.string();
    api = std::make_unique<Api>(app, c, nullptr);
  }
  ~Fixture() {
    std::error_code ignored;
    std::filesystem::remove_all(base, ignored);
  }
};

std::string_view next_line(std::string_view& in) {
  const auto nl = in.find('\n');
  std::string_view line = in.substr(0, nl);
  in = nl == std::string_view::npos ? std::string_view{} : in.substr(nl + 1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

HttpRequest request_from(std::string_view in) {
  HttpRequest r;
  const std::string_view first = next_line(in);
  const auto space = first.find(' ');
  r.method = std::string(first.substr(0, space));
  if (space != std::string_view::npos) r.target = std::string(first.substr(space + 1));
  while (!in.empty()) {
    const std::string_view line = next_line(in);
    if (line.empty()) break;
    const auto colon = line.find(':');
    std::string_view value =
        colon == std::string_view::npos ? std::string_view{} : line.substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
    r.headers.emplace_back(std::string(line.substr(0, colon)), std::string(value));
  }
  r.body = std::string(in);
  return r;
}

// `echoed`: the request itself carries the secret's text (the fuzzer learns it from the
// comparison), so an error message quoting the path may contain it without any file read.
void check(const HttpResponse& r, bool echoed) {
  if (!echoed && r.body.find(kSecret) != std::string::npos) {
    std::fprintf(stderr, "fuzz: a response served a file outside the web root\n");
    std::abort();
  }
  if (r.status >= 400 && r.content_type == "application/json") {
    const auto j = nlohmann::json::parse(r.body, nullptr, false);
    if (j.is_discarded() || !j.contains("error") || !j["error"].contains("code") ||
        !j["error"]["code"].is_string() || !j["error"].contains("message") ||
        !j["error"]["message"].is_string()) {
      std::fprintf(stderr, "fuzz: status %d without the JSON error shape: %s\n", r.status,
                   r.body.c_str());
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture fixture;
  const std::string_view input = situate::fuzz::as_text(data, size);
  const HttpRequest req = request_from(input);
  const bool echoed = input.find(kSecret) != std::string_view::npos;
  check(fixture.api->handle(req), echoed);
  if (const auto denied = fixture.api->authorize_stream(req)) check(*denied, echoed);
  fixture.app.calls.clear();
  return 0;
}
