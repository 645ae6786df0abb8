// The request handler without sockets: every endpoint, every role, bad tokens, bad bodies,
// and the JSON errors (401, 403, 404, 405, 413, 400 with where it failed).
#include "server/api.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server/metrics.hpp"
#include "server/openapi.hpp"
#include "server/version.hpp"
#include "tests/server/fake_facade.hpp"

namespace situate::server {
namespace {

using nlohmann::json;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

constexpr const char* kOperator = "operator-token-0123";
constexpr const char* kKiosk = "kiosk-token-4567";

class ApiTest : public ::testing::Test {
 protected:
  ApiTest() : api_(app_, config(), &metrics_) {}

  static ServerConfig config() {
    ServerConfig c;
    c.tokens = {{kOperator, Role::kOperator, "op"}, {kKiosk, Role::kKiosk, "kiosk"}};
    c.allowed_origins = {"http://dashboard.example"};
    c.limits.body_bytes = 1024;
    c.web_root = "";
    return c;
  }

  HttpResponse call(const std::string& method, const std::string& target,
                    const char* token = nullptr, const std::string& body = "",
                    std::vector<std::pair<std::string, std::string>> headers = {}) {
    HttpRequest r;
    r.method = method;
    r.target = target;
    r.headers = std::move(headers);
    r.headers.emplace_back("Host", "127.0.0.1:8080");
    if (token) r.headers.emplace_back("Authorization", std::string("Bearer ") + token);
    r.body = body;
    return api_.handle(r);
  }

  static json body(const HttpResponse& r) { return json::parse(r.body); }
  static std::string code(const HttpResponse& r) {
    return body(r)["error"]["code"].get<std::string>();
  }

