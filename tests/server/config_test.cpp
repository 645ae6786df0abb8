// The configuration, the token checks, the HTTP helpers and the stream hub.
#include "server/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <set>
#include <thread>

#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"
#include "schemas/limits.hpp"
#include "schemas/paths.hpp"
#include "server/auth.hpp"
#include "server/http_message.hpp"
#include "server/stream_hub.hpp"
#include "tests/support/paths.hpp"

namespace situate::server {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

TEST(Config, TheShippedExampleLoads) {
  auto c = load_config_file(situate::testing::source_path("deploy/situate.example.json"));
  ASSERT_TRUE(c) << c.error().str();
  ASSERT_EQ(c->tokens.size(), 2u);
  EXPECT_EQ(c->tokens[0].role, Role::kOperator);
  EXPECT_EQ(c->tokens[1].role, Role::kKiosk);
  EXPECT_EQ(c->port, 8080);
  EXPECT_EQ(c->robot, "sim");
}

TEST(Config, FaultsNameTheirPointer) {
  const auto fault = [](const json& j) {
    auto c = parse_config(j, "test.json");
    return c ? std::string("ok") : c.error().pointer + " " + c.error().message;
  };
  EXPECT_THAT(fault({{"tokens", {{{"token", "abcdefgh"}, {"role", "admin"}}}}}),
              HasSubstr("/tokens/0/role"));
  EXPECT_THAT(fault({{"tokens", {{{"token", "short"}, {"role", "kiosk"}}}}}),
              HasSubstr("/tokens/0/token"));
  EXPECT_THAT(fault({{"listen", {{"port", 70000}}}}), HasSubstr("/listen/port"));
  EXPECT_THAT(fault({{"limits", {{"body_bytes", "big"}}}}), HasSubstr("/limits/body_bytes"));
  EXPECT_THAT(fault({{"robto", "sim"}}), HasSubstr("/robto unknown property 'robto'"));
  EXPECT_THAT(fault({{"robot", "ros"}}), HasSubstr("/robot"));
  EXPECT_THAT(fault({{"allowed_hosts", "golem.local"}}),
              HasSubstr("/allowed_hosts expected an array, found a string"));
  EXPECT_THAT(fault({{"allowed_hosts", {"golem.local", 7}}}),
              HasSubstr("/allowed_hosts/1 expected a string, found 7"));
  EXPECT_THAT(fault({{"allowed_origins", {1}}}), HasSubstr("/allowed_origins/0"));
  EXPECT_THAT(fault({{"limits", {{"connections", 0}}}}),
              HasSubstr("/limits/connections must be at least 1, found 0"));
  EXPECT_EQ(fault(json::object()), "ok");
}

// Every shipped configuration conforms to schemas/config.schema.json and loads.
TEST(ConfigSchema, EveryShippedExampleValidates) {
  int seen = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(situate::testing::source_path("deploy"))) {
    const std::string name = e.path().filename().string();
    if (name.rfind("situate", 0) != 0 || name.size() < 13 ||
        name.substr(name.size() - 13) != ".example.json")
      continue;
    ++seen;
    auto j = read_json_file(e.path().string());
    ASSERT_TRUE(j) << j.error().str();
    const auto fault = validate(*j, schemas::config_schema_json, name);
    EXPECT_FALSE(fault) << fault->str();
    auto c = load_config_file(e.path().string());
    EXPECT_TRUE(c) << c.error().str();
  }
  EXPECT_EQ(seen, 3);  // situate, situate.puddle, situate.ward
}

