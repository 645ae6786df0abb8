#pragma once
// Retention: the store keeps the newest runs, cycles and events (StoreSettings' limits) and
// deletes the rest; a run's cycles, events, orders and help requests go with it (ON DELETE
// CASCADE). Applied when a run starts, by the event writer as it goes, and on request.
#include <cstdint>

#include "storage/sqlite.hpp"
#include "storage/store_settings.hpp"

namespace situate {

struct RetentionReport {
  std::int64_t runs_deleted = 0;
  std::int64_t cycles_deleted = 0;
  std::int64_t events_deleted = 0;
};

namespace storage {

// Deletes what is over the limits in `settings` (0: no limit), never the run `keep_run`. On a
// connection the caller holds; inside the caller's transaction when it has one.
RetentionReport retain(sqlite::Database& db, const StoreSettings& settings, std::int64_t keep_run);

}  // namespace storage
}  // namespace situate