  testing::FakeFacade app_;
  Metrics metrics_;
  Api api_;
};

// Every error body is {"error":{"code":..,"message":..}}.
void expect_error_shape(const HttpResponse& r) {
  const json j = json::parse(r.body);
  ASSERT_TRUE(j.contains("error")) << r.body;
  EXPECT_TRUE(j["error"]["code"].is_string()) << r.body;
  EXPECT_TRUE(j["error"]["message"].is_string()) << r.body;
  EXPECT_EQ(r.content_type, "application/json");
}

TEST_F(ApiTest, HealthNeedsNoToken) {
  const auto r = call("GET", "/api/v1/health");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(body(r)["status"], "ok");
}

// The access log is a debug line per request, with the path but never the query (a stream's
// token travels there); at info level nothing is written.
TEST_F(ApiTest, AccessLogAtDebugLevelNamesThePathNotTheQuery) {
  std::ostringstream out;
  const auto before = spdlog::default_logger();
  auto logger = std::make_shared<spdlog::logger>(
      "test", std::make_shared<spdlog::sinks::ostream_sink_st>(out));
  logger->set_pattern("%l %v");
  spdlog::set_default_logger(logger);
  logger->set_level(spdlog::level::info);
  call("GET", "/api/v1/health");
  EXPECT_EQ(out.str(), "");
  logger->set_level(spdlog::level::debug);
  call("GET", "/api/v1/health?token=secret-in-query");
  call("DELETE", "/api/v1/orders", kKiosk);
  spdlog::set_default_logger(before);
  const std::string log = out.str();
  EXPECT_THAT(log, HasSubstr("debug access: - GET /api/v1/health 200 "));
  EXPECT_THAT(log, HasSubstr("DELETE /api/v1/orders 405 "));
  EXPECT_THAT(log, Not(HasSubstr("secret-in-query")));
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 2) << log;
}

TEST_F(ApiTest, OpenApiIsServedAndNamesEveryRoute) {
  const auto r = call("GET", "/api/v1/openapi.json");
  ASSERT_EQ(r.status, 200);
  const json doc = body(r);
  EXPECT_EQ(doc["openapi"], "3.0.3");
  for (const char* p : {"/api/v1/health", "/api/v1/state", "/api/v1/orders", "/api/v1/orders/{id}",
                        "/api/v1/reports", "/api/v1/cycles", "/api/v1/cycles/{id}", "/api/v1/help",
                        "/api/v1/help/{id}/answer", "/api/v1/openapi.json", "/metrics",
                        "/api/v1/stream", "/api/v1/task", "/api/v1/world", "/api/v1/reset",
                        "/api/v1/emergency-stop", "/api/v1/domain"})
    EXPECT_TRUE(doc["paths"].contains(p)) << p;
}

TEST_F(ApiTest, EveryRefInTheOpenApiDocumentResolves) {
  const json& doc = openapi_document();
  std::vector<std::string> refs;
  std::function<void(const json&)> walk = [&](const json& j) {
    if (j.is_object()) {
      for (const auto& [k, v] : j.items()) {
        if (k == "$ref" && v.is_string()) refs.push_back(v.get<std::string>());
        walk(v);
      }
    } else if (j.is_array()) {
      for (const auto& v : j) walk(v);
    }
  };
  walk(doc);
  ASSERT_FALSE(refs.empty());
  for (const auto& ref : refs) {
    ASSERT_EQ(ref.rfind("#/", 0), 0u) << ref;
    EXPECT_NO_THROW(doc.at(json::json_pointer(ref.substr(1)))) << ref;
  }
}

// One version, the CMake project's: in the OpenAPI document and on the command line.
TEST(Version, TheDocumentTellsTheProjectsVersion) {
  EXPECT_EQ(openapi_document()["info"]["version"], std::string(kVersion));
  EXPECT_THAT(std::string(kVersion), ::testing::MatchesRegex("[0-9]+\\.[0-9]+\\.[0-9]+"));
}

TEST_F(ApiTest, MetricsAreThePrometheusTextFormat) {
  call("GET", "/api/v1/health");
  const auto r = call("GET", "/metrics");
  ASSERT_EQ(r.status, 200);
  EXPECT_THAT(r.content_type, HasSubstr("text/plain"));
  EXPECT_THAT(r.body, HasSubstr("situate_http_requests_total{"));
  EXPECT_THAT(r.body, HasSubstr("route=\"/api/v1/health\""));
  EXPECT_THAT(r.body, HasSubstr("situate_http_request_duration_seconds_bucket"));
}

// A client cannot grow the metrics: invented methods and paths add no series.
TEST_F(ApiTest, InventedMethodsAndPathsMakeNoNewSeries) {
  call("FOO0", "/api/v1/health");
  call("GET", "/api/v1/nothing-0");
  call("GET", "/metrics");  // its own series, once
  const std::string before = call("GET", "/metrics").body;
  for (int i = 1; i <= 1000; ++i) {
    call("FOO" + std::to_string(i), "/api/v1/health");
    call("GET", "/api/v1/nothing-" + std::to_string(i));
  }
  const std::string text = call("GET", "/metrics").body;
  EXPECT_THAT(text, ::testing::Not(HasSubstr("FOO")));
  EXPECT_THAT(text, HasSubstr("method=\"other\""));
  // The same series: only the counts differ.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'),
            std::count(before.begin(), before.end(), '\n'))
      << text;
}

TEST_F(ApiTest, MetricsLabelRoutesByTemplateNotPath) {
  call("GET", "/api/v1/orders/1", kOperator);
  call("GET", "/api/v1/orders/2", kOperator);
  const auto text = call("GET", "/metrics").body;
  EXPECT_THAT(text, HasSubstr("route=\"/api/v1/orders/{id}\""));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("route=\"/api/v1/orders/1\"")));
}

TEST_F(ApiTest, MissingTokenIs401) {
  for (const char* t : {"/api/v1/state", "/api/v1/orders", "/api/v1/cycles", "/api/v1/help",
                        "/api/v1/task", "/api/v1/world", "/api/v1/domain"}) {
    const auto r = call("GET", t);
    EXPECT_EQ(r.status, 401) << t;
    expect_error_shape(r);
    EXPECT_EQ(code(r), "unauthorized");
  }
  EXPECT_EQ(call("POST", "/api/v1/orders", nullptr, R"({"item":"soda"})").status, 401);
  EXPECT_THAT(app_.calls, IsEmpty());
}

TEST_F(ApiTest, WrongTokenIs401) {
  const auto r = call("GET", "/api/v1/state", "not-a-token");
  EXPECT_EQ(r.status, 401);
  expect_error_shape(r);
  // A prefix or an extension of a real token is wrong too.
  EXPECT_EQ(call("GET", "/api/v1/state", "operator-token-012").status, 401);
  EXPECT_EQ(call("GET", "/api/v1/state", "operator-token-01234").status, 401);
}

