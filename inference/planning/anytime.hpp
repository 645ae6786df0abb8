#pragma once
// Anytime search: weighted A* that tightens, an algorithm of its own over the search driver.
// One search per weight (decreasing, ending at 1), each on the same state space and heuristic,
// pruned by the incumbent's cost; the incumbent is replaced only by a cheaper plan. Each search
// that stops also proves a lower bound on the optimal cost (Search::lower_bound), so the answer
// carries the ratio of its cost to that bound whenever it is cut short.
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/heuristic.hpp"
#include "inference/planning/search.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::planning {

struct AnytimeOutcome {
  bool found = false;          // some plan was found
  Cost incumbent = kInfinite;  // the cost of the best plan found
  Cost lower = 0;              // the best proven lower bound on the optimal cost
  // incumbent / lower, or the last finished search's weight when that is tighter; 1 once the
  // plan is proven optimal; infinity without a plan.
  double bound = std::numeric_limits<double>::infinity();
  int iterations = 0;     // weighted searches that finished
  bool finished = false;  // the last search finished: the plan is optimal, or none exists
};

// `improved(search, goal)` is called each time a cheaper plan is found, while its search is
// alive (the caller keeps the path and tree it needs). `h0` is h of the initial state. The
// expansions of every search are added to `stats`.
AnytimeOutcome anytime_search(const StateSpace& space, const AdmissibleHeuristic& h, Cost h0,
                              const std::vector<double>& weights, std::size_t max_nodes,
                              StopCheck& stop, StageStats& stats,
                              const std::function<void(const Search&, NodeId)>& improved);

}  // namespace situate::planning
