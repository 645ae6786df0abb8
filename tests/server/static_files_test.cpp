// The built pages as the server serves them: content types, caching, the two entry pages,
// and no way out of the web root (.., %2e%2e, backslashes, absolute paths, NUL, symbolic links).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "server/api.hpp"
#include "tests/server/fake_facade.hpp"

namespace situate::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string header(const HttpResponse& r, const std::string& name) {
  for (const auto& [k, v] : r.headers)
    if (k == name) return v;
  return "";
}

int count_header(const HttpResponse& r, const std::string& name) {
  int n = 0;
  for (const auto& h : r.headers) n += h.first == name ? 1 : 0;
  return n;
}

// A temporary tree: <tmp>/secret.txt beside <tmp>/dist, the web root.
class StaticFilesTest : public ::testing::Test {
 protected:
  StaticFilesTest() {
    std::random_device rd;
    tmp_ = fs::temp_directory_path() /
           ("situate-static-" + std::to_string(rd()) + std::to_string(rd()));
    root_ = tmp_ / "dist";
    write_file(root_ / "index.html", "<!doctype html><title>dashboard</title>");
    write_file(root_ / "kiosk.html", "<!doctype html><title>kiosk</title>");
    write_file(root_ / "assets" / "dashboard-B1x2y3.js", "console.log('dashboard')");
    write_file(root_ / "assets" / "dashboard-B1x2y3.js.map", "{}");
    write_file(root_ / "assets" / "style-Ca9.css", "body{}");
    write_file(root_ / "assets" / "inter-latin.woff2", std::string("wOF2\0\1", 6));
    write_file(root_ / "favicon.svg", "<svg xmlns='http://www.w3.org/2000/svg'/>");
    write_file(root_ / "favicon.ico", "ico");
    write_file(root_ / "robot.png", "\x89PNG");
    write_file(root_ / "manifest.json", "{}");
    write_file(root_ / "docs" / "index.html", "<p>docs</p>");
    write_file(root_ / "noext", "raw");
    write_file(root_ / "empty.txt", "");
    write_file(root_ / ".env", "SECRET=1");
    write_file(tmp_ / "secret.txt", "top secret");
    fs::create_symlink(tmp_ / "secret.txt", root_ / "link.txt");
    api_ = std::make_unique<Api>(app_, config(root_.string()), nullptr);
  }
  ~StaticFilesTest() override {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }

  static ServerConfig config(const std::string& web_root) {
    ServerConfig c;
    c.tokens = {{"operator-token-0123", Role::kOperator, "op"}};
    c.web_root = web_root;
    return c;
  }

  HttpResponse get(const std::string& target, const std::string& method = "GET") const {
    HttpRequest r;
    r.method = method;
    r.target = target;
    r.headers.emplace_back("Host", "127.0.0.1:8080");
    return api_->handle(r);
  }

  // A 404 with the JSON error shape, and nothing of the secret in it.
  void expect_not_found(const std::string& target) const {
    const auto r = get(target);
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_EQ(r.content_type, "application/json") << target;
    const json j = json::parse(r.body, nullptr, false);
    ASSERT_TRUE(j.is_object() && j.contains("error")) << target << ": " << r.body;
    EXPECT_EQ(j["error"]["code"], "not_found") << target;
    EXPECT_EQ(r.body.find("top secret"), std::string::npos) << target;
    EXPECT_EQ(header(r, "Cache-Control"), "no-store") << target;
  }

  fs::path tmp_, root_;
  testing::FakeFacade app_;
  std::unique_ptr<Api> api_;
};

TEST_F(StaticFilesTest, RootIsTheDashboard) {
  const auto r = get("/");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body, "<!doctype html><title>dashboard</title>");
  EXPECT_EQ(r.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(get("/index.html").body, r.body);
  EXPECT_EQ(get("/?token=x").body, r.body);
}

TEST_F(StaticFilesTest, KioskIsItsOwnPage) {
  for (const char* t : {"/kiosk", "/kiosk/", "/kiosk?lang=en", "/kiosk.html"}) {
    const auto r = get(t);
    ASSERT_EQ(r.status, 200) << t;
    EXPECT_EQ(r.body, "<!doctype html><title>kiosk</title>") << t;
    EXPECT_EQ(r.content_type, "text/html; charset=utf-8") << t;
  }
}

TEST_F(StaticFilesTest, KioskMayLiveInItsOwnFolder) {
  fs::remove(root_ / "kiosk.html");
  write_file(root_ / "kiosk" / "index.html", "<p>kiosk folder</p>");
  for (const char* t : {"/kiosk", "/kiosk/", "/kiosk/index.html"}) {
    const auto r = get(t);
    EXPECT_EQ(r.status, 200) << t;
    EXPECT_EQ(r.body, "<p>kiosk folder</p>") << t;
  }
}

