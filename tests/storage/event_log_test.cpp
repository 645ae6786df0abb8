// The log of events and cycles: a cycle's row with its trees, every event in order, read
// "since id" and paged.
#include "storage/event_log.hpp"

#include <gtest/gtest.h>

#include "tests/storage/store_support.hpp"

namespace situate {
namespace {

using testing::cycle_event;
using testing::ok;

TEST(EventLog, CyclesRoundTripWithTheirTrees) {
  testing::TempDb tmp("cycles");
  auto store = testing::open_store({.path = tmp.path()});
  const RunRecord run = ok(store->runs().start("supermarket", "paper"));
  store->on_cycle(cycle_event(1));
  store->on_cycle(cycle_event(2));
  ASSERT_TRUE(store->flush());
  const auto list = ok(store->log().list_cycles({.run_id = run.id}));
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].number, 2);          // newest first
  EXPECT_TRUE(list[0].trees.is_null());  // lists leave the trees out
  const auto c = ok(store->log().get_cycle(list[1].id));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->run_id, run.id);
  EXPECT_EQ(c->task, "serve");
  EXPECT_EQ(c->situation, "find_item");
  EXPECT_EQ(c->trigger, "not_seen(soda,shelf1)");
  EXPECT_EQ(c->outcome, "ok");
  EXPECT_EQ(c->chosen["diagnosis"][0], "move(shelf3)");
  EXPECT_FALSE(c->chosen["plan"].empty());
  EXPECT_TRUE(c->scores.contains("diagnosis"));
  EXPECT_TRUE(c->timings.contains("planning"));
  EXPECT_FALSE(c->emotions.empty());
  for (const char* stage : {"diagnosis", "decision", "planning"}) {
    ASSERT_TRUE(c->trees.contains(stage)) << stage;
    EXPECT_FALSE(c->trees[stage]["tree"]["nodes"].empty()) << stage;
    EXPECT_FALSE(c->trees[stage]["tree"]["chosen_path"].empty()) << stage;
  }
  const auto j = to_json(*c);
  EXPECT_TRUE(j["ok"]);
  EXPECT_TRUE(j.contains("trees"));
  EXPECT_FALSE(ok(store->log().get_cycle(12345)).has_value());
  // Paging: before_id.
  EXPECT_EQ(ok(store->log().list_cycles({.before_id = list[0].id})).size(), 1u);
}

TEST(EventLog, EventsRoundTripInOrder) {
  testing::TempDb tmp("events");
  auto store = testing::open_store({.path = tmp.path()});
  const RunRecord run = ok(store->runs().start("supermarket", "paper"));
  store->on_situation({"serve", "find_item", SituationKind::kPerception, 1, "arc taken"});
  store->on_emotion(
      {Emotion::kNeutral, Emotion::kSurprise, 0.8, "soda not seen", {0.3, 0.55, 0.8}});
  store->on_robot({"move(shelf1)", FailureKind::kNavigationFailed, "blocked"});
  store->on_cycle(cycle_event());
  ASSERT_TRUE(store->flush());
  const auto events = ok(store->log().events_since(0));
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].type, "situation");
  EXPECT_EQ(events[0].run_id, run.id);
  EXPECT_EQ(events[0].payload["situation"], "find_item");
  EXPECT_EQ(events[0].payload["depth"], 1);
  EXPECT_EQ(events[1].type, "emotion");
  EXPECT_EQ(events[1].payload["to"], to_string(Emotion::kSurprise));
  EXPECT_EQ(events[1].payload["gesture"].size(), 3u);
  EXPECT_EQ(events[2].type, "robot");
  EXPECT_EQ(events[2].payload["failure"], to_string(FailureKind::kNavigationFailed));
  EXPECT_EQ(events[3].type, "cycle");
  EXPECT_GT(events[3].payload["cycle_id"].get<std::int64_t>(), 0);
  EXPECT_GT(events[3].time_ms, 0);
  // Since an id, with a limit.
  const auto later = ok(store->log().events_since(events[1].id, 1));
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].id, events[2].id);
}

// The writer's SQL on its own connection, read back on the request connection: no store and
// no writer thread.
TEST(EventLog, TheTablesOnTheirOwn) {
  testing::BareDb bare("log_alone");
  EventLog log(bare.db());
  auto writer = bare.writer();
  const CycleEvent e = cycle_event(3);
  const std::int64_t id = storage::insert_cycle(writer, 1, 1000, e, /*tree_limit=*/2);
  storage::insert_event(writer, 1, 1000, "cycle", {{"cycle_id", id}});
  storage::insert_event(writer, 1, 1001, "robot", {{"command", "move(shelf3)"}});
  const CycleRecord c = *ok(log.get_cycle(id));
  EXPECT_EQ(c.number, 3);
  EXPECT_EQ(c.started_ms, 1000);
  EXPECT_EQ(c.observation["trigger"], "not_seen(soda,shelf1)");
  // The tree limit holds: two nodes kept of the tree, and the chosen path.
  const auto& planning = c.trees["planning"]["tree"];
  EXPECT_LE(planning["nodes"].size(), 2u + planning["chosen_path"].size());
  EXPECT_LT(planning["nodes"].size(), e.result.planning.tree.nodes.size());
  EXPECT_EQ(ok(log.list_cycles({.run_id = 2})).size(), 0u);
  const auto events = ok(log.events_since(0));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].payload["cycle_id"], id);
  EXPECT_EQ(events[1].time_ms, 1001);
  const auto cycles = storage::cycles_of_run(writer, 1);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_TRUE(cycles[0].contains("trees"));
  EXPECT_EQ(storage::events_of_run(writer, 1).size(), 2u);
  EXPECT_EQ(storage::events_of_run(writer, 2).size(), 0u);
}

}  // namespace
}  // namespace situate
