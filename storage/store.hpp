#pragma once
// The SQLite store: the dialogue manager's EventSink (a background writer, so the cycle never
// waits on disk) and the repositories the server reads and writes.
//
// Two connections to one WAL database:
//  - the request connection (synchronous=FULL), behind a mutex, for everything a caller waits
//    on: runs, orders, help answers, reads, retention, export. A write here has been fsynced
//    to the WAL when the call returns, so an order acknowledged after create_order() survives
//    kill -9 and power loss.
//  - the writer connection (synchronous=NORMAL), owned by the writer thread, for the event log.
//    A committed batch survives kill -9 (WAL frames are in the OS once COMMIT returns); only a
//    power cut can lose the last batches. An event is committed a few milliseconds after it is
//    queued; flush() waits for that.
//
// Errors are values: every repository call returns Result<...> whose Error message carries
// SQLite's message and the SQL (full disk, locked database, ...). Nothing here crashes on them.
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inference/result.hpp"
#include "inference/task/event_sink.hpp"

namespace situate {

// Wall-clock milliseconds since 1970: the time stamp of every stored and streamed event.
std::int64_t now_ms();

// A warning in the process's log (logging/logging.hpp): the writer's default report.
void warn_in_log(const std::string& line);

struct StoreSettings {
  std::string path;            // the database file; created when missing
  int busy_timeout_ms = 5000;  // how long a statement waits for another writer's lock
  // Events waiting for the writer. When full, a new event is dropped and counted (the
  // producer never waits); at ~2 KB for an ordinary event and the trees' size for a cycle,
  // 8192 entries bound the queue's memory to tens of megabytes in the worst case.
  std::size_t queue_capacity = 8192;
  std::size_t max_runs = 100;  // retention: keep the newest N runs (0: no limit)
  std::size_t max_cycles =
      20000;  // retention: keep the newest M cycles over all runs (0: no limit)
  std::size_t max_events = 500000;  // retention: keep the newest events over all runs (0: no limit)
  std::size_t tree_limit = 2000;    // nodes kept per tree of a logged cycle (cycle_to_json)
  std::int64_t max_page_count = 0;  // a hard cap on the file's size in pages (0: SQLite's default)
  // Where the writer says that events could not be written (a full disk, a lock held too
  // long) and that it writes again: once when it starts failing, then at most once a minute
  // while it fails, and once when it recovers. Called on the writer thread. Default: a warning
  // in the process's log.
  std::function<void(const std::string&)> log = warn_in_log;
};

struct RunRecord {
  std::int64_t id = 0;
  std::int64_t started_ms = 0;
  std::string domain;
  std::string world;
  nlohmann::json config = nlohmann::json::object();
};

struct CycleRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  int number = 0;
  std::int64_t started_ms = 0;
  std::string task, situation, trigger;
  std::string outcome;         // ok, no_diagnosis, no_plan
  nlohmann::json observation;  // what was observed (see CycleEvent)
  nlohmann::json chosen;       // {diagnosis:[..], decision:[..], plan:[..]}
  nlohmann::json scores;       // as cycle_to_json's "scores"
  nlohmann::json timings;      // as cycle_to_json's "stats"
  nlohmann::json emotions;     // as cycle_to_json's "emotions"
  nlohmann::json trees;        // {diagnosis, decision, planning} with their trees; null in lists
};

struct EventRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  std::int64_t time_ms = 0;
  std::string type;  // emotion, situation, cycle, order, help, robot
  nlohmann::json payload;
};

// An order's status: accepted, in_progress, delivered, failed.
struct OrderRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  std::string item;
  std::string status;
  std::string reason;
  std::int64_t created_ms = 0;
  std::int64_t updated_ms = 0;
  std::string client_role;  // kiosk, operator, or "" when it came another way
  std::string client;       // the name of the token that placed it (kiosk-1), "" otherwise
};

// A help request's status: pending, answered, expired (nobody answered within the timeout).
struct HelpRecord {
  std::int64_t id = 0;  // the store's id (what the API names)
  std::int64_t run_id = 0;
  std::int64_t request_id = 0;  // the dialogue manager's HelpRequest::id within the run
  std::string task, situation, question, reason;
  std::string status;
  std::optional<std::string> answer;
  std::int64_t created_ms = 0;
  std::optional<std::int64_t> answered_ms;
};

struct WriterStats {
  std::uint64_t enqueued = 0;  // accepted into the queue
  std::uint64_t written = 0;   // committed
  std::uint64_t dropped = 0;   // refused: queue full, no run started, or after stop()
  std::uint64_t failed = 0;    // taken from the queue but not written (see last_error)
  std::size_t queued = 0;      // waiting now
  std::size_t capacity = 0;
  std::string last_error;
};

struct RetentionReport {
  std::int64_t runs_deleted = 0;
  std::int64_t cycles_deleted = 0;
  std::int64_t events_deleted = 0;
};