TEST_F(StaticFilesTest, ContentTypesByExtension) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/assets/dashboard-B1x2y3.js", "text/javascript; charset=utf-8"},
      {"/assets/dashboard-B1x2y3.js.map", "application/json"},
      {"/assets/style-Ca9.css", "text/css; charset=utf-8"},
      {"/assets/inter-latin.woff2", "font/woff2"},
      {"/favicon.svg", "image/svg+xml"},
      {"/favicon.ico", "image/x-icon"},
      {"/robot.png", "image/png"},
      {"/manifest.json", "application/json"},
      {"/noext", "application/octet-stream"},
  };
  for (const auto& [target, type] : cases) {
    const auto r = get(target);
    EXPECT_EQ(r.status, 200) << target;
    EXPECT_EQ(r.content_type, type) << target;
    EXPECT_EQ(header(r, "X-Content-Type-Options"), "nosniff") << target;
  }
  EXPECT_EQ(get("/assets/inter-latin.woff2").body,
            std::string("wOF2\0\1", 6));  // bytes as they are
  const auto empty = get("/empty.txt");
  EXPECT_EQ(empty.status, 200);
  EXPECT_EQ(empty.body, "");
}

TEST_F(StaticFilesTest, HashedAssetsAreImmutablePagesAreRevalidated) {
  for (const char* t : {"/assets/dashboard-B1x2y3.js", "/assets/style-Ca9.css"}) {
    const auto r = get(t);
    EXPECT_EQ(header(r, "Cache-Control"), "public, max-age=31536000, immutable") << t;
    EXPECT_EQ(count_header(r, "Cache-Control"), 1) << t;
  }
  for (const char* t : {"/", "/kiosk", "/favicon.svg", "/docs/"}) {
    const auto r = get(t);
    EXPECT_EQ(header(r, "Cache-Control"), "no-cache") << t;
    EXPECT_EQ(count_header(r, "Cache-Control"), 1) << t;
  }
  // The API's answers stay uncached.
  EXPECT_EQ(header(get("/api/v1/health"), "Cache-Control"), "no-store");
}

TEST_F(StaticFilesTest, AFolderMeansItsIndex) {
  const auto r = get("/docs/");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body, "<p>docs</p>");
  expect_not_found("/docs");  // a folder is not a file
  expect_not_found("/assets");
}

TEST_F(StaticFilesTest, MissingFilesAreJson404) {
  expect_not_found("/nothing.html");
  expect_not_found("/assets/gone-123.js");
  expect_not_found("/kiosk/extra");
}

TEST_F(StaticFilesTest, NoWayOutOfTheRoot) {
  for (const char* t : {"/../secret.txt",
                        "/assets/../../secret.txt",
                        "/%2e%2e/secret.txt",
                        "/%2E%2E/secret.txt",
                        "/assets/%2e%2e/%2e%2e/secret.txt",
                        "/.%2e/secret.txt",
                        "/%2e%2e%2fsecret.txt",
                        "/..%5csecret.txt",
                        "/..\\secret.txt",
                        "/assets\\..\\..\\secret.txt",
                        "/./index.html",
                        "/index.html%00.png",
                        "/%00",
                        "/a%0ab",
                        "/%zz",
                        "/index.html%",
                        "/index.html%2",
                        "/.env",
                        "/%2eenv",
                        "/link.txt"}) {
    expect_not_found(t);
  }
  // An absolute path is taken inside the root, never as the file system's.
  expect_not_found((tmp_ / "secret.txt").string());
  expect_not_found("//" + (tmp_ / "secret.txt").string());
  expect_not_found("/%2F" + (tmp_ / "secret.txt").string().substr(1));
  EXPECT_EQ(get("//index.html").status, 200);  // doubled slashes are only slashes
}

TEST_F(StaticFilesTest, HeadIsServedLikeGet) {
  const auto r = get("/kiosk", "HEAD");
  EXPECT_EQ(r.status, 200);  // the socket layer drops the body and keeps its length
  EXPECT_EQ(r.content_type, "text/html; charset=utf-8");
}

TEST_F(StaticFilesTest, OtherMethodsFindNothing) {
  EXPECT_EQ(get("/", "POST").status, 404);
  EXPECT_EQ(get("/index.html", "DELETE").status, 404);
}

TEST_F(StaticFilesTest, UnbuiltPagesSaySo) {
  Api api(app_, config((tmp_ / "not-built").string()), nullptr);
  HttpRequest r;
  r.method = "GET";
  r.target = "/";
  const auto res = api.handle(r);
  EXPECT_EQ(res.status, 404);
  EXPECT_NE(res.body.find("make web"), std::string::npos) << res.body;
}

TEST_F(StaticFilesTest, NoWebRootServesNothing) {
  Api api(app_, config(""), nullptr);
  HttpRequest r;
  r.method = "GET";
  r.target = "/";
  EXPECT_EQ(api.handle(r).status, 404);
}

}  // namespace
}  // namespace situate::server
