#pragma once
// The log of what the dialogue manager did: the events table (every event, oldest first, read
// "since id" by whoever follows it) and the cycles table (each inference cycle with its three
// trees, which the cycle's event only summarizes). Written by the event writer, read here.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inference/result.hpp"
#include "inference/task/event_sink.hpp"
#include "storage/request_db.hpp"

namespace situate {

struct CycleRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  int number = 0;
  std::int64_t started_ms = 0;
  std::string task, situation, trigger;
  std::string outcome;         // ok, no_diagnosis, no_plan
  nlohmann::json observation;  // what was observed (see CycleEvent)
  nlohmann::json chosen;       // {diagnosis:[..], decision:[..], plan:[..]}
  nlohmann::json scores;       // as cycle_to_json's "scores"
  nlohmann::json timings;      // as cycle_to_json's "stats"
  nlohmann::json emotions;     // as cycle_to_json's "emotions"
  nlohmann::json trees;        // {diagnosis, decision, planning} with their trees; null in lists
};

struct EventRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  std::int64_t time_ms = 0;
  std::string type;  // emotion, situation, cycle, order, help, robot
  nlohmann::json payload;
};

// Which cycles list_cycles() answers; a filter added here is one more term of its WHERE.
struct CycleQuery {
  std::int64_t run_id = 0;     // 0: every run
  std::int64_t before_id = 0;  // 0: from the newest; else only ids below (paging)
  int limit = 50;
};

nlohmann::json to_json(const CycleRecord& c);  // includes "trees" when present
nlohmann::json to_json(const EventRecord& e);

class EventLog {
 public:
  explicit EventLog(storage::RequestDb& db) : db_(db) {}

  Result<std::vector<CycleRecord>> list_cycles(const CycleQuery& q = {});  // newest first, no trees
  Result<std::optional<CycleRecord>> get_cycle(std::int64_t id);           // with trees
  // Oldest first, with id > after_id.
  Result<std::vector<EventRecord>> events_since(std::int64_t after_id, int limit = 1000);

 private:
  storage::RequestDb& db_;
};

namespace storage {

// On a connection the caller holds, inside its transaction (the event writer's, an export's).
// A cycle with its trees (each cut to `tree_limit` nodes); returns the row's id.
std::int64_t insert_cycle(sqlite::Database& db, std::int64_t run_id, std::int64_t time_ms,
                          const CycleEvent& e, std::size_t tree_limit);
void insert_event(sqlite::Database& db, std::int64_t run_id, std::int64_t time_ms, const char* type,
                  const nlohmann::json& payload);
// One run's rows as to_json gives them, oldest first (cycles with their trees), for an export.
nlohmann::json cycles_of_run(sqlite::Database& db, std::int64_t run_id);
nlohmann::json events_of_run(sqlite::Database& db, std::int64_t run_id);

}  // namespace storage
}  // namespace situate
