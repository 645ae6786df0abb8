// Round-trips of every table through the Store, the background writer (never blocks, counts
// what it drops), retention, export, and clear errors on a full or locked database.
#include "storage/store.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

#include "inference/cycle.hpp"
#include "storage/sqlite.hpp"
#include "tests/storage/temp_db.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::HasSubstr;

const CycleResult& paper_cycle() {
  static const CycleResult r = [] {
    const Domain d = testing::shipped_domain("supermarket");
    const WorldState s = testing::shipped_state("supermarket", "paper-state.json", d);
    return run_cycle(d, s);
  }();
  return r;
}

CycleEvent cycle_event(int number = 1) {
  return {number, "serve", "find_item", "not_seen(soda,shelf1)", paper_cycle()};
}

std::unique_ptr<Store> open_store(StoreSettings s) {
  auto store = Store::open(std::move(s));
  if (!store) throw std::runtime_error(store.error().str());
  return std::move(store).value();
}

template <class T>
T ok(Result<T> r) {
  if (!r) throw std::runtime_error(r.error().str());
  return std::move(r).value();
}

TEST(Store, RunsRoundTrip) {
  testing::TempDb tmp("runs");
  auto store = open_store({.path = tmp.path()});
  EXPECT_EQ(store->current_run(), 0);
  const RunRecord a = ok(store->start_run("supermarket", "paper", {{"algorithm", "astar"}}));
  const RunRecord b = ok(store->start_run("puddle", "wet"));
  EXPECT_EQ(store->current_run(), b.id);
  const auto runs = ok(store->list_runs());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, b.id);  // newest first
  const auto got = ok(store->get_run(a.id));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->domain, "supermarket");
  EXPECT_EQ(got->world, "paper");
  EXPECT_EQ(got->config["algorithm"], "astar");
  EXPECT_FALSE(ok(store->get_run(999)).has_value());
}

TEST(Store, CyclesRoundTripWithTheirTrees) {
  testing::TempDb tmp("cycles");
  auto store = open_store({.path = tmp.path()});
  const RunRecord run = ok(store->start_run("supermarket", "paper"));
  store->on_cycle(cycle_event(1));
  store->on_cycle(cycle_event(2));
  ASSERT_TRUE(store->flush());
  const auto list = ok(store->list_cycles({.run_id = run.id}));
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].number, 2);          // newest first
  EXPECT_TRUE(list[0].trees.is_null());  // lists leave the trees out
  const auto c = ok(store->get_cycle(list[1].id));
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
  EXPECT_FALSE(ok(store->get_cycle(12345)).has_value());
  // Paging: before_id.
  EXPECT_EQ(ok(store->list_cycles({.before_id = list[0].id})).size(), 1u);
}

TEST(Store, EventsRoundTripInOrder) {
  testing::TempDb tmp("events");
  auto store = open_store({.path = tmp.path()});
  const RunRecord run = ok(store->start_run("supermarket", "paper"));
  store->on_situation({"serve", "find_item", SituationKind::kPerception, 1, "arc taken"});
  store->on_emotion(
      {Emotion::kNeutral, Emotion::kSurprise, 0.8, "soda not seen", {0.3, 0.55, 0.8}});
  store->on_robot({"move(shelf1)", FailureKind::kNavigationFailed, "blocked"});
  store->on_cycle(cycle_event());
  ASSERT_TRUE(store->flush());
  const auto events = ok(store->events_since(0));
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
  const auto later = ok(store->events_since(events[1].id, 1));
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].id, events[2].id);
}

TEST(Store, OrdersRoundTripAndPendingOnRestart) {
  testing::TempDb tmp("orders");
  std::int64_t soda = 0, beer = 0, soup = 0;
  {
    auto store = open_store({.path = tmp.path()});
    EXPECT_FALSE(store->create_order("soda", "kiosk").ok()) << "no run yet";
    ok(store->start_run("supermarket", "paper"));
    soda = ok(store->create_order("soda", "kiosk")).id;
    beer = ok(store->create_order("beer", "operator")).id;
    soup = ok(store->create_order("soup", "kiosk")).id;
    EXPECT_EQ(ok(store->get_order(soda))->status, "accepted");
    EXPECT_EQ(ok(store->get_order(beer))->client_role, "operator");
    const OrderRecord o = ok(store->update_order(beer, "in_progress"));
    EXPECT_EQ(o.status, "in_progress");
    EXPECT_GE(o.updated_ms, o.created_ms);
    EXPECT_FALSE(store->update_order(999, "failed").ok());
    // The dialogue manager's status goes through the writer.
    store->on_order({std::to_string(soup), Term("request", {Term("soup")}), "delivered",
                     "handed to the customer"});
    ASSERT_TRUE(store->flush());
    EXPECT_EQ(ok(store->get_order(soup))->status, "delivered");
    EXPECT_EQ(ok(store->get_order(soup))->reason, "handed to the customer");
    EXPECT_EQ(ok(store->list_orders({.status = "delivered"})).size(), 1u);
    EXPECT_EQ(ok(store->list_orders()).size(), 3u);
  }
  auto store = open_store({.path = tmp.path()});
  const auto pending = ok(store->pending_orders());
  ASSERT_EQ(pending.size(), 2u);
  EXPECT_EQ(pending[0].id, soda);
  EXPECT_EQ(pending[1].id, beer);
  const auto failed = ok(store->fail_pending_orders("the server restarted before delivery"));
  ASSERT_EQ(failed.size(), 2u);
  EXPECT_EQ(failed[0].status, "failed");
  EXPECT_EQ(failed[0].reason, "the server restarted before delivery");
  EXPECT_TRUE(ok(store->pending_orders()).empty());
  // Ids are never reused.
  EXPECT_GT(ok(store->create_order("biscuits", "kiosk")).id, soup);
}

