// The runs table's SQL and a run's export, on the request connection.
#include "storage/run_repository.hpp"

#include <stdexcept>

#include "storage/event_log.hpp"
#include "storage/help_repository.hpp"
#include "storage/order_repository.hpp"
#include "storage/retention.hpp"
#include "storage/row.hpp"
#include "storage/schema.hpp"

namespace situate {

using nlohmann::json;

namespace {

std::string select_runs(const char* rest) {
  return std::string("SELECT id, started, domain, world, config FROM runs ") + rest;
}

RunRecord read_run(const sqlite::Statement& s) {
  return {s.int64(0), s.int64(1), s.text(2), s.text(3), storage::json_column(s, 4)};
}

}  // namespace

json to_json(const RunRecord& r) {
  return {{"id", r.id},
          {"started_ms", r.started_ms},
          {"domain", r.domain},
          {"world", r.world},
          {"config", r.config}};
}

Result<RunRecord> RunRepository::start(const std::string& domain, const std::string& world,
                                       const json& config) {
  return db_.with([&](sqlite::Database& db) {
    RunRecord run{0, now_ms(), domain, world, config};
    {
      sqlite::Transaction tx(db);
      db.prepare("INSERT INTO runs(started, domain, world, config) VALUES (?1, ?2, ?3, ?4)")
          .bind_all(run.started_ms, domain, world, config.dump())
          .run();
      run.id = db.last_insert_rowid();
      tx.commit();
    }
    db_.set_current_run(run.id);
    sqlite::Transaction tx(db);
    storage::retain(db, db_.settings(), run.id);
    tx.commit();
    return run;
  });
}

std::int64_t RunRepository::current() const {
  return db_.current_run().load();
}

Result<std::vector<RunRecord>> RunRepository::list() {
  return db_.with([&](sqlite::Database& db) {
    std::vector<RunRecord> out;
    auto s = db.prepare(select_runs("ORDER BY id DESC"));
    while (s.step()) out.push_back(read_run(s));
    return out;
  });
}

Result<std::optional<RunRecord>> RunRepository::get(std::int64_t id) {
  return db_.with([&](sqlite::Database& db) {
    auto s = db.prepare(select_runs("WHERE id = ?1"));
    s.bind(1, id);
    return s.step() ? std::optional<RunRecord>(read_run(s)) : std::optional<RunRecord>();
  });
}

Result<json> RunRepository::export_run(std::int64_t id) {
  return db_.with([&](sqlite::Database& db) {
    sqlite::Transaction tx(db, sqlite::Transaction::Mode::kDeferred);
    auto r = db.prepare(select_runs("WHERE id = ?1"));
    r.bind(1, id);
    if (!r.step()) throw std::runtime_error("no run " + std::to_string(id));
    json out = {{"format", "situate-run"},
                {"schema_version", storage::latest_schema_version()},
                {"run", to_json(read_run(r))}};
    out["cycles"] = storage::cycles_of_run(db, id);
    out["events"] = storage::events_of_run(db, id);
    out["orders"] = storage::orders_of_run(db, id);
    out["help_requests"] = storage::help_of_run(db, id);
    tx.commit();
    return out;
  });
}

}  // namespace situate
