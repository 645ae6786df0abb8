// The route table and the OpenAPI document say the same: every operation of the table is in the
// document and every operation of the document in the table, with the same roles; a 405 names
// the document's methods of the path; each request body is checked against the document's
// schema. And the matcher itself: templates, literal segments before {..}, empty segments.
#include "server/route_table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <string>
#include <utility>

#include "server/api.hpp"
#include "server/openapi.hpp"
#include "server/operations.hpp"
#include "tests/server/fake_facade.hpp"

namespace situate::server {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A path of the template: its {..} segment as the id 7.
std::string with_id(std::string_view path) {
  std::string out(path);
  if (const auto b = out.find('{'); b != std::string::npos)
    out.replace(b, out.find('}') - b + 1, "7");
  return out;
}

std::set<std::pair<std::string, std::string>> document_operations() {
  std::set<std::pair<std::string, std::string>> out;
  for (const auto& [path, item] : openapi_document()["paths"].items())
    for (const auto& [method, op] : item.items())
      if (op.is_object() && op.contains("responses")) out.emplace(method, path);
  return out;
}

TEST(RouteTable, TheDocumentListsExactlyTheTablesOperations) {
  std::set<std::pair<std::string, std::string>> table;
  for (const Route& r : api_routes())
    EXPECT_TRUE(table.emplace(lower(r.method), std::string(r.path)).second) << r.path;
  EXPECT_EQ(table, document_operations());
}

TEST(RouteTable, TheDocumentGivesEachOperationTheTablesRoles) {
  const json& paths = openapi_document()["paths"];
  for (const Route& r : api_routes()) {
    const json& op = paths[std::string(r.path)][lower(r.method)];
    json roles = json::array();
    for (const auto role : roles_of(r.access)) roles.push_back(role);
    EXPECT_EQ(op.value("x-roles", json()), roles) << r.method << " " << r.path;
    // A public operation says it needs no security; the others inherit the bearer token.
    EXPECT_EQ(op.contains("security") && op["security"].empty(), r.access == Access::kPublic)
        << r.path;
  }
}

TEST(RouteTable, EveryRequestBodyOfTheDocumentCompilesAndBelongsToAPost) {
  int bodies = 0;
  for (const Route& r : api_routes()) {
    const bool in_document =
        openapi_document()["paths"][std::string(r.path)][lower(r.method)].contains("requestBody");
    EXPECT_EQ(request_body(r.method, r.path) != nullptr, in_document) << r.path;
    if (in_document) {
      ++bodies;
      EXPECT_EQ(r.method, "POST") << r.path;
    }
  }
  EXPECT_EQ(bodies, 6);  // orders, speech, reports, help answers, reset, emergency stop
}

// The template of the operation `method` `path` matches, or "none".
std::string operation_of(std::string_view method, std::string_view path) {
  const auto m = match_route(api_routes(), method, path);
  return m.route != nullptr ? std::string(m.route->path) : "none";
}

TEST(RouteTable, LiteralSegmentsComeBeforeTemplatesThatWouldFitThem) {
  EXPECT_EQ(operation_of("POST", "/api/v1/cycles/cancel"), "/api/v1/cycles/cancel");
  EXPECT_EQ(operation_of("GET", "/api/v1/cycles/12"), "/api/v1/cycles/{id}");
  EXPECT_EQ(match_route(api_routes(), "GET", "/api/v1/cycles/12").param, "12");
  // Every row is reachable: no earlier template takes all of its paths.
  for (const Route& r : api_routes()) {
    const std::string concrete = with_id(r.path);
    const auto hit = match_route(api_routes(), r.method, concrete);
    ASSERT_NE(hit.route, nullptr) << concrete;
    EXPECT_EQ(hit.route, &r) << concrete;
  }
}

TEST(RouteTable, EmptySegmentsAreIgnoredAndUnknownPathsMatchNothing) {
  EXPECT_EQ(operation_of("GET", "//api/v1//health/"), "/api/v1/health");
  const auto none = match_route(api_routes(), "GET", "/api/v1/nothing");
  EXPECT_EQ(none.route, nullptr);
  EXPECT_TRUE(none.path.empty());
  const auto wrong_method = match_route(api_routes(), "DELETE", "/api/v1/orders");
  EXPECT_EQ(wrong_method.route, nullptr);
  EXPECT_EQ(wrong_method.path, "/api/v1/orders");
  EXPECT_EQ(wrong_method.allow, "GET, POST");
}

// One string of an error body, "" when absent.
std::string error_field(const HttpResponse& r, const char* key) {
  const json j = json::parse(r.body);
  const auto e = j.find("error");
  if (e == j.end() || !e->is_object()) return "";
  const auto f = e->find(key);
  return f != e->end() && f->is_string() ? f->get<std::string>() : "";
}

class RouteTableApi : public ::testing::Test {
 protected:
  RouteTableApi() : api_(app_, config(), nullptr) {}
  static ServerConfig config() {
    ServerConfig c;
    c.tokens = {{"op-token", Role::kOperator, "op"}};
    return c;
  }
  HttpResponse call(const std::string& method, const std::string& target,
                    const std::string& body = "") {
    HttpRequest r;
    r.method = method;
    r.target = target;
    r.headers = {{"Host", "127.0.0.1"}, {"Authorization", "Bearer op-token"}};
    r.body = body;
    return api_.handle(r);
  }
  testing::FakeFacade app_;
  Api api_;
};

// The Allow header of a 405 lists the methods the document gives the path.
TEST_F(RouteTableApi, A405AllowsTheDocumentsMethods) {
  for (const auto& [path, item] : openapi_document()["paths"].items()) {
    std::set<std::string> documented;
    for (const auto& [method, op] : item.items()) documented.insert(method);
    const std::string concrete = with_id(path);
    const auto r = call("PATCH", concrete);
    ASSERT_EQ(r.status, 405) << path;
    std::string allow;
    for (const auto& [k, v] : r.headers)
      if (k == "Allow") allow = v;
    std::set<std::string> allowed;
    for (std::size_t at = 0; at < allow.size();) {
      const auto comma = allow.find(", ", at);
      allowed.insert(lower(allow.substr(at, comma - at)));
      at = comma == std::string::npos ? allow.size() : comma + 2;
    }
    EXPECT_EQ(allowed, documented) << path;
  }
}

// The schema decides: what it refuses never reaches the application, with the pointer of the
// fault and the schema's own words.
TEST_F(RouteTableApi, BodiesAreCheckedAgainstTheDocumentsSchemas) {
  struct Case {
    std::string target, body, pointer, says;
  };
  for (const auto& c : std::vector<Case>{
           {"/api/v1/orders", R"({"item":"Soda Pop"})", "/item", "lower-case letters"},
           {"/api/v1/orders", R"({"item":")" + std::string(65, 'a') + R"("})", "/item", ""},
           {"/api/v1/orders", R"({"item":"soda","qty":2})", "/qty", "unknown property 'qty'"},
           {"/api/v1/speech", R"({"text":7})", "/text", "expected a string"},
           {"/api/v1/reports", R"({"item":"soda","location":"shelf1","placed":[]})", "/placed",
            "allowed forms: either one placement"},
           {"/api/v1/reports", R"({"placed":[{"item":"soda","location":"shelf1","count":2}]})",
            "/placed/0/count", "unknown property"},
           {"/api/v1/help/3/answer", R"j({"answer":"at(soda,shelf3)","why":"x"})j", "/why",
            "unknown property"},
           {"/api/v1/reset", R"({"world":"../etc"})", "/world", "not allowed here"},
           {"/api/v1/emergency-stop", R"({"engaged":"yes"})", "/engaged", "expected true or false"},
       }) {
    const auto r = call("POST", c.target, c.body);
    ASSERT_EQ(r.status, 400) << c.target << " " << c.body;
    const std::string message = error_field(r, "message"), pointer = error_field(r, "pointer");
    EXPECT_EQ(error_field(r, "code"), "bad_request") << c.body;
    EXPECT_EQ(pointer, c.pointer) << c.body;
    EXPECT_THAT(message, HasSubstr(c.says)) << c.body;
  }
  EXPECT_TRUE(app_.calls.empty());
}

TEST_F(RouteTableApi, AnOptionalBodyMayBeLeftOutButARequiredOneMayNot) {
  EXPECT_EQ(call("POST", "/api/v1/emergency-stop").status, 200);
  const auto r = call("POST", "/api/v1/speech");
  EXPECT_EQ(r.status, 400);
  EXPECT_THAT(error_field(r, "message"), HasSubstr("POST /api/v1/speech takes a JSON object"));
}

}  // namespace
}  // namespace situate::server
