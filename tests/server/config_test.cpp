// The configuration, the token checks, the HTTP helpers and the stream hub.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "server/auth.hpp"
#include "server/config.hpp"
#include "server/http_message.hpp"
#include "schemas/paths.hpp"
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
  EXPECT_THAT(fault({{"tokens", {{{"token", "abcdefgh"}, {"role", "admin"}}}}}), HasSubstr("/tokens/0/role"));
  EXPECT_THAT(fault({{"tokens", {{{"token", "short"}, {"role", "kiosk"}}}}}), HasSubstr("/tokens/0/token"));
  EXPECT_THAT(fault({{"listen", {{"port", 70000}}}}), HasSubstr("/listen/port"));
  EXPECT_THAT(fault({{"limits", {{"body_bytes", "big"}}}}), HasSubstr("/limits/body_bytes"));
  EXPECT_THAT(fault({{"robto", "sim"}}), HasSubstr("/robto unknown key"));
  EXPECT_THAT(fault({{"robot", "ros"}}), HasSubstr("/robot"));
  EXPECT_THAT(fault({{"allowed_hosts", "golem.local"}}), HasSubstr("/allowed_hosts must be an array"));
  EXPECT_THAT(fault({{"allowed_hosts", {"golem.local", 7}}}), HasSubstr("/allowed_hosts/1 must be a string"));
  EXPECT_THAT(fault({{"allowed_origins", {1}}}), HasSubstr("/allowed_origins/0"));
  EXPECT_THAT(fault({{"limits", {{"connections", 0}}}}), HasSubstr("/limits/connections must be in 1.."));
  EXPECT_EQ(fault(json::object()), "ok");
}

TEST(Config, HostsAndConnectionLimit) {
  auto c = parse_config({{"allowed_hosts", {"golem.local", "*"}}, {"limits", {{"connections", 64}}}}, "test.json");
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
  c.tokens = {{"file-operator-1", Role::kOperator, "a"}, {"file-operator-2", Role::kOperator, "b"},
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
