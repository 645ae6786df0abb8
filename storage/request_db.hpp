#pragma once
// The request connection: one synchronous=FULL connection to the store's WAL database, behind
// a mutex, for everything a caller waits on (runs, orders, help answers, reads, retention,
// export). A write here has been fsynced to the WAL when the call returns. It also holds the
// current run, which new orders, help requests and events are logged under.
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <type_traits>
#include <utility>

#include "inference/result.hpp"
#include "storage/sqlite.hpp"
#include "storage/store_settings.hpp"

namespace situate::storage {

// Opens a connection to settings.path in WAL mode with foreign keys on: synchronous=FULL when
// `durable` (the request connection), NORMAL otherwise (the event writer's). Throws.
sqlite::Database open_connection(const StoreSettings& settings, bool durable);

class RequestDb {
 public:
  // `db` opened durable and migrated; the current run is the newest run in it (0: none), so
  // a restarted server logs on under it until a new run starts.
  RequestDb(StoreSettings settings, sqlite::Database db);
  RequestDb(const RequestDb&) = delete;
  RequestDb& operator=(const RequestDb&) = delete;

  // Runs `f(db)` under the lock; any exception becomes an Error naming the database.
  template <class F>
  auto with(F&& f) -> Result<std::invoke_result_t<F, sqlite::Database&>> {
    std::lock_guard lk(mutex_);
    try {
      return std::forward<F>(f)(db_);
    } catch (const std::exception& e) {
      return Error{settings_.path, "", e.what()};
    }
  }

  const StoreSettings& settings() const { return settings_; }
  // The run events are logged under; 0 before any run. Read by the event writer too.
  const std::atomic<std::int64_t>& current_run() const { return run_id_; }
  void set_current_run(std::int64_t id) { run_id_ = id; }

 private:
  StoreSettings settings_;
  std::mutex mutex_;  // guards db_
  sqlite::Database db_;
  std::atomic<std::int64_t> run_id_{0};
};

}  // namespace situate::storage
