// The runs: the current one, newest first, and one run exported with all of its rows and none
// of another run's.
#include "storage/run_repository.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/storage/store_support.hpp"

namespace situate {
namespace {

using testing::cycle_event;
using ::testing::HasSubstr;
using testing::ok;

TEST(Runs, RoundTrip) {
  testing::TempDb tmp("runs");
  auto store = testing::open_store({.path = tmp.path()});
  EXPECT_EQ(store->runs().current(), 0);
  const RunRecord a = ok(store->runs().start("supermarket", "paper", {{"algorithm", "astar"}}));
  const RunRecord b = ok(store->runs().start("puddle", "wet"));
  EXPECT_EQ(store->runs().current(), b.id);
  const auto runs = ok(store->runs().list());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, b.id);  // newest first
  const auto got = ok(store->runs().get(a.id));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->domain, "supermarket");
  EXPECT_EQ(got->world, "paper");
  EXPECT_EQ(got->config["algorithm"], "astar");
  EXPECT_FALSE(ok(store->runs().get(999)).has_value());
}

TEST(Runs, ARestartedStoreLogsOnUnderTheNewestRun) {
  testing::TempDb tmp("runs_restart");
  std::int64_t last = 0;
  {
    auto store = testing::open_store({.path = tmp.path()});
    ok(store->runs().start("supermarket", "one"));
    last = ok(store->runs().start("supermarket", "two")).id;
  }
  auto store = testing::open_store({.path = tmp.path()});
  EXPECT_EQ(store->runs().current(), last);
  EXPECT_EQ(ok(store->orders().create("soda", "kiosk")).run_id, last);
}

TEST(Runs, ExportOneRunAsJson) {
  testing::TempDb tmp("export");
  auto store = testing::open_store({.path = tmp.path()});
  const RunRecord other = ok(store->runs().start("puddle", "wet"));
  store->on_robot({"move(hall)", FailureKind::kNone, ""});
  ok(store->orders().create("mop", "operator"));
  const RunRecord run = ok(store->runs().start("supermarket", "paper", {{"seed", 7}}));
  const OrderRecord o = ok(store->orders().create("soda", "kiosk"));
  store->on_situation({"serve", "take_order", SituationKind::kListening, 0, "start"});
  store->on_cycle(cycle_event());
  store->on_help({{1, "serve", "find_item", Term("where", {Term("soda")}), "nowhere"}, false, {}});
  ASSERT_TRUE(store->flush());
  const auto j = ok(store->runs().export_run(run.id));
  EXPECT_EQ(j["format"], "situate-run");
  EXPECT_EQ(j["schema_version"], storage::latest_schema_version());
  EXPECT_EQ(j["run"]["id"], run.id);
  EXPECT_EQ(j["run"]["config"]["seed"], 7);
  ASSERT_EQ(j["cycles"].size(), 1u);
  EXPECT_TRUE(j["cycles"][0]["trees"]["planning"]["tree"]["nodes"].is_array());
  ASSERT_EQ(j["orders"].size(), 1u);  // not the other run's mop
  EXPECT_EQ(j["orders"][0]["id"], o.id);
  EXPECT_EQ(j["events"].size(), 3u);  // situation, cycle, help: not the other run's robot event
  EXPECT_EQ(j["help_requests"].size(), 1u);
  // It survives a text round trip (what --export-run writes).
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
  EXPECT_THAT(store->runs().export_run(other.id + 100).error().str(), HasSubstr("no run"));
}

}  // namespace
}  // namespace situate
