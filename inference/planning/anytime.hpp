#pragma once
// Anytime search: weighted A* that tightens, an algorithm of its own over the search driver.
// One search per weight (decreasing, ending at 1), each on the same state space and heuristic,
// pruned by the incumbent's cost; the incumbent is replaced only by a cheaper plan, except that
// the last search, at weight 1, is pruned just above it and returns A*'s own plan (so when it is
// that search that proves the optimum, the answer is the one A* gives; an earlier search that
// finds nothing below the incumbent proves the incumbent optimal and ends the search, and then
// the plan may differ from A*'s by a tie). Each plan a weighted search finds is repaired
// (inference/planning/plan_repair.hpp) before the next search, which the cheaper incumbent
// prunes harder. Each search that stops also proves a lower bound on the optimal cost
// (Search::lower_bound), so the answer carries the ratio of its cost to that bound whenever it
// is cut short.
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/evaluator.hpp"
#include "inference/planning/plan_repair.hpp"
#include "inference/planning/planner.hpp"
#include "inference/planning/search.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::planning {

struct AnytimeOptions {
  // First, A* for at most this many nodes (0: none) and, with a deadline, at most probe_share
  // of the time left: a small task ends there, optimal, at A*'s own cost; a large one keeps the
  // probe's lower bound and goes on with the weights, which find a first plan sooner.
  std::size_t probe_nodes = 50000;
  double probe_share = 0.1;
  std::vector<double> weights = {5.0, 1.0};  // each >= 1
  SearchLimits limits;                       // for each search
  bool repair = true;                        // repair the plans of the weighted searches
  // Repair first with small windows searches (repair_options), then, when there is a deadline,
  // with windows of up to wide_window_nodes nodes for at most repair_share of the time left.
  RepairOptions repair_options;
  std::size_t wide_window_nodes = 50000;
  double repair_share = 0.25;
  StopCondition stop;  // the planner's deadline and cancel flag, for the repair's share
};

struct AnytimeOutcome {
  bool found = false;          // some plan was found
  Cost incumbent = kInfinite;  // the cost of the best plan found
  std::vector<OpId> ops;       // the best plan found
  bool repaired = false;       // it came from plan repair, not straight from a search
  Cost lower = 0;              // the best proven lower bound on the optimal cost
  // incumbent / lower, or the last finished search's weight when that is tighter; 1 once the
  // plan is proven optimal; infinity without a plan.
  double bound = std::numeric_limits<double>::infinity();
  int iterations = 0;          // weighted searches that finished
  int repaired_windows = 0;    // windows of plan repair that found a cheaper way
  bool finished = false;       // the last search finished: the plan is optimal, or none exists
  bool out_of_memory = false;  // a search stopped at the memory limit
};

// `found(search, goal)` is called each time a search finds the plan that becomes the
// incumbent, while the search is alive (the caller keeps the tree it shows); `improved(cost)`
// each time the incumbent gets cheaper, by a search or by repair. `h0` is h of the initial
// state. The expansions of every search are added to `stats`.
AnytimeOutcome anytime_search(const StateSpace& space, const Evaluator& h, Cost h0,
                              const AnytimeOptions& options, StopCheck& stop, StageStats& stats,
                              const std::function<void(const Search&, NodeId)>& found,
                              const std::function<void(Cost)>& improved = {});

// The planner's anytime algorithm: anytime_search on the admissible heuristic, configured by
// the request (PlannerSettings), its plan the best one found, with its bound.
class AnytimePlanner final : public Planner {
 public:
  PlannerOutcome plan(const StateSpace& space, const PlannerSettings& settings, StopCheck& stop,
                      StageStats& stats) const override;
};

}  // namespace situate::planning