TEST_F(ApiTest, MalformedAuthorizationIs401) {
  const auto r = call("GET", "/api/v1/state", nullptr, "",
                      {{"Authorization", std::string("Basic ") + kOperator}});
  EXPECT_EQ(r.status, 401);
  EXPECT_THAT(body(r)["error"]["message"].get<std::string>(), HasSubstr("Bearer"));
}

TEST_F(ApiTest, KioskMayNotUseOperatorEndpoints) {
  const std::vector<std::pair<std::string, std::string>> routes = {
      {"GET", "/api/v1/state"},         {"GET", "/api/v1/task"},
      {"GET", "/api/v1/world"},         {"POST", "/api/v1/reports"},
      {"GET", "/api/v1/cycles"},        {"GET", "/api/v1/cycles/3"},
      {"GET", "/api/v1/help"},          {"POST", "/api/v1/help/1/answer"},
      {"POST", "/api/v1/reset"},        {"POST", "/api/v1/emergency-stop"},
      {"POST", "/api/v1/cycles/cancel"}};
  for (const auto& [m, t] : routes) {
    const auto r = call(m, t, kKiosk, "{}");
    EXPECT_EQ(r.status, 403) << m << " " << t;
    expect_error_shape(r);
    EXPECT_EQ(code(r), "forbidden");
  }
  EXPECT_THAT(app_.calls, IsEmpty());
}

TEST_F(ApiTest, OperatorReadsState) {
  const auto r = call("GET", "/api/v1/state", kOperator);
  ASSERT_EQ(r.status, 200);
  const json j = body(r);
  for (const char* k : {"robot", "beliefs", "observations", "situation", "emotion"})
    EXPECT_TRUE(j.contains(k)) << k;
}

TEST_F(ApiTest, OperatorReadsTaskAndWorld) {
  EXPECT_EQ(body(call("GET", "/api/v1/task", kOperator))["current"]["situation"], "wait");
  EXPECT_TRUE(body(call("GET", "/api/v1/world", kOperator)).contains("believed"));
}

// The pages follow the domain: the kiosk reads its catalogue, the dashboard its places.
TEST_F(ApiTest, KioskAndOperatorReadTheDomain) {
  for (const char* token : {kKiosk, kOperator}) {
    const auto r = call("GET", "/api/v1/domain", token);
    ASSERT_EQ(r.status, 200) << token;
    EXPECT_EQ(r.content_type, "application/json");
    const json j = body(r);
    EXPECT_EQ(j["home"], "till");
    EXPECT_EQ(j["catalogue"][0]["label"], "Tomato soup");
  }
  EXPECT_EQ(call("GET", "/api/v1/domain", "not-a-token").status, 401);
  const auto foreign =
      call("GET", "/api/v1/domain", kKiosk, "", {{"Origin", "http://evil.example"}});
  EXPECT_EQ(foreign.status, 403);
  EXPECT_EQ(code(foreign), "forbidden_origin");
  const auto post = call("POST", "/api/v1/domain", kOperator, "{}");
  EXPECT_EQ(post.status, 405);
  expect_error_shape(post);
  bool allow_get = false;
  for (const auto& [k, v] : post.headers) allow_get = allow_get || (k == "Allow" && v == "GET");
  EXPECT_TRUE(allow_get);
  EXPECT_THAT(call("GET", "/metrics").body, HasSubstr("route=\"/api/v1/domain\""));
  EXPECT_THAT(app_.calls, IsEmpty());  // a read of what never changes
}

TEST_F(ApiTest, KioskPlacesAnOrder) {
  const auto r = call("POST", "/api/v1/orders", kKiosk, R"({"item":"soda"})");
  EXPECT_EQ(r.status, 202);
  EXPECT_EQ(body(r)["id"], 7);
  EXPECT_EQ(body(r)["status"], "accepted");
  EXPECT_THAT(app_.calls, ElementsAre("order soda kiosk kiosk"));
}

TEST_F(ApiTest, OperatorPlacesAnOrder) {
  EXPECT_EQ(call("POST", "/api/v1/orders", kOperator, R"({"item":"beer"})").status, 202);
  EXPECT_THAT(app_.calls, ElementsAre("order beer operator op"));
}

