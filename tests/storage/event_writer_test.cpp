// The event writer: events go in without waiting and are all counted (written, dropped,
// failed); a full queue drops the newest; events before a run or after stop() are dropped;
// it says when it fails and when it writes again.
#include "storage/event_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "tests/storage/store_support.hpp"

namespace situate {
namespace {

using testing::cycle_event;
using ::testing::HasSubstr;
using testing::ok;

TEST(Writer, ManyEventsGoInWithoutWaitingAndAreAllCounted) {
  testing::TempDb tmp("many");
  auto store = testing::open_store({.path = tmp.path(), .queue_capacity = 50000, .max_events = 0});
  ok(store->runs().start("supermarket", "paper"));
  constexpr int kEvents = 20000;
  for (int i = 0; i < kEvents; ++i)
    store->on_emotion({Emotion::kNeutral, Emotion::kHappy, 0.5, "e" + std::to_string(i), {}});
  ASSERT_TRUE(store->flush());
  const WriterStats s = store->writer_stats();
  EXPECT_EQ(s.enqueued, static_cast<std::uint64_t>(kEvents));
  EXPECT_EQ(s.written, static_cast<std::uint64_t>(kEvents));
  EXPECT_EQ(s.dropped, 0u);
  EXPECT_EQ(s.failed, 0u);
  EXPECT_EQ(s.queued, 0u);
  auto db = sqlite::Database::open(tmp.path(), 1000);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM events"), kEvents);
  // In order.
  EXPECT_EQ(db.query_text(
                "SELECT json_extract(payload, '$.reason') FROM events ORDER BY id DESC LIMIT 1"),
            "e" + std::to_string(kEvents - 1));
}

TEST(Writer, AFullQueueDropsAndCountsInsteadOfBlocking) {
  testing::TempDb tmp("full_queue");
  auto store = testing::open_store({.path = tmp.path(), .queue_capacity = 100});
  ok(store->runs().start("supermarket", "paper"));
  store->pause_writer();  // the disk is slow: nothing leaves the queue
  for (int i = 0; i < 130; ++i)
    store->on_robot({"say(hello)", FailureKind::kNone, std::to_string(i)});
  EXPECT_FALSE(store->flush()) << "flush does not wait on a paused writer";
  WriterStats s = store->writer_stats();
  EXPECT_EQ(s.queued, 100u);
  EXPECT_EQ(s.dropped, 30u);
  EXPECT_EQ(s.capacity, 100u);
  store->resume_writer();
  ASSERT_TRUE(store->flush());
  s = store->writer_stats();
  EXPECT_EQ(s.written, 100u);
  EXPECT_EQ(s.dropped, 30u);
  // The first hundred went in; the newest thirty were the ones dropped.
  const auto events = ok(store->log().events_since(0, 1000));
  ASSERT_EQ(events.size(), 100u);
  EXPECT_EQ(events.back().payload["detail"], "99");
}

TEST(Writer, EventsBeforeAnyRunAndAfterStopAreDroppedAndCounted) {
  testing::TempDb tmp("no_run");
  auto store = testing::open_store({.path = tmp.path()});
  store->on_robot({"move(shelf1)", FailureKind::kNone, ""});
  EXPECT_EQ(store->writer_stats().dropped, 1u);
  ok(store->runs().start("supermarket", "paper"));
  store->on_robot({"move(shelf1)", FailureKind::kNone, ""});
  store->stop();  // writes what is queued
  EXPECT_EQ(store->writer_stats().written, 1u);
  store->on_robot({"move(shelf2)", FailureKind::kNone, ""});
  EXPECT_EQ(store->writer_stats().dropped, 2u);
  store->stop();  // idempotent
  EXPECT_EQ(ok(store->log().events_since(0)).size(), 1u);
}

// The writer alone on its connection, no store: each event under the run current when it was
// queued, with the row it stands for (a cycle, a help request, an order's status).
TEST(Writer, OnItsOwnWritesEachEventUnderTheRunItWasQueuedIn) {
  testing::BareDb bare("writer_alone", /*with_run=*/false);
  auto setup = bare.writer();
  setup.exec("INSERT INTO runs(started, domain, world) VALUES (1, 'supermarket', 'one')");
  setup.exec("INSERT INTO runs(started, domain, world) VALUES (2, 'supermarket', 'two')");
  setup.exec(
      "INSERT INTO orders(run_id, item, status, created, updated) VALUES (1, 'soda', "
      "'accepted', 0, 0)");
  std::atomic<std::int64_t> run{1};
  StoreSettings settings{.path = bare.path()};
  storage::EventWriter writer(settings, storage::open_connection(settings, false), run);
  writer.enqueue(
      OrderEvent{OrderId::stored(1), Term("request", {Term("soda")}), "delivered", "handed over"});
  writer.enqueue(cycle_event());
  run = 2;
  writer.enqueue(
      HelpEvent{{4, "serve", "find_item", Term("where", {Term("soda")}), "nowhere"}, false, {}});
  ASSERT_TRUE(writer.flush());
  EXPECT_EQ(writer.stats().written, 3u);
  auto db = bare.writer();
  EXPECT_EQ(db.query_text("SELECT status FROM orders WHERE id = 1"), "delivered");
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM cycles WHERE run_id = 1"), 1);
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM help_requests WHERE run_id = 2 AND request_id = 4"),
            1);
  EXPECT_EQ(db.query_text("SELECT group_concat(e, ' ') FROM (SELECT run_id || type AS e FROM "
                          "events ORDER BY id)"),
            "1order 1cycle 2help");
  EXPECT_EQ(db.query_int("SELECT json_extract(payload, '$.cycle_id') FROM events WHERE type = "
                         "'cycle'"),
            db.query_int("SELECT id FROM cycles"));
  writer.stop();
  writer.enqueue(cycle_event());
  EXPECT_EQ(writer.stats().dropped, 1u);
}

// An operator reading the journal learns that events are being lost, and when they stop being.
TEST(Writer, SaysWhenItFailsAndWhenItWritesAgain) {
  testing::TempDb tmp("writer_log");
  std::mutex mutex;
  std::vector<std::string> lines;
  auto store = testing::open_store(
      {.path = tmp.path(), .busy_timeout_ms = 50, .log = [&](const std::string& line) {
         std::lock_guard lk(mutex);
         lines.push_back(line);
       }});
  ok(store->runs().start("supermarket", "paper"));
  auto snapshot = [&] {
    std::lock_guard lk(mutex);
    return lines;
  };
  {
    auto other = sqlite::Database::open(tmp.path(), 50);
    sqlite::Transaction hold(other, sqlite::Transaction::Mode::kImmediate);
    for (int i = 0; i < 3; ++i) {
      store->on_cycle(cycle_event());
      store->flush();
    }
    const auto failing = snapshot();
    ASSERT_EQ(failing.size(), 1u) << "one line when it begins to fail, not one per batch";
    EXPECT_THAT(failing[0], HasSubstr(tmp.path()));
    EXPECT_THAT(failing[0], HasSubstr("not written"));
    EXPECT_THAT(failing[0], HasSubstr("locked"));
  }  // the other writer lets go
  store->on_cycle(cycle_event());
  store->flush();
  const auto after = snapshot();
  ASSERT_EQ(after.size(), 2u);
  EXPECT_THAT(after[1], HasSubstr("writing again; 3 event(s) were lost"));
  EXPECT_EQ(store->writer_stats().failed, 3u);
}

}  // namespace
}  // namespace situate
