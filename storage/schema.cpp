#include "storage/schema.hpp"

#include <stdexcept>
#include <string>

namespace situate::storage {

namespace {

// Version 1: runs, cycles, events, orders. Times are milliseconds since the Unix epoch;
// JSON columns hold text. AUTOINCREMENT so that ids are never reused after retention deletes
// rows (a client may still hold an order id; events are read "since id").
constexpr std::string_view kV1 = R"sql(
CREATE TABLE runs (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,
  started INTEGER NOT NULL,
  domain  TEXT NOT NULL,
  world   TEXT NOT NULL,
  config  TEXT NOT NULL DEFAULT '{}'
);
CREATE TABLE cycles (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  run_id         INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  number         INTEGER NOT NULL,
  started        INTEGER NOT NULL,
  task           TEXT NOT NULL DEFAULT '',
  situation      TEXT NOT NULL DEFAULT '',
  trigger        TEXT NOT NULL DEFAULT '',
  observation    TEXT NOT NULL DEFAULT '{}',
  diagnosis_tree TEXT NOT NULL DEFAULT '{}',
  decision_tree  TEXT NOT NULL DEFAULT '{}',
  planning_tree  TEXT NOT NULL DEFAULT '{}',
  chosen         TEXT NOT NULL DEFAULT '{}',
  scores         TEXT NOT NULL DEFAULT '{}',
  timings        TEXT NOT NULL DEFAULT '{}',
  outcome        TEXT NOT NULL DEFAULT ''
);
CREATE TABLE events (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,
  run_id  INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  time    INTEGER NOT NULL,
  type    TEXT NOT NULL,
  payload TEXT NOT NULL DEFAULT '{}'
);
CREATE TABLE orders (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,
  run_id  INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  item    TEXT NOT NULL,
  status  TEXT NOT NULL,
  reason  TEXT NOT NULL DEFAULT '',
  created INTEGER NOT NULL,
  updated INTEGER NOT NULL
);
)sql";

// Version 2: the help-recovery protocol's requests and answers, who placed each order, the
// emotions of each cycle, and the indexes the server's queries and the cascades need.
constexpr std::string_view kV2 = R"sql(
ALTER TABLE orders ADD COLUMN client_role TEXT NOT NULL DEFAULT '';
ALTER TABLE cycles ADD COLUMN emotions TEXT NOT NULL DEFAULT '[]';
CREATE TABLE help_requests (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  run_id     INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  request_id INTEGER NOT NULL,
  task       TEXT NOT NULL DEFAULT '',
  situation  TEXT NOT NULL DEFAULT '',
  question   TEXT NOT NULL,
  reason     TEXT NOT NULL DEFAULT '',
  status     TEXT NOT NULL,
  answer     TEXT,
  created    INTEGER NOT NULL,
  answered   INTEGER,
  UNIQUE (run_id, request_id)
);
CREATE INDEX cycles_by_run ON cycles(run_id, id);
CREATE INDEX events_by_run ON events(run_id, id);
CREATE INDEX orders_by_run ON orders(run_id);
CREATE INDEX orders_by_status ON orders(status);
CREATE INDEX help_by_status ON help_requests(status);
)sql";

// Version 3: which client placed each order (the token's name, e.g. kiosk-1), so that a kiosk
// reads its own orders only.
constexpr std::string_view kV3 = R"sql(
ALTER TABLE orders ADD COLUMN client TEXT NOT NULL DEFAULT '';
CREATE INDEX orders_by_client ON orders(client, id);
)sql";

}  // namespace

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> all = {
      {1, "runs, cycles, events, orders", kV1},
      {2, "help requests, order client roles, cycle emotions, indexes", kV2},
      {3, "the client that placed each order", kV3},
  };
  return all;
}

int latest_schema_version() {
  return migrations().back().version;
}

int migrate(sqlite::Database& db, int target) {
  if (target < 0) target = latest_schema_version();
  const int found = static_cast<int>(db.query_int("PRAGMA user_version"));
  if (found > latest_schema_version())
    throw std::runtime_error(db.path() + ": schema version " + std::to_string(found) +
                             " is newer than this program's " +
                             std::to_string(latest_schema_version()));
  for (const Migration& m : migrations()) {
    if (m.version <= found || m.version > target) continue;
    sqlite::Transaction tx(db);
    // Another process may have migrated while we waited for the lock.
    if (db.query_int("PRAGMA user_version") >= m.version) continue;
    db.exec(m.sql);
    db.exec("PRAGMA user_version = " + std::to_string(m.version));
    tx.commit();
  }
  return found;
}

}  // namespace situate::storage