TEST_F(ApiTest, OrderBodiesAreChecked) {
  struct Case {
    std::string body, code, pointer;
  };
  for (const auto& c : std::vector<Case>{
           {"", "bad_request", ""},
           {"{", "invalid_json", ""},
           {"[1,2]", "bad_request", ""},
           {R"({"item":3})", "bad_request", "/item"},
           {R"({})", "bad_request", ""},  // the object lacks 'item'; the message names it
           {R"({"item":"soda","qty":2})", "bad_request", "/qty"},
           {R"({"item":"Soda Pop"})", "bad_request", "/item"},
           {R"({"item":"caviar"})", "unknown_item", "/item"}}) {
    const auto r = call("POST", "/api/v1/orders", kKiosk, c.body);
    EXPECT_EQ(r.status, 400) << c.body;
    expect_error_shape(r);
    EXPECT_EQ(code(r), c.code) << c.body;
    if (!c.pointer.empty()) {
      EXPECT_EQ(body(r)["error"]["pointer"], c.pointer) << c.body;
    }
  }
}

TEST_F(ApiTest, MalformedJsonSaysWhereItFailed) {
  const auto r = call("POST", "/api/v1/orders", kKiosk, "{\"item\": \"soda\",\n  oops}");
  ASSERT_EQ(r.status, 400);
  const std::string m = body(r)["error"]["message"];
  EXPECT_THAT(m, HasSubstr("request body"));
  EXPECT_THAT(m, HasSubstr("line 2"));
}

// {"item":"soda","item":"beer"} would order a beer without a word: refused, with the pointer.
TEST_F(ApiTest, AKeyGivenTwiceIsRefused) {
  const auto r = call("POST", "/api/v1/orders", kKiosk, R"({"item": "soda", "item": "beer"})");
  ASSERT_EQ(r.status, 400);
  EXPECT_EQ(body(r)["error"]["pointer"], "/item");
  EXPECT_THAT(body(r)["error"]["message"].get<std::string>(), HasSubstr("given twice"));
  EXPECT_THAT(app_.calls, ::testing::Not(::testing::Contains(::testing::StartsWith("order"))));
}

TEST_F(ApiTest, OversizedBodyIs413) {
  const auto r =
      call("POST", "/api/v1/orders", kKiosk, R"({"item":")" + std::string(2000, 'a') + "\"}");
  EXPECT_EQ(r.status, 413);
  expect_error_shape(r);
  EXPECT_EQ(code(r), "payload_too_large");
}

// Each kiosk reads its own orders only (by the token's name): another kiosk's or an
// operator's order is absent for it (404, so ids cannot be probed); operators read all.
TEST_F(ApiTest, AKioskReadsItsOwnOrdersOnly) {
  EXPECT_EQ(call("GET", "/api/v1/orders/1", kKiosk).status, 200);
  for (const char* other : {"/api/v1/orders/2", "/api/v1/orders/3"}) {
    const auto r = call("GET", other, kKiosk);
    EXPECT_EQ(r.status, 404) << other;
    expect_error_shape(r);
    EXPECT_EQ(call("GET", other, kOperator).status, 200) << other;
  }
  const auto list = body(call("GET", "/api/v1/orders", kKiosk));
  ASSERT_EQ(list["orders"].size(), 1u);
  EXPECT_EQ(list["orders"][0]["id"], 1);
  EXPECT_EQ(body(call("GET", "/api/v1/orders", kOperator))["orders"].size(), 3u);
}

TEST_F(ApiTest, OrderIdsAreChecked) {
  EXPECT_EQ(call("GET", "/api/v1/orders/99", kOperator).status, 404);
  for (const char* t :
       {"/api/v1/orders/abc", "/api/v1/orders/0", "/api/v1/orders/-1", "/api/v1/orders/1x"}) {
    const auto r = call("GET", t, kOperator);
    EXPECT_EQ(r.status, 404) << t;
    expect_error_shape(r);
  }
}

TEST_F(ApiTest, OrderListQueryIsChecked) {
  EXPECT_EQ(call("GET", "/api/v1/orders?status=delivered&limit=5", kOperator).status, 200);
  EXPECT_THAT(app_.calls, ElementsAre("list_orders delivered 5"));
  EXPECT_EQ(call("GET", "/api/v1/orders?limit=0", kOperator).status, 400);
  EXPECT_EQ(call("GET", "/api/v1/orders?limit=x", kOperator).status, 400);
}

