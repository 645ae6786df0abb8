#pragma once
// The algorithms that are one search of the driver, configured (Fast Downward's eager search
// with its open list and evaluator): breadth-first and depth-first branch and bound, the
// paper's whole planning tree, and A* on the admissible heuristic.
#include "inference/planning/planner.hpp"

namespace situate::planning {

// The planning tree breadth-first, keeping the cheapest plan and pruning paths that already
// cost as much: exact once it ran to its end.
class BreadthFirstPlanner final : public Planner {
 public:
  PlannerOutcome plan(const StateSpace& space, const PlannerSettings& settings, StopCheck& stop,
                      StageStats& stats) const override;
};

// The same depth-first.
class DepthFirstPlanner final : public Planner {
 public:
  PlannerOutcome plan(const StateSpace& space, const PlannerSettings& settings, StopCheck& stop,
                      StageStats& stats) const override;
};

// The whole tree, no pruning: the test oracle.
class ExhaustivePlanner final : public Planner {
 public:
  PlannerOutcome plan(const StateSpace& space, const PlannerSettings& settings, StopCheck& stop,
                      StageStats& stats) const override;
};

// Best-first on g + h with duplicate detection; h is admissible and consistent, so its first
// plan is optimal.
class AStarPlanner final : public Planner {
 public:
  PlannerOutcome plan(const StateSpace& space, const PlannerSettings& settings, StopCheck& stop,
                      StageStats& stats) const override;
};

}  // namespace situate::planning