// A schema-level fault in the shipped example: the file and the pointer, and what was wanted.
TEST(ConfigSchema, FaultsInTheExampleAreRefusedWithTheirPointer) {
  auto base = read_json_file(situate::testing::source_path("deploy/situate.example.json"));
  ASSERT_TRUE(base) << base.error().str();
  const auto expect_fault = [&](const std::string& at, const json& value,
                                const std::string& pointer, const std::string& message) {
    json j = *base;
    j[json::json_pointer(at)] = value;
    auto c = parse_config(j, "situate.json");
    ASSERT_FALSE(c) << at;
    EXPECT_EQ(c.error().source, "situate.json");
    EXPECT_EQ(c.error().pointer, pointer);
    EXPECT_EQ(c.error().message, message);
  };
  expect_fault("/io_threads", "2", "/io_threads", "expected an integer, found a string");
  expect_fault("/listen/port", 1.5, "/listen/port", "expected an integer, found 1.5");
  expect_fault("/listen/port", 65536, "/listen/port", "must be at most 65535, found 65536");
  expect_fault("/limits/header_bytes", 255, "/limits/header_bytes",
               "must be at least 256, found 255");
  expect_fault("/retention/max_runs", 1099511627777LL, "/retention/max_runs",
               "must be at most 1099511627776, found 1099511627777");
  expect_fault("/help_timeout_s", -1, "/help_timeout_s", "must be at least 0, found -1");
  expect_fault("/robot", "ros", "/robot", R"(must be "sim" or "dds", found "ros")");
  expect_fault("/tokens/0/role", "admin", "/tokens/0/role",
               R"(must be "kiosk" or "operator", found "admin")");
  expect_fault("/tokens/0/secret", "x", "/tokens/0/secret",
               "unknown property 'secret' (allowed: name, role, token)");
  expect_fault("/limits/body_byte", 1, "/limits/body_byte",
               "unknown property 'body_byte' (allowed: bad_tokens_per_minute, body_bytes, "
               "connections, header_bytes, "
               "request_timeout_ms, ws_queue, ws_send_buffer_bytes)");
  expect_fault("/listen/host", "0.0.0.0", "/listen/host",
               "unknown property 'host' (allowed: address, port)");
  expect_fault("/world", json::array(), "/world", "expected a string, found an array");
  json j = *base;
  j["tokens"][1].erase("role");
  auto c = parse_config(j, "situate.json");
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().pointer, "/tokens/1");
  EXPECT_EQ(c.error().message, "missing required property 'role'");
  // The reader's own check after the schema: a token's length in bytes.
  j = *base;
  j["tokens"][0]["token"] = "seven77";
  c = parse_config(j, "situate.json");
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().pointer, "/tokens/0/token");
  EXPECT_EQ(c.error().message, "a token must have at least 8 characters");
}

// The schema and the reader cannot drift: every object's properties in the schema are exactly
// the keys parse_config reads there, and the schema refuses any other key.
// One table of limits (schemas/limits.hpp): the schema's minimum and maximum are the table's, and
// the reader takes both ends of every range and refuses one past each, at the value's pointer.
TEST(ConfigSchema, EveryRangeIsTheTablesAndHoldsAtBothEnds) {
  const json schema = json::parse(schemas::config_schema_json);
  for (const auto& limit : limits::kConfig) {
    SCOPED_TRACE(std::string(limit.pointer));
    std::string schema_at;
    for (std::size_t from = 1; from <= limit.pointer.size();) {
      const std::size_t to = std::min(limit.pointer.find('/', from), limit.pointer.size());
      schema_at += "/properties/" + std::string(limit.pointer.substr(from, to - from));
      from = to + 1;
    }
    const json& node = schema.at(json::json_pointer(schema_at));
    EXPECT_EQ(node.at("minimum").get<long long>(), limit.range.min);
    EXPECT_EQ(node.at("maximum").get<long long>(), limit.range.max);
    const json::json_pointer at{std::string(limit.pointer)};
    for (const long long v : {limit.range.min, limit.range.max}) {
      json j = json::object();
      j[at] = v;
      EXPECT_TRUE(parse_config(j, "limits.json")) << v;
    }
    for (const long long v : {limit.range.min - 1, limit.range.max + 1}) {
      json j = json::object();
      j[at] = v;
      auto c = parse_config(j, "limits.json");
      ASSERT_FALSE(c) << v;
      EXPECT_EQ(c.error().pointer, std::string(limit.pointer)) << v;
    }
  }
}

TEST(ConfigSchema, KeysAreExactlyTheKeysTheReaderAccepts) {
  const json schema = json::parse(schemas::config_schema_json);
  const auto properties = [](const json& node) {
    std::set<std::string> keys;
    for (const auto& [k, unused] : node.at("properties").items()) keys.insert(k);
    EXPECT_EQ(node.value("additionalProperties", true), false);
    return keys;
  };
  const auto& keys = config_keys();
  EXPECT_EQ(properties(schema), keys.at(""));
  EXPECT_EQ(properties(schema["properties"]["listen"]), keys.at("/listen"));
  EXPECT_EQ(properties(schema["properties"]["tokens"]["items"]), keys.at("/tokens/-"));
  EXPECT_EQ(properties(schema["properties"]["robots"]["items"]), keys.at("/robots/-"));
  EXPECT_EQ(properties(schema["properties"]["limits"]), keys.at("/limits"));
  EXPECT_EQ(properties(schema["properties"]["retention"]), keys.at("/retention"));
  std::set<std::string> objects;
  for (const auto& [k, v] : schema["properties"].items())
    if (v.value("type", "") == "object") objects.insert("/" + k);
  EXPECT_EQ(objects, (std::set<std::string>{"/limits", "/listen", "/retention"}));
  // Each key the reader reads is read: a value of the wrong type under it is refused there.
  for (const auto& [object, names] : keys) {
    for (const auto& name : names) {
      if (name == "$comment") continue;
      json j = json::object();
      const bool listed = object == "/tokens/-" || object == "/robots/-";
      const std::string at =
          listed ? object.substr(0, object.size() - 1) + "0/" + name : object + "/" + name;
      if (object == "/tokens/-")
        j["tokens"] = json::array({{{"token", "abcdefgh"}, {"role", "kiosk"}}});
      if (object == "/robots/-") j["robots"] = json::array({{{"name", "a"}}});
      j[json::json_pointer(at)] = true;  // no key of the file is a boolean
      auto c = parse_config(j, "t.json");
      ASSERT_FALSE(c) << at;
      EXPECT_EQ(c.error().pointer, at);
      EXPECT_THAT(c.error().message, ::testing::Not(HasSubstr("unknown"))) << at;
    }
  }
  auto c = parse_config({{"$comment", {{"anything", {1, 2}}}}}, "t.json");
  EXPECT_TRUE(c) << c.error().str();
}