TEST_F(ApiTest, Reports) {
  EXPECT_EQ(
      call("POST", "/api/v1/reports", kOperator, R"({"item":"soda","location":"shelf1"})").status,
      202);
  EXPECT_EQ(
      call(
          "POST", "/api/v1/reports", kOperator,
          R"({"placed":[{"item":"soda","location":"shelf1"},{"item":"soup","location":"shelf2"}]})")
          .status,
      202);
  EXPECT_THAT(app_.calls, ElementsAre("report soda@shelf1", "report soda@shelf1 soup@shelf2"));
  const auto r = call("POST", "/api/v1/reports", kOperator,
                      R"({"placed":[{"item":"soda","location":"shelf1"},{"item":"soup"}]})");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(body(r)["error"]["pointer"], "/placed/1");
  EXPECT_THAT(body(r)["error"]["message"].get<std::string>(),
              HasSubstr("missing required property 'location'"));
  EXPECT_EQ(call("POST", "/api/v1/reports", kOperator, R"({"placed":[]})").status, 400);
  EXPECT_EQ(call("POST", "/api/v1/reports", kOperator, R"({"item":"soda"})").status, 400);
}

TEST_F(ApiTest, Cycles) {
  EXPECT_EQ(call("GET", "/api/v1/cycles?limit=10&before=5&run=2", kOperator).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/cycles/3", kOperator).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/cycles/4", kOperator).status, 404);
  EXPECT_THAT(app_.calls, ElementsAre("cycles 10 5 2", "cycle 3", "cycle 4"));
  EXPECT_EQ(call("GET", "/api/v1/cycles?limit=501", kOperator).status, 400);
  EXPECT_EQ(call("GET", "/api/v1/cycles?before=-3", kOperator).status, 400);
}

