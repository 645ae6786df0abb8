// The connections' settings, and the request connection's current run.
#include "storage/request_db.hpp"

#include <stdexcept>
#include <string>

namespace situate::storage {

sqlite::Database open_connection(const StoreSettings& settings, bool durable) {
  auto db = sqlite::Database::open(settings.path, settings.busy_timeout_ms);
  const std::string mode = db.query_text("PRAGMA journal_mode=WAL");
  if (mode != "wal")
    throw std::runtime_error(db.path() + ": cannot use WAL mode (journal_mode is " + mode + ")");
  db.exec(durable ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
  db.exec("PRAGMA foreign_keys=ON");
  if (settings.max_page_count > 0)
    db.query_int("PRAGMA max_page_count=" + std::to_string(settings.max_page_count));
  return db;
}

RequestDb::RequestDb(StoreSettings settings, sqlite::Database db)
    : settings_(std::move(settings)), db_(std::move(db)) {
  run_id_ = db_.query_int("SELECT COALESCE(MAX(id), 0) FROM runs");
}

}  // namespace situate::storage
