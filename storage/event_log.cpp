// The events and cycles tables' SQL, on the request connection and the writer's.
#include "storage/event_log.hpp"

#include "schemas/cycle_json.hpp"
#include "storage/row.hpp"

namespace situate {

using nlohmann::json;

namespace {

constexpr const char* kEventColumns = "id, run_id, time, type, payload";
constexpr const char* kCycleColumns =
    "id, run_id, number, started, task, situation, trigger, outcome, observation, chosen, scores, "
    "timings, emotions";
constexpr const char* kTreeColumns = ", diagnosis_tree, decision_tree, planning_tree";

EventRecord read_event(const sqlite::Statement& s) {
  return {s.int64(0), s.int64(1), s.int64(2), s.text(3), storage::json_column(s, 4)};
}

CycleRecord read_cycle(const sqlite::Statement& s, bool with_trees) {
  using storage::json_column;
  CycleRecord c;
  c.id = s.int64(0);
  c.run_id = s.int64(1);
  c.number = static_cast<int>(s.int64(2));
  c.started_ms = s.int64(3);
  c.task = s.text(4);
  c.situation = s.text(5);
  c.trigger = s.text(6);
  c.outcome = s.text(7);
  c.observation = json_column(s, 8);
  c.chosen = json_column(s, 9);
  c.scores = json_column(s, 10);
  c.timings = json_column(s, 11);
  c.emotions = json_column(s, 12);
  if (with_trees)
    c.trees = {{"diagnosis", json_column(s, 13)},
               {"decision", json_column(s, 14)},
               {"planning", json_column(s, 15)}};
  return c;
}

std::string select_cycles(bool with_trees, const char* rest) {
  return std::string("SELECT ") + kCycleColumns + (with_trees ? kTreeColumns : "") +
         " FROM cycles " + rest;
}

std::string outcome_of(const CycleResult& r) {
  if (r.ok()) return "ok";
  return r.diagnosis.found ? "no_plan" : "no_diagnosis";
}

// What was observed when the cycle ran. CycleEvent carries the trigger only; the diagnosis
// records what it could not account for.
json observation_of(const CycleEvent& e) {
  return {{"trigger", e.trigger}, {"unaccounted", e.result.diagnosis.unaccounted}};
}

}  // namespace

json to_json(const CycleRecord& c) {
  json j = {{"id", c.id},
            {"run_id", c.run_id},
            {"number", c.number},
            {"started_ms", c.started_ms},
            {"task", c.task},
            {"situation", c.situation},
            {"trigger", c.trigger},
            {"outcome", c.outcome},
            {"ok", c.outcome == "ok"},
            {"observation", c.observation},
            {"chosen", c.chosen},
            {"scores", c.scores},
            {"timings", c.timings},
            {"emotions", c.emotions}};
  if (!c.trees.is_null()) j["trees"] = c.trees;
  return j;
}

json to_json(const EventRecord& e) {
  return {{"id", e.id},
          {"run_id", e.run_id},
          {"time_ms", e.time_ms},
          {"type", e.type},
          {"payload", e.payload}};
}

Result<std::vector<CycleRecord>> EventLog::list_cycles(const CycleQuery& q) {
  return db_.with([&](sqlite::Database& db) {
    std::vector<CycleRecord> out;
    auto s = db.prepare(select_cycles(
        false, "WHERE (?1 = 0 OR run_id = ?1) AND (?2 = 0 OR id < ?2) ORDER BY id DESC LIMIT ?3"));
    s.bind_all(q.run_id, q.before_id, q.limit);
    while (s.step()) out.push_back(read_cycle(s, false));
    return out;
  });
}

Result<std::optional<CycleRecord>> EventLog::get_cycle(std::int64_t id) {
  return db_.with([&](sqlite::Database& db) {
    auto s = db.prepare(select_cycles(true, "WHERE id = ?1"));
    s.bind(1, id);
    return s.step() ? std::optional<CycleRecord>(read_cycle(s, true))
                    : std::optional<CycleRecord>();
  });
}

Result<std::vector<EventRecord>> EventLog::events_since(std::int64_t after_id, int limit) {
  return db_.with([&](sqlite::Database& db) {
    std::vector<EventRecord> out;
    auto s = db.prepare(std::string("SELECT ") + kEventColumns +
                        " FROM events WHERE id > ?1 ORDER BY id LIMIT ?2");
    s.bind_all(after_id, limit);
    while (s.step()) out.push_back(read_event(s));
    return out;
  });
}

namespace storage {

std::int64_t insert_cycle(sqlite::Database& db, std::int64_t run_id, std::int64_t time_ms,
                          const CycleEvent& e, std::size_t tree_limit) {
  const json c = cycle_to_json(e.result, tree_limit);
  const json chosen = {
      {"diagnosis", c["diagnosis"]}, {"decision", c["decision"]}, {"plan", c["plan"]}};
  db.prepare(
        "INSERT INTO cycles(run_id, number, started, task, situation, trigger, observation, "
        "diagnosis_tree, decision_tree, planning_tree, chosen, scores, timings, outcome, "
        "emotions) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)")
      .bind_all(run_id, e.number, time_ms, e.task, e.situation, e.trigger, observation_of(e).dump(),
                c["detail"]["diagnosis"].dump(), c["detail"]["decision"].dump(),
                c["detail"]["planning"].dump(), chosen.dump(), c["scores"].dump(),
                c["stats"].dump(), outcome_of(e.result), c["emotions"].dump())
      .run();
  return db.last_insert_rowid();
}

void insert_event(sqlite::Database& db, std::int64_t run_id, std::int64_t time_ms, const char* type,
                  const json& payload) {
  db.prepare("INSERT INTO events(run_id, time, type, payload) VALUES (?1, ?2, ?3, ?4)")
      .bind_all(run_id, time_ms, type, payload.dump())
      .run();
}

json cycles_of_run(sqlite::Database& db, std::int64_t run_id) {
  json out = json::array();
  auto s = db.prepare(select_cycles(true, "WHERE run_id = ?1 ORDER BY id"));
  s.bind(1, run_id);
  while (s.step()) out.push_back(to_json(read_cycle(s, true)));
  return out;
}

json events_of_run(sqlite::Database& db, std::int64_t run_id) {
  json out = json::array();
  auto s = db.prepare(std::string("SELECT ") + kEventColumns +
                      " FROM events WHERE run_id = ?1 ORDER BY id");
  s.bind(1, run_id);
  while (s.step()) out.push_back(to_json(read_event(s)));
  return out;
}

}  // namespace storage
}  // namespace situate
