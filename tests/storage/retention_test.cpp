// Retention: the newest runs, cycles and events kept, a run's rows going with it, the current
// run never deleted; applied when a run starts, by the writer as it goes, and on request.
#include "storage/retention.hpp"

#include <gtest/gtest.h>

#include "tests/storage/store_support.hpp"

namespace situate {
namespace {

using testing::cycle_event;
using testing::ok;

TEST(Retention, KeepsTheNewestRunsAndCycles) {
  testing::TempDb tmp("retention");
  auto store =
      testing::open_store({.path = tmp.path(), .max_runs = 2, .max_cycles = 3, .max_events = 5});
  const RunRecord first = ok(store->runs().start("supermarket", "one"));
  ok(store->orders().create("soda", "kiosk"));
  store->on_cycle(cycle_event());
  ASSERT_TRUE(store->flush());
  ok(store->runs().start("supermarket", "two"));
  for (int i = 1; i <= 4; ++i) store->on_cycle(cycle_event(i));
  ASSERT_TRUE(store->flush());
  const RunRecord third = ok(store->runs().start("supermarket", "three"));  // applies retention
  const auto runs = ok(store->runs().list());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, third.id);
  EXPECT_FALSE(ok(store->runs().get(first.id)).has_value());
  // The first run's order and cycle went with it (cascade); of the second's four, three stay.
  EXPECT_TRUE(ok(store->orders().list()).empty());
  const auto cycles = ok(store->log().list_cycles());
  ASSERT_EQ(cycles.size(), 3u);
  EXPECT_EQ(cycles.back().number, 2);
  EXPECT_LE(ok(store->log().events_since(0)).size(), 5u);
  const RetentionReport again = ok(store->apply_retention());
  EXPECT_EQ(again.runs_deleted + again.cycles_deleted + again.events_deleted, 0);
}

TEST(Retention, TheWriterAppliesItAsItGoes) {
  testing::TempDb tmp("retention_writer");
  auto store = testing::open_store({.path = tmp.path(), .max_events = 100});
  ok(store->runs().start("supermarket", "paper"));
  for (int i = 0; i < 2000; ++i)
    store->on_robot({"say(hi)", FailureKind::kNone, std::to_string(i)});
  ASSERT_TRUE(store->flush());
  EXPECT_EQ(store->writer_stats().written, 2000u);
  EXPECT_LE(ok(store->log().events_since(0, 5000)).size(), 100u + 512u);
}

// retain() on a bare connection: the run it is told to keep stays even when it is the oldest
// (beside the newest N), and 0 means no limit.
TEST(Retention, OnItsOwnKeepsTheRunItIsToldTo) {
  testing::BareDb bare("retention_alone", /*with_run=*/false);
  auto db = bare.writer();
  for (int i = 1; i <= 4; ++i) {
    db.exec("INSERT INTO runs(started, domain, world) VALUES (" + std::to_string(i) +
            ", 'supermarket', 'paper')");
    for (int k = 0; k < 3; ++k)
      db.exec("INSERT INTO events(run_id, time, type) VALUES (" + std::to_string(i) +
              ", 0, 'robot')");
  }
  const RetentionReport none = storage::retain(db, {.path = "", .max_runs = 0, .max_events = 0}, 1);
  EXPECT_EQ(none.runs_deleted + none.cycles_deleted + none.events_deleted, 0);
  const RetentionReport r = storage::retain(db, {.path = "", .max_runs = 2, .max_events = 4}, 1);
  EXPECT_EQ(r.runs_deleted, 1);  // run 2: 3 and 4 are the newest two, 1 is kept
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM runs WHERE id IN (1, 3, 4)"), 3);
  // Run 2 took its three events with it; of the nine left, the newest four stay.
  EXPECT_EQ(r.events_deleted, 5);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM events"), 4);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM events WHERE run_id = 4"), 3);
}

}  // namespace
}  // namespace situate
