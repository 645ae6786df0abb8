#pragma once
// The original implementation's baseline: every permutation of the bag, each entry exactly once
// with its first applicable grounding, the cheapest kept (n! orderings).
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/planner.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::planning {

// The operators of the cheapest ordering, its cost in `best_cost` (kInfinite: none works).
std::vector<OpId> permutations_baseline(const StateSpace& sp, StageStats& stats, Cost& best_cost,
                                        StopCheck& stop);

// The baseline as the planner's algorithm: exact once it tried every ordering; no tree.
class PermutationsPlanner final : public Planner {
 public:
  PlannerOutcome plan(const StateSpace& space, const PlannerSettings& settings, StopCheck& stop,
                      StageStats& stats) const override;
};

}  // namespace situate::planning
