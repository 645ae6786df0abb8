#pragma once
// The database schema, versioned by PRAGMA user_version. Migration i (1-based) takes a
// database from version i-1 to version i; each runs in its own transaction together with the
// user_version bump, so a crash leaves the database at one version or the next, never between.
#include <string_view>
#include <vector>

#include "storage/sqlite.hpp"

namespace situate::storage {

struct Migration {
  int version;           // the version this migration produces
  std::string_view why;  // one line, for the log
  std::string_view sql;
};

// Every migration, oldest first.
const std::vector<Migration>& migrations();
int latest_schema_version();

// Brings `db` to `target` (default: the latest), applying the missing migrations in order.
// Returns the version found before. Throws sqlite::Error, or std::runtime_error when the
// database is newer than this program knows (it is never downgraded).
int migrate(sqlite::Database& db, int target = -1);

}  // namespace situate::storage