TEST_F(ApiTest, ARunIsExportedAsJsonOrMcap) {
  const auto j = call("GET", "/api/v1/runs/2/export", kOperator);
  EXPECT_EQ(j.status, 200);
  EXPECT_EQ(j.content_type, "application/json");
  EXPECT_EQ(body(j)["run"]["id"], 2);
  EXPECT_THAT(j.headers,
              ::testing::Contains(std::pair<std::string, std::string>(
                  "Content-Disposition", "attachment; filename=\"situate-run-2.json\"")));
  const auto m = call("GET", "/api/v1/runs/2/export?format=mcap", kOperator);
  EXPECT_EQ(m.status, 200);
  EXPECT_EQ(m.content_type, "application/octet-stream");
  EXPECT_EQ(m.body.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_THAT(m.headers,
              ::testing::Contains(std::pair<std::string, std::string>(
                  "Content-Disposition", "attachment; filename=\"situate-run-2.mcap\"")));
  EXPECT_THAT(app_.calls, ElementsAre("export 2", "export 2"));

  const auto missing = call("GET", "/api/v1/runs/3/export?format=mcap", kOperator);
  EXPECT_EQ(missing.status, 404);
  expect_error_shape(missing);
  const auto bad = call("GET", "/api/v1/runs/2/export?format=xml", kOperator);
  EXPECT_EQ(bad.status, 400);
  expect_error_shape(bad);
  EXPECT_EQ(call("GET", "/api/v1/runs/x/export", kOperator).status, 404);
  EXPECT_EQ(call("GET", "/api/v1/runs/2/export", kKiosk).status, 403);
  EXPECT_EQ(call("GET", "/api/v1/runs/2/export").status, 401);
}

TEST_F(ApiTest, Help) {
  EXPECT_EQ(call("GET", "/api/v1/help?status=pending", kOperator).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/help?status=bogus", kOperator).status, 400);
  EXPECT_EQ(
      call("POST", "/api/v1/help/4/answer", kOperator, R"j({"answer":"at(soda,shelf3)"})j").status,
      200);
  EXPECT_EQ(call("POST", "/api/v1/help/4/answer", kOperator, R"({"answer":"give_up"})").status,
            200);
  EXPECT_THAT(app_.calls,
              ElementsAre("help pending", "answer 4 at(soda,shelf3)", "answer 4 give_up"));
  for (const char* b :
       {R"j({"answer":"at(soda,"})j", R"j({"answer":"at(X,shelf3)"})j", R"({"answer":7})"}) {
    const auto r = call("POST", "/api/v1/help/4/answer", kOperator, b);
    EXPECT_EQ(r.status, 400) << b;
    EXPECT_EQ(body(r)["error"]["pointer"], "/answer") << b;
  }
  const auto none = call("POST", "/api/v1/help/4/answer", kOperator, R"({})");
  EXPECT_EQ(none.status, 400);
  EXPECT_THAT(body(none)["error"]["message"].get<std::string>(),
              HasSubstr("missing required property 'answer'"));
}

TEST_F(ApiTest, ResetAndEmergencyStop) {
  EXPECT_EQ(call("POST", "/api/v1/reset", kOperator, R"({"world":"paper"})").status, 202);
  EXPECT_EQ(call("POST", "/api/v1/reset", kOperator).status, 202);  // the default world
  EXPECT_EQ(call("POST", "/api/v1/reset", kOperator, R"({"world":"atlantis"})").status, 404);
  EXPECT_EQ(call("POST", "/api/v1/reset", kOperator, R"({"world":"../../etc/passwd"})").status,
            400);
  EXPECT_EQ(call("POST", "/api/v1/emergency-stop", kOperator).status, 200);
  EXPECT_EQ(call("POST", "/api/v1/emergency-stop", kOperator, R"({"engaged":false})").status, 200);
  EXPECT_EQ(call("POST", "/api/v1/emergency-stop", kOperator, R"({"engaged":"yes"})").status, 400);
  EXPECT_THAT(app_.calls,
              ElementsAre("reset paper", "reset paper", "reset atlantis", "estop on", "estop off"));
}

TEST_F(ApiTest, UnknownRoutesAre404) {
  for (const char* t : {"/api/v1/nothing", "/api/v2/state", "/api/v1/orders/1/extra", "/nope"}) {
    const auto r = call("GET", t, kOperator);
    EXPECT_EQ(r.status, 404) << t;
    expect_error_shape(r);
    EXPECT_EQ(code(r), "not_found");
  }
  EXPECT_EQ(call("DELETE", "/api/v1/nothing", kOperator).status, 404);
}

TEST_F(ApiTest, WrongMethodsAre405WithAllow) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"DELETE", "/api/v1/orders"}, {"POST", "/api/v1/state"},  {"PUT", "/api/v1/orders/1"},
      {"GET", "/api/v1/reports"},   {"POST", "/api/v1/health"}, {"GET", "/api/v1/help/1/answer"},
      {"POST", "/metrics"},         {"GET", "/api/v1/reset"}};
  for (const auto& [m, t] : cases) {
    const auto r = call(m, t, kOperator);
    EXPECT_EQ(r.status, 405) << m << " " << t;
    expect_error_shape(r);
    bool has_allow = false;
    for (const auto& [k, v] : r.headers) has_allow = has_allow || k == "Allow";
    EXPECT_TRUE(has_allow) << m << " " << t;
  }
}

TEST_F(ApiTest, ForeignOriginsAreRefused) {
  const auto bad = call("GET", "/api/v1/state", kOperator, "", {{"Origin", "http://evil.example"}});
  EXPECT_EQ(bad.status, 403);
  EXPECT_EQ(code(bad), "forbidden_origin");
  EXPECT_EQ(
      call("GET", "/api/v1/state", kOperator, "", {{"Origin", "http://127.0.0.1:8080"}}).status,
      200);  // same origin
  EXPECT_EQ(
      call("GET", "/api/v1/state", kOperator, "", {{"Origin", "http://dashboard.example"}}).status,
      200);
}