TEST(Config, TheRos2NamespaceAndRemappingsAreRosNames) {
  auto c = parse_config(nlohmann::json::object(), "t.json");
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->ros2_namespace, "") << "the robot's name, by default";
  EXPECT_TRUE(c->ros2_remap.empty());
  c = parse_config({{"ros2_namespace", "/site/floor2/golem"},
                    {"ros2_remap", {"diagnostics:=/diagnostics", "robot_status:=state"}}},
                   "t.json");
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->ros2_namespace, "/site/floor2/golem");
  EXPECT_EQ(c->ros2_remap,
            (std::vector<std::string>{"diagnostics:=/diagnostics", "robot_status:=state"}));
  ASSERT_TRUE(parse_config({{"ros2_namespace", "/"}}, "t.json")) << "the root";
  for (const char* ns : {"golem", "/golem/", "/a//b", "/3po"}) {
    auto bad = parse_config({{"ros2_namespace", ns}}, "t.json");
    ASSERT_FALSE(bad) << ns;
    EXPECT_EQ(bad.error().pointer, "/ros2_namespace") << ns;
  }
  for (const char* rule : {"diagnostic:=/d", "diagnostics=/d", "diagnostics:=/a//b"}) {
    auto bad = parse_config({{"ros2_remap", {rule}}}, "t.json");
    ASSERT_FALSE(bad) << rule;
    EXPECT_EQ(bad.error().pointer, "/ros2_remap/0") << rule;
  }
}

TEST(Config, TheRos2DistroIsHumbleIronOrJazzy) {
  auto c = parse_config(nlohmann::json::object(), "t.json");
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->ros2_distro, "jazzy") << "the default";
  c = parse_config({{"ros2_distro", "humble"}}, "t.json");
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->ros2_distro, "humble");
  auto bad = parse_config({{"ros2_distro", "rolling"}}, "t.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().pointer, "/ros2_distro");
}

TEST(Config, TheDdsProfileIsSituateOrRos2) {
  auto c = parse_config({{"dds_profile", "ros2"}}, "t.json");
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->dds_profile, "ros2");
  auto bad = parse_config({{"dds_profile", "ros1"}}, "t.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().pointer, "/dds_profile");
}

TEST(Config, ThePlanningAlgorithmIsAnytimeOrAstar) {
  auto d = parse_config(nlohmann::json::object(), "t.json");
  ASSERT_TRUE(d) << d.error().str();
  EXPECT_EQ(d->planning_algorithm, "anytime");
  auto c = parse_config({{"planning_algorithm", "astar"}}, "t.json");
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->planning_algorithm, "astar");
  for (const char* bad_name : {"bfs", "permutations", "A*"}) {
    auto bad = parse_config({{"planning_algorithm", bad_name}}, "t.json");
    ASSERT_FALSE(bad) << bad_name;
    EXPECT_EQ(bad.error().pointer, "/planning_algorithm");
  }
}

TEST(Config, HostsAndConnectionLimit) {
  auto c = parse_config(
      {{"allowed_hosts", {"golem.local", "*"}}, {"limits", {{"connections", 64}}}}, "test.json");
  ASSERT_TRUE(c) << c.error().str();
  EXPECT_EQ(c->allowed_hosts, (std::vector<std::string>{"golem.local", "*"}));
  EXPECT_EQ(c->limits.connections, 64U);
  EXPECT_EQ(ServerConfig{}.limits.connections, 1024U);  // the documented default
}

const char* fake_env(const char* name) {
  const std::string n = name;
  if (n == "SITUATE_OPERATOR_TOKEN") return "env-operator-token";
  if (n == "SITUATE_KIOSK_TOKEN") return "";
  return nullptr;
}

