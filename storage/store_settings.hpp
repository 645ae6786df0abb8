#pragma once
// How the store is opened and bounded: the file, the lock timeout, the writer's queue, the
// retention limits and where the writer reports trouble. Read by the request connection, the
// event writer and retention alike.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace situate {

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

}  // namespace situate
