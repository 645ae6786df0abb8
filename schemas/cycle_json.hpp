#pragma once
// A daily-life inference cycle as JSON: what `situate-infer --json` prints, what the server
// logs and serves. Trees are bounded to `tree_limit` nodes each; the chosen path is always kept.
#include <nlohmann/json.hpp>

#include "inference/cycle.hpp"

namespace situate {

nlohmann::json tree_to_json(const InferenceTree& tree, std::size_t limit);
nlohmann::json stats_to_json(const StageStats& s);
nlohmann::json cycle_to_json(const CycleResult& cycle, std::size_t tree_limit = 2000);

}  // namespace situate
