#pragma once
// An evaluator gives the search driver h(s), a lower bound on the cost still to pay from a
// state (Fast Downward's evaluators). The planner's own is AdmissibleHeuristic (heuristic.hpp);
// plan repair plans a window of a plan towards one state with a lighter one (plan_repair.cpp).
#include <cstddef>

#include "inference/planning/cost.hpp"
#include "inference/planning/state_space.hpp"

namespace situate::planning {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // h(s); kInfinite for a dead end.
  virtual Cost evaluate(const State& s) const = 0;
  // Its caches and scratch, counted in the searches' memory.
  virtual std::size_t memory_bytes() const = 0;
};

}  // namespace situate::planning
