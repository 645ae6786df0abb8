#pragma once
// The runs table (one run: a domain and world served from start to reset, under which every
// order, cycle, event and help request is logged) and a run's export: all of its rows as one
// JSON document for offline study (storage/run_mcap.hpp makes the MCAP file of it).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inference/result.hpp"
#include "storage/request_db.hpp"

namespace situate {

struct RunRecord {
  std::int64_t id = 0;
  std::int64_t started_ms = 0;
  std::string domain;
  std::string world;
  nlohmann::json config = nlohmann::json::object();
};

nlohmann::json to_json(const RunRecord& r);

class RunRepository {
 public:
  explicit RunRepository(storage::RequestDb& db) : db_(db) {}

  // A new run, current from now on (events are logged under the current run: start one
  // before the first event); then applies retention, keeping it.
  Result<RunRecord> start(const std::string& domain, const std::string& world,
                          const nlohmann::json& config = nlohmann::json::object());
  std::int64_t current() const;           // 0 before any run
  Result<std::vector<RunRecord>> list();  // newest first
  Result<std::optional<RunRecord>> get(std::int64_t id);
  // One run as {format, schema_version, run, cycles (with trees), events, orders,
  // help_requests}, read in one transaction: a consistent snapshot while the writer goes on.
  Result<nlohmann::json> export_run(std::int64_t id);

 private:
  storage::RequestDb& db_;
};

}  // namespace situate
