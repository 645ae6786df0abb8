// The newest N of each table kept, the rest deleted by id.
#include "storage/retention.hpp"

#include <string>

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
  // The newest `keep` rows of a table of the store's own (never a caller's name) stay.
  const auto keep_newest = [&](const char* table, std::size_t keep) {
    const std::string t = table;
    db.prepare("DELETE FROM " + t + " WHERE id <= (SELECT id FROM " + t +
               " ORDER BY id DESC LIMIT 1 OFFSET ?1)")
        .bind_all(limit(keep))
        .run();
    return db.changes();
  };
  if (settings.max_cycles > 0) r.cycles_deleted = keep_newest("cycles", settings.max_cycles);
  if (settings.max_events > 0) r.events_deleted = keep_newest("events", settings.max_events);
  return r;
}

}  // namespace situate::storage