struct CycleQuery {
  std::int64_t run_id = 0;     // 0: every run
  std::int64_t before_id = 0;  // 0: from the newest; else only ids below (paging)
  int limit = 50;
};

struct OrderQuery {
  std::int64_t run_id = 0;  // 0: every run
  std::string status;       // "": any
  int limit = 100;
};

nlohmann::json to_json(const RunRecord& r);
nlohmann::json to_json(const CycleRecord& c);  // includes "trees" when present
nlohmann::json to_json(const EventRecord& e);
nlohmann::json to_json(const OrderRecord& o);
nlohmann::json to_json(const HelpRecord& h);

// A row's id as text (the API's path segments, an order id as InputEvent and OrderEvent carry
// it): decimal digits, above 0; nullopt otherwise.
std::optional<std::int64_t> parse_id(std::string_view s);

class Store final : public EventSink {
 public:
  // Opens the database (WAL, foreign keys, busy timeout), creates or migrates the schema and
  // starts the writer thread. Errors: the file cannot be opened, is not a database, or its
  // schema is newer than this program.
  static Result<std::unique_ptr<Store>> open(StoreSettings settings);
  ~Store() override;  // stop()
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // --- Runs. Events are logged under the current run; start one before the first event.
  Result<RunRecord> start_run(const std::string& domain, const std::string& world,
                              const nlohmann::json& config = nlohmann::json::object());
  std::int64_t current_run() const;
  Result<std::vector<RunRecord>> list_runs();
  Result<std::optional<RunRecord>> get_run(std::int64_t id);

  // --- EventSink: each call copies the event into the queue and returns; never blocks on
  // disk or on a full queue (a full queue drops the event and counts it).
  void on_situation(const SituationEvent& e) override;
  void on_emotion(const EmotionChange& e) override;
  void on_cycle(const CycleEvent& e) override;
  void on_help(const HelpEvent& e) override;
  void on_order(const OrderEvent& e) override;
  void on_robot(const RobotEvent& e) override;

  // Waits until every event queued before the call has been committed or has failed.
  // Returns false (at once) when the writer is paused or stopped with events still queued.
  bool flush();
  // Writes what is queued, then ends the writer thread. Later events are dropped. Idempotent.
  void stop();
  // The writer stops taking events (they queue, and drop when the queue is full) until
  // resume_writer(): for a backup, and for tests of a full queue.
  void pause_writer();
  void resume_writer();
  WriterStats writer_stats() const;

  // --- Cycles
  Result<std::vector<CycleRecord>> list_cycles(const CycleQuery& q = {});  // newest first, no trees
  Result<std::optional<CycleRecord>> get_cycle(std::int64_t id);           // with trees

  // --- Orders. create_order returns only after the order is committed with synchronous=FULL:
  // answer 202 after it, never before.
  Result<OrderRecord> create_order(const std::string& item, const std::string& client_role,
                                   const std::string& client = "");
  Result<std::optional<OrderRecord>> get_order(std::int64_t id);
  Result<std::vector<OrderRecord>> list_orders(const OrderQuery& q = {});  // newest first
  // Sets status and reason (durably). Error when there is no such order.
  Result<OrderRecord> update_order(std::int64_t id, const std::string& status,
                                   const std::string& reason = "");
  // Orders not yet delivered or failed, oldest first: on restart, resume them or fail them.
  Result<std::vector<OrderRecord>> pending_orders();
  // Marks every pending order failed with `reason`; returns them as they are now.
  Result<std::vector<OrderRecord>> fail_pending_orders(const std::string& reason);

  // --- Help requests (written by on_help; answered by an operator through the server)
  // Writes a help request (or its answer) at once, durably, on the request connection, and
  // returns its id: the server announces a help request with the id an operator answers it by.
  // on_help() may follow with the same event (it then only logs it).
  Result<std::int64_t> record_help(const HelpEvent& e);
  Result<std::vector<HelpRecord>> list_help(const std::string& status = "");  // newest first
  Result<std::optional<HelpRecord>> get_help(std::int64_t id);
  // pending -> answered, durably. Error when there is no such request or it is not pending.
  Result<HelpRecord> answer_help(std::int64_t id, const std::string& answer);
  // pending -> expired (nobody answered in time), durably: true when it was pending, false
  // when an answer came first.
  Result<bool> expire_help(std::int64_t id);

  // --- Events, oldest first, with id > after_id.
  Result<std::vector<EventRecord>> events_since(std::int64_t after_id, int limit = 1000);

  // --- Retention (also applied by start_run and by the writer as it goes) and export.
  Result<RetentionReport> apply_retention();
  // One run as JSON for offline study: {run, cycles (with trees), events, orders, help_requests}.
  Result<nlohmann::json> export_run(std::int64_t id);
  // "ok", or what PRAGMA integrity_check found.
  Result<std::string> integrity_check();
  int schema_version();

  struct Impl;

 private:
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace situate
