#pragma once
// Plan repair: a plan made cheaper piece by piece (after Nakhost and Mueller's plan
// neighbourhood graph search, 2010). A window of consecutive steps is planned again by the
// search driver: from the state before its first step to exactly the state after its last,
// with only the bag entries the window uses, pruned at the window's own cost. A step's cost
// depends only on the state it is taken in, so the steps after the window stay valid and cost
// what they did: a cheaper window is a cheaper plan. The windows slide over the plan, half a
// window at a time; a pass that finds nothing widens them.
//
// The anytime planner repairs each plan its weighted searches find (inference/planning/
// anytime.hpp): a weighted search pairs and orders the trips badly where its weight lets it,
// and those are the mistakes a window sees.
#include <cstddef>
#include <functional>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/ids.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::planning {

struct RepairOptions {
  std::size_t first_window = 12;    // steps in a window at first
  std::size_t max_window = 48;      // the widest window (wider windows cost more per search)
  std::size_t window_nodes = 2000;  // each window search's node budget
  std::size_t memory_bytes = 0;     // each window search's memory limit (0: none)
};

struct RepairOutcome {
  Cost before = kInfinite;  // the plan's cost before and after
  Cost after = kInfinite;
  int windows = 0;   // window searches run
  int improved = 0;  // windows that found a cheaper way
};

// The cost of `ops` from the task's initial state to its goal; kInfinite when a step does not
// apply where it is taken or the last state is not the goal.
Cost plan_cost(const StateSpace& space, const std::vector<OpId>& ops);

// Makes the valid plan `ops` cheaper in place, as far as the windows go or until `stop`;
// `improved(ops, cost)` is called after each cheaper window. The window searches' expansions
// are added to `stats`.
RepairOutcome repair_plan(const StateSpace& space, std::vector<OpId>& ops,
                          const RepairOptions& options, StopCheck& stop, StageStats& stats,
                          const std::function<void(const std::vector<OpId>&, Cost)>& improved = {});

}  // namespace situate::planning