TEST(Store, HelpRequestsAndAnswers) {
  testing::TempDb tmp("help");
  auto store = open_store({.path = tmp.path()});
  ok(store->start_run("supermarket", "paper"));
  HelpEvent asked{
      {1, "serve", "find_item", Term("where", {Term("soda")}), "soda is nowhere"}, false, {}};
  store->on_help(asked);
  store->on_help(asked);  // the same request twice is one row
  ASSERT_TRUE(store->flush());
  auto pending = ok(store->list_help("pending"));
  ASSERT_EQ(pending.size(), 1u);
  EXPECT_EQ(pending[0].question, "where(soda)");
  EXPECT_EQ(pending[0].request_id, 1);
  EXPECT_FALSE(pending[0].answer.has_value());
  const HelpRecord h = ok(store->answer_help(pending[0].id, "at(soda,shelf3)"));
  EXPECT_EQ(h.status, "answered");
  EXPECT_EQ(h.answer, "at(soda,shelf3)");
  EXPECT_TRUE(h.answered_ms.has_value());
  EXPECT_THAT(store->answer_help(pending[0].id, "give_up").error().str(), HasSubstr("not pending"));
  EXPECT_THAT(store->answer_help(77, "give_up").error().str(), HasSubstr("no help request 77"));
  // The dialogue manager then reports the answer it took; the row keeps its first answer time.
  HelpEvent answered = asked;
  answered.answered = true;
  answered.answer = *parse_term("at(soda,shelf3)");
  store->on_help(answered);
  ASSERT_TRUE(store->flush());
  const auto got = ok(store->get_help(h.id));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->answered_ms, h.answered_ms);
  EXPECT_TRUE(ok(store->list_help("pending")).empty());
  const auto events = ok(store->events_since(0));
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[2].payload["help_id"], h.id);
}

TEST(Writer, ManyEventsGoInWithoutWaitingAndAreAllCounted) {
  testing::TempDb tmp("many");
  auto store = open_store({.path = tmp.path(), .queue_capacity = 50000, .max_events = 0});
  ok(store->start_run("supermarket", "paper"));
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
  auto store = open_store({.path = tmp.path(), .queue_capacity = 100});
  ok(store->start_run("supermarket", "paper"));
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
  const auto events = ok(store->events_since(0, 1000));
  ASSERT_EQ(events.size(), 100u);
  EXPECT_EQ(events.back().payload["detail"], "99");
}

TEST(Writer, EventsBeforeAnyRunAndAfterStopAreDroppedAndCounted) {
  testing::TempDb tmp("no_run");
  auto store = open_store({.path = tmp.path()});
  store->on_robot({"move(shelf1)", FailureKind::kNone, ""});
  EXPECT_EQ(store->writer_stats().dropped, 1u);
  ok(store->start_run("supermarket", "paper"));
  store->on_robot({"move(shelf1)", FailureKind::kNone, ""});
  store->stop();  // writes what is queued
  EXPECT_EQ(store->writer_stats().written, 1u);
  store->on_robot({"move(shelf2)", FailureKind::kNone, ""});
  EXPECT_EQ(store->writer_stats().dropped, 2u);
  store->stop();  // idempotent
  EXPECT_EQ(ok(store->events_since(0)).size(), 1u);
}

TEST(Retention, KeepsTheNewestRunsAndCycles) {
  testing::TempDb tmp("retention");
  auto store = open_store({.path = tmp.path(), .max_runs = 2, .max_cycles = 3, .max_events = 5});
  const RunRecord first = ok(store->start_run("supermarket", "one"));
  ok(store->create_order("soda", "kiosk"));
  store->on_cycle(cycle_event());
  ASSERT_TRUE(store->flush());
  ok(store->start_run("supermarket", "two"));
  for (int i = 1; i <= 4; ++i) store->on_cycle(cycle_event(i));
  ASSERT_TRUE(store->flush());
  const RunRecord third = ok(store->start_run("supermarket", "three"));  // applies retention
  const auto runs = ok(store->list_runs());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, third.id);
  EXPECT_FALSE(ok(store->get_run(first.id)).has_value());
  // The first run's order and cycle went with it (cascade); of the second's four, three stay.
  EXPECT_TRUE(ok(store->list_orders()).empty());
  const auto cycles = ok(store->list_cycles());
  ASSERT_EQ(cycles.size(), 3u);
  EXPECT_EQ(cycles.back().number, 2);
  EXPECT_LE(ok(store->events_since(0)).size(), 5u);
  const RetentionReport again = ok(store->apply_retention());
  EXPECT_EQ(again.runs_deleted + again.cycles_deleted + again.events_deleted, 0);
}