// DNS rebinding: a page whose name was made to resolve to the robot sends its own name in
// Host (and in Origin, so the same-origin rule alone would let it in).
TEST_F(ApiTest, ForeignHostsAreRefused) {
  auto with_host = [&](const std::string& host, const std::string& origin = "") {
    HttpRequest r;
    r.method = "GET";
    r.target = "/api/v1/state";
    r.headers = {{"Host", host}, {"Authorization", std::string("Bearer ") + kOperator}};
    if (!origin.empty()) r.headers.emplace_back("Origin", origin);
    return api_.handle(r);
  };
  const auto rebound = with_host("evil.example:8080", "http://evil.example:8080");
  EXPECT_EQ(rebound.status, 403);
  EXPECT_EQ(code(rebound), "forbidden_host");
  EXPECT_NE(body(rebound)["error"]["message"].get<std::string>().find("allowed_hosts"),
            std::string::npos);
  EXPECT_EQ(with_host("evil.example").status, 403);  // without an Origin too (a script's fetch)
  EXPECT_EQ(with_host("127.0.0.1:8080").status, 200);
  EXPECT_EQ(with_host("[::1]:8080").status, 200);
  EXPECT_EQ(with_host("192.168.1.20").status, 200);  // an address cannot be rebound
  EXPECT_EQ(with_host("LOCALHOST:8080").status, 200);
  EXPECT_EQ(with_host("dashboard.localhost").status, 200);
  EXPECT_EQ(with_host("[::1]:8080", "http://[::1]:8080").status, 200);  // same origin, by address

  HttpRequest upgrade;
  upgrade.method = "GET";
  upgrade.target = std::string("/api/v1/stream?token=") + kOperator;
  upgrade.headers = {{"Host", "evil.example"}};
  ASSERT_TRUE(api_.authorize_stream(upgrade));
  EXPECT_EQ(api_.authorize_stream(upgrade)->status, 403);

  // A Host that is not UTF-8 is refused like any other, with a JSON body (fuzz_http found the
  // message's dump throwing: tests/fuzz/corpus/http/regression-host-not-utf8).
  const auto bytes = with_host("127.00.\xd2.1:8080");
  EXPECT_EQ(bytes.status, 403);
  EXPECT_TRUE(json::accept(bytes.body)) << bytes.body;
  HttpRequest odd = upgrade;
  odd.headers = {{"Host", "127.00.\xd2.1:8080"}};
  ASSERT_TRUE(api_.authorize_stream(odd));
  EXPECT_EQ(api_.authorize_stream(odd)->status, 403);
  EXPECT_TRUE(json::accept(api_.authorize_stream(odd)->body));

  // A robot reached by name names it in allowed_hosts (case and port aside).
  ServerConfig named = config();
  named.allowed_hosts = {"Golem.local"};
  Api by_name(app_, named, nullptr);
  HttpRequest r;
  r.method = "GET";
  r.target = "/api/v1/state";
  r.headers = {{"Host", "golem.local:8080"}, {"Authorization", std::string("Bearer ") + kOperator}};
  EXPECT_EQ(by_name.handle(r).status, 200);
  r.headers[0].second = "other.local";
  EXPECT_EQ(by_name.handle(r).status, 403);
  named.allowed_hosts = {"*"};
  Api any(app_, named, nullptr);
  EXPECT_EQ(any.handle(r).status, 200);
}

TEST_F(ApiTest, StreamAuthorization) {
  HttpRequest r;
  r.method = "GET";
  r.target = "/api/v1/stream";
  r.headers = {{"Host", "127.0.0.1:8080"}};
  ASSERT_TRUE(api_.authorize_stream(r));
  EXPECT_EQ(api_.authorize_stream(r)->status, 401);
  r.target = "/api/v1/stream?token=wrong";
  EXPECT_EQ(api_.authorize_stream(r)->status, 401);
  r.target = std::string("/api/v1/stream?token=") + kKiosk;
  EXPECT_EQ(api_.authorize_stream(r)->status, 403);
  r.target = std::string("/api/v1/stream?token=") + kOperator;
  EXPECT_FALSE(api_.authorize_stream(r));
  r.headers.emplace_back("Origin", "http://evil.example");
  ASSERT_TRUE(api_.authorize_stream(r));
  EXPECT_EQ(api_.authorize_stream(r)->status, 403);
  r.headers = {{"Host", "127.0.0.1:8080"}, {"Authorization", std::string("Bearer ") + kOperator}};
  r.target = "/api/v1/stream";
  EXPECT_FALSE(api_.authorize_stream(r));
}

TEST_F(ApiTest, StreamWithoutUpgradeIs426) {
  EXPECT_EQ(call("GET", "/api/v1/stream", kOperator).status, 426);
  EXPECT_EQ(call("GET", "/api/v1/stream").status, 401);
}

