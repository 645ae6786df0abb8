#pragma once
// The planner's one interface (Fast Downward's search algorithm): an algorithm takes the
// grounded task's state space under the request's limits and stop, and gives back its plan as
// operators, what it proved about it, and the part of the planning tree it explored. The
// driver (inference/planning.cpp) grounds the request, runs the class the registry holds for
// the configured algorithm (registry.hpp) and turns the operators into the plan's steps; it
// never asks which algorithm it ran.
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/ids.hpp"
#include "inference/planning/search.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::planning {

// The request's configuration, as the algorithms read it.
struct PlannerSettings {
  SearchLimits limits;            // for each search
  StopCondition stop;             // the deadline and cancel flag (anytime gives shares of it)
  std::size_t tree_nodes = 2000;  // explored nodes the outcome's tree keeps
  // Anytime's: its weights, its A* probe's node budget, whether it repairs plans, and whom it
  // tells each time its best plan gets cheaper (that cost, and h at the start).
  std::vector<double> anytime_weights;
  std::size_t anytime_probe_nodes = 0;
  bool repair = true;
  std::function<void(Cost cost, Cost start_lower)> improved;
};

struct PlannerOutcome {
  // A plan the algorithm answers with. Stopped from outside, only an algorithm that can bound
  // its plan so far answers (anytime); a stopped search's best so far is no answer.
  bool found = false;
  std::vector<OpId> ops;  // the plan, from the task's initial state to its goal
  // The plan is no path of `tree` (plan repair made it): the driver draws it beside the tree.
  bool draw_plan = false;
  InferenceTree tree;  // the explored part of the planning tree (none for permutations)
  // plan cost <= bound x optimal (PlanningResult::bound); and what PlanningResult says of the
  // other fields.
  double bound = std::numeric_limits<double>::infinity();
  double lower_bound = 0.0;
  double start_heuristic = 0.0;
  int iterations = 0;
  int repaired_windows = 0;
  bool out_of_memory = false;
};

class Planner {
 public:
  virtual ~Planner() = default;
  // Plans on `space` under `settings`, polling `stop`; adds its expansions to `stats` and says
  // there whether it ran to its end (stats.exhausted).
  virtual PlannerOutcome plan(const StateSpace& space, const PlannerSettings& settings,
                              StopCheck& stop, StageStats& stats) const = 0;
};

}  // namespace situate::planning
