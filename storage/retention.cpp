// The newest N of each table kept, the rest deleted by id.
#include "storage/retention.hpp"

namespace situate::storage {

RetentionReport retain(sqlite::Database& db, const StoreSettings& settings, std::int64_t keep_run) {
  RetentionReport r;
  const auto limit = [](std::size_t n) { return static_cast<std::int64_t>(n); };
  if (settings.max_runs > 0) {
    db.prepare(
          "DELETE FROM runs WHERE id <> ?1 AND id <= (SELECT id FROM runs ORDER BY id DESC LIMIT 1 "
          "OFFSET ?2)")
        .bind_all(keep_run, limit(settings.max_runs))
        .run();
    r.runs_deleted = db.changes();
  }
  if (settings.max_cycles > 0) {
    db.prepare(
          "DELETE FROM cycles WHERE id <= (SELECT id FROM cycles ORDER BY id DESC LIMIT 1 OFFSET "
          "?1)")
        .bind_all(limit(settings.max_cycles))
        .run();
    r.cycles_deleted = db.changes();
  }
  if (settings.max_events > 0) {
    db.prepare(
          "DELETE FROM events WHERE id <= (SELECT id FROM events ORDER BY id DESC LIMIT 1 OFFSET "
          "?1)")
        .bind_all(limit(settings.max_events))
        .run();
    r.events_deleted = db.changes();
  }
  return r;
}

}  // namespace situate::storage
