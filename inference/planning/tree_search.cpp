#include "inference/planning/tree_search.hpp"

#include <limits>

#include "inference/planning/explored_tree.hpp"
#include "inference/planning/heuristic.hpp"

namespace situate::planning {

namespace {

constexpr double kNoBound = std::numeric_limits<double>::infinity();

// One search under `config`: its plan (none when a stop from outside cut it), the tree it
// explored, whether the memory limit ended it.
PlannerOutcome one_search(const StateSpace& space, const SearchConfig& config,
                          const PlannerSettings& settings, StopCheck& stop, StageStats& stats) {
  PlannerOutcome out;
  Search search(space, config, settings.limits, stop);
  const NodeId goal = search.search(stats);
  out.out_of_memory = search.out_of_memory();
  out.tree = explored_tree(space, search, goal, settings.tree_nodes);
  out.ops = search.path_to(goal);
  out.found = goal.valid() && stop.reason() == StopReason::kNone;
  return out;
}

// A search that keeps the cheapest plan is exact once it ran to its end.
PlannerOutcome exact_when_exhausted(PlannerOutcome out, const StageStats& stats) {
  out.bound = out.found && stats.exhausted ? 1.0 : kNoBound;
  return out;
}

}  // namespace

PlannerOutcome BreadthFirstPlanner::plan(const StateSpace& space, const PlannerSettings& settings,
                                         StopCheck& stop, StageStats& stats) const {
  return exact_when_exhausted(one_search(space, breadth_first(), settings, stop, stats), stats);
}

PlannerOutcome DepthFirstPlanner::plan(const StateSpace& space, const PlannerSettings& settings,
                                       StopCheck& stop, StageStats& stats) const {
  return exact_when_exhausted(one_search(space, depth_first(), settings, stop, stats), stats);
}

PlannerOutcome ExhaustivePlanner::plan(const StateSpace& space, const PlannerSettings& settings,
                                       StopCheck& stop, StageStats& stats) const {
  return exact_when_exhausted(one_search(space, exhaustive(), settings, stop, stats), stats);
}

PlannerOutcome AStarPlanner::plan(const StateSpace& space, const PlannerSettings& settings,
                                  StopCheck& stop, StageStats& stats) const {
  const AdmissibleHeuristic h(space.task(), space);
  const Cost h0 = h.evaluate(space.initial());
  PlannerOutcome out = one_search(space, astar(h), settings, stop, stats);
  out.start_heuristic = from_units(h0);
  out.bound = out.found ? 1.0 : kNoBound;  // the first goal popped is optimal
  return out;
}

}  // namespace situate::planning