TEST(Config, EnvironmentTokensReplaceTheirRole) {
  ServerConfig c;
  c.tokens = {{"file-operator-1", Role::kOperator, "a"},
              {"file-operator-2", Role::kOperator, "b"},
              {"file-kiosk-1234", Role::kKiosk, "k"}};
  apply_env_tokens(c, fake_env);
  Authenticator auth(c.tokens);
  EXPECT_EQ(auth.find("file-operator-1"), nullptr);
  EXPECT_EQ(auth.find("file-operator-2"), nullptr);
  ASSERT_NE(auth.find("env-operator-token"), nullptr);
  EXPECT_EQ(auth.find("env-operator-token")->role, Role::kOperator);
  ASSERT_NE(auth.find("file-kiosk-1234"), nullptr);  // an empty variable changes nothing
}

TEST(Auth, ConstantTimeEqual) {
  EXPECT_TRUE(constant_time_equal("abc", "abc"));
  EXPECT_TRUE(constant_time_equal("", ""));
  EXPECT_FALSE(constant_time_equal("abc", "abd"));
  EXPECT_FALSE(constant_time_equal("abc", "ab"));
  EXPECT_FALSE(constant_time_equal("ab", "abc"));
  EXPECT_FALSE(constant_time_equal("", "a"));
  EXPECT_FALSE(constant_time_equal(std::string_view("a\0b", 3), std::string_view("a\0c", 3)));
}

TEST(Auth, BearerTokens) {
  EXPECT_EQ(bearer_token("Bearer abc"), "abc");
  EXPECT_EQ(bearer_token("bearer   abc "), "abc");
  EXPECT_EQ(bearer_token("Basic abc"), "");
  EXPECT_EQ(bearer_token("Bearer"), "");
  EXPECT_EQ(bearer_token(""), "");
  Authenticator auth({{"token-one-1", Role::kKiosk, "k"}});
  EXPECT_EQ(auth.find(""), nullptr);
}

TEST(HttpMessage, HeadersAndQueries) {
  HttpRequest r;
  r.headers = {{"Content-Type", "application/json"}, {"X-A", "1"}};
  EXPECT_EQ(r.header("content-type"), "application/json");
  EXPECT_EQ(r.header("x-b"), "");
  EXPECT_EQ(target_path("/a/b?c=d"), "/a/b");
  EXPECT_EQ(query_param("/s?token=a%2Bb&x=1", "token"), "a+b");
  EXPECT_EQ(query_param("/s?x=1&token=t%20u", "token"), "t u");
  EXPECT_EQ(query_param("/s?x=1", "token"), "");
  EXPECT_EQ(query_param("/s", "token"), "");
  EXPECT_EQ(percent_decode("%zz%4"), "%zz%4");
}

TEST(Paths, ShippedFilesResolveFromAnywhere) {
  const std::string p = resolve_path("robot/sim/worlds/paper.json");
  EXPECT_TRUE(std::filesystem::exists(p)) << p;
  EXPECT_EQ(resolve_path("/definitely/not/there.json"), "/definitely/not/there.json");
}

struct Recorder : StreamSubscriber {
  std::vector<std::string> got;
  std::atomic<int> shut{0};
  void deliver(std::shared_ptr<const std::string> m) override { got.push_back(*m); }
  void shutdown() override { ++shut; }
};

TEST(StreamHub, BroadcastsToLiveSubscribersOnly) {
  StreamHub hub;
  auto a = std::make_shared<Recorder>();
  auto b = std::make_shared<Recorder>();
  hub.join(a);
  hub.join(b);
  EXPECT_EQ(hub.publish("one"), 2u);
  b.reset();  // gone without leaving: skipped
  EXPECT_EQ(hub.publish("two"), 1u);
  hub.leave(a.get());
  EXPECT_EQ(hub.publish("three"), 0u);
  EXPECT_EQ(a->got, (std::vector<std::string>{"one", "two"}));
  EXPECT_EQ(hub.size(), 1u);  // b's expired entry stays until it leaves
}

// A subscriber that publishes from inside deliver() must not deadlock: the lock is not held.
struct Echo : StreamSubscriber {
  StreamHub* hub = nullptr;
  int depth = 0;
  void deliver(std::shared_ptr<const std::string>) override {
    if (depth++ == 0) hub->publish("again");
  }
  void shutdown() override {}
};

TEST(StreamHub, DeliversOutsideTheLock) {
  StreamHub hub;
  auto e = std::make_shared<Echo>();
  e->hub = &hub;
  hub.join(e);
  hub.publish("first");
  EXPECT_EQ(e->depth, 2);
}

TEST(StreamHub, ShutdownReachesEverySubscriber) {
  StreamHub hub;
  auto a = std::make_shared<Recorder>();
  hub.join(a);
  hub.shutdown_all();
  EXPECT_EQ(a->shut, 1);
}

}  // namespace
}  // namespace situate::server
