#pragma once
// A daily-life inference cycle as JSON: what `situate-infer --json` prints, what the server
// logs and serves. Trees are bounded to `tree_limit` nodes each; the chosen path is always kept.
#include <nlohmann/json.hpp>

#include "inference/cycle.hpp"

namespace situate {

nlohmann::json tree_to_json(const InferenceTree& tree, std::size_t limit);
nlohmann::json stats_to_json(const StageStats& s);
// The planning stage's stats with what the planner proves: bound (plan cost <= bound x optimal,
// null without a plan), lower_bound (anytime's proven lower bound on the optimal cost, 0 when
// none), heuristic_at_start (A* and anytime: h at the start, also a lower bound),
// weighted_searches (anytime: searches that finished), repaired_windows (anytime: windows of
// plan repair that made the plan cheaper), out_of_memory (a search stopped at the memory
// limit), stopped_by ("deadline" / "cancelled" / null), besides the stage keys (peak_nodes and
// memory_bytes: the largest search's).
nlohmann::json planning_stats_to_json(const PlanningResult& p);
nlohmann::json cycle_to_json(const CycleResult& cycle, std::size_t tree_limit = 2000);

}  // namespace situate