TEST_F(ApiTest, ErrorsFromTheFacadeKeepTheirStatus) {
  EXPECT_EQ(call("GET", "/api/v1/cycles/99", kOperator).status, 404);
  expect_error_shape(call("GET", "/api/v1/cycles/99", kOperator));
}

TEST_F(ApiTest, SpeechIsForKiosksAndOperators) {
  EXPECT_EQ(call("POST", "/api/v1/speech", kKiosk, R"({"text":"bring me a soda please"})").status,
            202);
  EXPECT_THAT(app_.calls, ElementsAre("speech bring me a soda please kiosk kiosk"));
  EXPECT_EQ(call("POST", "/api/v1/speech", nullptr, R"({"text":"soda"})").status, 401);
  const auto bad = call("POST", "/api/v1/speech", kKiosk, R"({"words":"soda"})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(body(bad)["error"]["pointer"], "/words");
}

TEST_F(ApiTest, TheOperatorCancelsTheRunningCycle) {
  const auto r = call("POST", "/api/v1/cycles/cancel", kOperator);
  EXPECT_EQ(r.status, 202);
  EXPECT_EQ(body(r)["running"], false);
  EXPECT_THAT(app_.calls, ElementsAre("cancel_cycle"));
  EXPECT_EQ(call("GET", "/api/v1/cycles/cancel", kOperator).status, 405);
}

// Guessing tokens is slowed down per client address: after `limit` unknown tokens within the
// window, that address gets 429 with Retry-After (good tokens included) until the window ends.
TEST(BadTokenLimiter, RefusesAnAddressForTheRestOfItsWindow) {
  using namespace std::chrono_literals;
  BadTokenLimiter l(3, std::chrono::seconds(60), 2);
  const auto t0 = BadTokenLimiter::Clock::time_point{} + 1000s;
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(l.refused("10.0.0.1", t0 + std::chrono::seconds(i)));
    l.bad_token("10.0.0.1", t0 + std::chrono::seconds(i));
  }
  ASSERT_TRUE(l.refused("10.0.0.1", t0 + 10s).has_value());
  EXPECT_EQ(*l.refused("10.0.0.1", t0 + 10s), 50);
  EXPECT_FALSE(l.refused("10.0.0.2", t0 + 10s)) << "another address is not slowed down";
  EXPECT_FALSE(l.refused("10.0.0.1", t0 + 60s)) << "the window is over";
  // At most max_clients addresses are kept: the oldest window goes first.
  l.bad_token("10.0.0.2", t0 + 20s);
  l.bad_token("10.0.0.3", t0 + 30s);
  for (int i = 0; i < 3; ++i) l.bad_token("10.0.0.2", t0 + 21s);
  EXPECT_TRUE(l.refused("10.0.0.2", t0 + 22s));
  EXPECT_FALSE(BadTokenLimiter(0, std::chrono::seconds(60)).refused("x", t0)) << "0 turns it off";
}

TEST_F(ApiTest, RepeatedBadTokensFromOneAddressAre429) {
  auto from = [&](const std::string& addr, const char* token) {
    HttpRequest r;
    r.method = "GET";
    r.target = "/api/v1/state";
    r.remote = addr;
    r.headers = {{"Host", "127.0.0.1:8080"}, {"Authorization", std::string("Bearer ") + token}};
    return api_.handle(r);
  };
  for (int i = 0; i < 10; ++i) EXPECT_EQ(from("192.0.2.7", "guess-guess-guess").status, 401) << i;
  const auto r = from("192.0.2.7", "guess-guess-guess");
  EXPECT_EQ(r.status, 429);
  expect_error_shape(r);
  EXPECT_EQ(code(r), "too_many_requests");
  bool retry_after = false;
  for (const auto& [k, v] : r.headers)
    retry_after = retry_after || (k == "Retry-After" && std::stoi(v) > 0);
  EXPECT_TRUE(retry_after);
  EXPECT_EQ(from("192.0.2.7", kOperator).status, 429) << "while slowed down, no token is looked at";
  EXPECT_EQ(from("192.0.2.8", kOperator).status, 200) << "other addresses are served";
}

}  // namespace
}  // namespace situate::server
