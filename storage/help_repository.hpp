#pragma once
// The help_requests table: the help-recovery protocol's questions to a person, their answers,
// and those nobody answered in time. A request is written by whichever connection sees it
// first (record() on the request connection, the event writer for on_help), keyed by the run
// and the dialogue manager's own request id, so it is one row however often it is told.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inference/result.hpp"
#include "inference/task/event_sink.hpp"
#include "storage/request_db.hpp"

namespace situate {

// A help request's status: pending, answered, expired (nobody answered within the timeout).
struct HelpRecord {
  std::int64_t id = 0;  // the store's id (what the API names)
  std::int64_t run_id = 0;
  std::int64_t request_id = 0;  // the dialogue manager's HelpRequest::id within the run
  std::string task, situation, question, reason;
  std::string status;
  std::optional<std::string> answer;
  std::int64_t created_ms = 0;
  std::optional<std::int64_t> answered_ms;
};

// Which help requests list() answers; a filter added here is one more term of its WHERE.
struct HelpQuery {
  std::string status;  // "": any
};

nlohmann::json to_json(const HelpRecord& h);

class HelpRepository {
 public:
  explicit HelpRepository(storage::RequestDb& db) : db_(db) {}

  // Writes a help request (or its answer) at once, durably, and returns its id: the server
  // announces a help request with the id an operator answers it by. on_help() may follow with
  // the same event (it then only logs it). Error when no run has started.
  Result<std::int64_t> record(const HelpEvent& e);
  Result<std::vector<HelpRecord>> list(const HelpQuery& q = {});  // newest first
  Result<std::optional<HelpRecord>> get(std::int64_t id);
  // pending -> answered, durably. Error when there is no such request or it is not pending.
  Result<HelpRecord> answer(std::int64_t id, const std::string& answer);
  // pending -> expired (nobody answered in time), durably: true when it was pending, false
  // when an answer came first.
  Result<bool> expire(std::int64_t id);

 private:
  storage::RequestDb& db_;
};

namespace storage {

// On a connection the caller holds, inside its transaction (the event writer's, an export's).
// A help request as the dialogue manager reports it (raised, or answered) into help_requests;
// the row's id, or nullopt when none is there.
std::optional<std::int64_t> upsert_help(sqlite::Database& db, std::int64_t run_id,
                                        const HelpEvent& e, std::int64_t time_ms);
// One run's help requests as to_json gives them, oldest first, for an export.
nlohmann::json help_of_run(sqlite::Database& db, std::int64_t run_id);

}  // namespace storage
}  // namespace situate
