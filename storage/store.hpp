#pragma once
// The SQLite store: the dialogue manager's EventSink (a background writer, so the cycle never
// waits on disk) and the repositories the server reads and writes, one per thing stored:
// runs (and a run's export), orders, help requests, and the log of events and cycles.
//
// Two connections to one WAL database (storage/schema.hpp its tables):
//  - the request connection (synchronous=FULL), behind a mutex, for everything a caller waits
//    on: runs, orders, help answers, reads, retention, export. A write here has been fsynced
//    to the WAL when the call returns, so an order acknowledged after orders().create()
//    survives kill -9 and power loss.
//  - the writer connection (synchronous=NORMAL), owned by the writer thread, for the event log.
//    A committed batch survives kill -9 (WAL frames are in the OS once COMMIT returns); only a
//    power cut can lose the last batches. An event is committed a few milliseconds after it is
//    queued; flush() waits for that.
//
// Errors are values: every repository call returns Result<...> whose Error message carries
// SQLite's message and the SQL (full disk, locked database, ...). Nothing here crashes on them.
#include <memory>
#include <string>

#include "inference/result.hpp"
#include "inference/task/event_sink.hpp"
#include "storage/event_log.hpp"
#include "storage/event_writer.hpp"
#include "storage/help_repository.hpp"
#include "storage/order_repository.hpp"
#include "storage/request_db.hpp"
#include "storage/retention.hpp"
#include "storage/row.hpp"
#include "storage/run_repository.hpp"
#include "storage/store_settings.hpp"

namespace situate {

class Store final : public EventSink {
 public:
  // Opens the database (WAL, foreign keys, busy timeout), creates or migrates the schema and
  // starts the writer thread. The newest run stays current until runs().start(), so a
  // restarted server logs on. Errors: the file cannot be opened, is not a database, or its
  // schema is newer than this program.
  static Result<std::unique_ptr<Store>> open(StoreSettings settings);
  ~Store() override;  // stop()
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // The repositories, on the request connection. They live as long as the store.
  RunRepository& runs() { return runs_; }
  OrderRepository& orders() { return orders_; }
  HelpRepository& help() { return help_; }
  EventLog& log() { return log_; }

  // --- EventSink: each call copies the event into the writer's queue and returns; never
  // blocks on disk or on a full queue (a full queue drops the event and counts it). Events
  // are logged under the current run; before any run they are dropped.
  void on_situation(const SituationEvent& e) override;
  void on_emotion(const EmotionChange& e) override;
  void on_cycle(const CycleEvent& e) override;
  void on_help(const HelpEvent& e) override;
  void on_order(const OrderEvent& e) override;
  void on_robot(const RobotEvent& e) override;

  // The writer (storage/event_writer.hpp): flush() waits until every event queued before the
  // call is committed or has failed (false at once when paused or stopped with events
  // queued); stop() writes what is queued and ends the thread (idempotent; later events are
  // dropped); pause_writer() holds events in the queue until resume_writer().
  bool flush();
  void stop();
  void pause_writer();
  void resume_writer();
  WriterStats writer_stats() const;

  // Retention now, on the request connection (runs().start() and the writer apply it too).
  Result<RetentionReport> apply_retention();
  // "ok", or what PRAGMA integrity_check found.
  Result<std::string> integrity_check();
  int schema_version();

 private:
  Store(StoreSettings settings, sqlite::Database request, sqlite::Database writer);
  storage::RequestDb db_;
  RunRepository runs_{db_};
  OrderRepository orders_{db_};
  HelpRepository help_{db_};
  EventLog log_{db_};
  storage::EventWriter writer_;
};

}  // namespace situate