TEST(Retention, TheWriterAppliesItAsItGoes) {
  testing::TempDb tmp("retention_writer");
  auto store = open_store({.path = tmp.path(), .max_events = 100});
  ok(store->start_run("supermarket", "paper"));
  for (int i = 0; i < 2000; ++i)
    store->on_robot({"say(hi)", FailureKind::kNone, std::to_string(i)});
  ASSERT_TRUE(store->flush());
  EXPECT_EQ(store->writer_stats().written, 2000u);
  EXPECT_LE(ok(store->events_since(0, 5000)).size(), 100u + 512u);
}

TEST(Export, OneRunAsJson) {
  testing::TempDb tmp("export");
  auto store = open_store({.path = tmp.path()});
  const RunRecord other = ok(store->start_run("puddle", "wet"));
  store->on_robot({"move(hall)", FailureKind::kNone, ""});
  const RunRecord run = ok(store->start_run("supermarket", "paper", {{"seed", 7}}));
  const OrderRecord o = ok(store->create_order("soda", "kiosk"));
  store->on_situation({"serve", "take_order", SituationKind::kListening, 0, "start"});
  store->on_cycle(cycle_event());
  store->on_help({{1, "serve", "find_item", Term("where", {Term("soda")}), "nowhere"}, false, {}});
  ASSERT_TRUE(store->flush());
  const auto j = ok(store->export_run(run.id));
  EXPECT_EQ(j["format"], "situate-run");
  EXPECT_EQ(j["run"]["id"], run.id);
  EXPECT_EQ(j["run"]["config"]["seed"], 7);
  ASSERT_EQ(j["cycles"].size(), 1u);
  EXPECT_TRUE(j["cycles"][0]["trees"]["planning"]["tree"]["nodes"].is_array());
  ASSERT_EQ(j["orders"].size(), 1u);
  EXPECT_EQ(j["orders"][0]["id"], o.id);
  EXPECT_EQ(j["events"].size(), 3u);  // situation, cycle, help: not the other run's robot event
  EXPECT_EQ(j["help_requests"].size(), 1u);
  // It survives a text round trip (what --export-run writes).
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
  EXPECT_THAT(store->export_run(other.id + 100).error().str(), HasSubstr("no run"));
}

TEST(Errors, AFullDatabaseIsAClearErrorNotACrash) {
  testing::TempDb tmp("disk_full");
  // A cap on the file's pages stands in for a full disk: SQLite reports SQLITE_FULL either way.
  auto store = open_store({.path = tmp.path(), .max_page_count = 40});
  ok(store->start_run("supermarket", "paper"));
  const std::string big(3000, 'x');
  Result<OrderRecord> r = store->create_order(big, "kiosk");
  for (int i = 0; i < 200 && r.ok(); ++i) r = store->create_order(big, "kiosk");
  ASSERT_FALSE(r.ok()) << "the cap was never reached";
  EXPECT_THAT(r.error().str(), HasSubstr("full"));
  EXPECT_THAT(r.error().str(), HasSubstr("INSERT INTO orders"));
  // The writer reports it too, and goes on.
  for (int i = 0; i < 20; ++i) store->on_cycle(cycle_event());
  store->flush();
  const WriterStats s = store->writer_stats();
  EXPECT_GT(s.failed, 0u);
  EXPECT_THAT(s.last_error, HasSubstr("full"));
  // Reads still work, and the file is sound.
  EXPECT_TRUE(store->list_orders().ok());
  EXPECT_EQ(ok(store->integrity_check()), "ok");
}

TEST(Errors, ALockedDatabaseIsReportedAfterTheBusyTimeout) {
  testing::TempDb tmp("locked");
  auto store = open_store({.path = tmp.path(), .busy_timeout_ms = 50});
  ok(store->start_run("supermarket", "paper"));
  auto other = sqlite::Database::open(tmp.path(), 50);
  sqlite::Transaction hold(other,
                           sqlite::Transaction::Mode::kImmediate);  // another writer holds the lock
  const auto r = store->create_order("soda", "kiosk");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().str(), HasSubstr("locked"));
  // Readers are not blocked by a writer in WAL mode.
  EXPECT_TRUE(store->list_orders().ok());
}

// An operator reading the journal learns that events are being lost, and when they stop being.
TEST(Errors, TheWriterSaysWhenItFailsAndWhenItWritesAgain) {
  testing::TempDb tmp("writer_log");
  std::mutex mutex;
  std::vector<std::string> lines;
  auto store =
      open_store({.path = tmp.path(), .busy_timeout_ms = 50, .log = [&](const std::string& line) {
                    std::lock_guard lk(mutex);
                    lines.push_back(line);
                  }});
  ok(store->start_run("supermarket", "paper"));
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
