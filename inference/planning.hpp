#pragma once
// Planning: goal actions decomposed into primitive actions, searched as a tree (the paper,
// section 3).
//
// Each goal action decomposes into primitives that go into the bag B (identical ones once).
// A plan draws from B under each primitive's constraints: its preconditions over the facts
// (search only where the item is believed; release only what is held), where the robot must
// be, what may not come right before it (no move right after a move) and what must (grasp
// right after search). Non-repeatable primitives are used exactly once; repeatable ones
// (moves) at least once and again when needed. Every node of the planning tree carries the
// probability of success, the time and the reward of its path.
//
// A plan's cost, which every algorithm minimises, is the sum over its steps of
//   time + risk_weight * -ln(success) + carry_weight * (facts carried) * time,
// computed in whole micro-units so that equal plans tie exactly; remaining ties go to the
// plan found first with successors in bag order.
//
// Algorithms, each a class behind one interface (inference/planning/planner.hpp), registered
// under the names configuration uses (inference/planning/registry.hpp), as Fast Downward's
// search algorithms and plugins; the single searches configure one driver (an open list and
// evaluators):
//   bfs, dfs     the planning tree breadth- or depth-first, keeping the cheapest plan and
//                pruning paths that already cost as much (exact: costs are non-negative)
//   astar        best-first on g + h with duplicate detection; h is admissible and consistent
//                (proof at AdmissibleHeuristic::evaluate, inference/planning/heuristic.cpp),
//                so the first plan is optimal.
//                h counts the steps still owed, the cheapest walk over the places still to visit
//                with the trips back to a pickup place that the arms' capacity forces (and, with
//                one depot, at most as many deliveries per trip as the robot can carry), and the
//                carrying from each item's pickup to its drop-off
//   exhaustive   the whole tree, no pruning: the test oracle
//   permutations the original implementation's baseline: every permutation of B, each entry
//                exactly once, checked for validity (n!)
//   anytime      A* for at most PlanningOptions::anytime_probe_nodes nodes and a tenth of
//                the time left (a small task ends there, optimal), then weighted A* (f = g + w h)
//                that tightens: one search per weight of PlanningOptions::anytime_weights
//                (decreasing, ending at 1; by default 5 for a first plan, then 1), each pruned by
//                the best plan so far, each plan a weighted search finds made cheaper by plan
//                repair (inference/planning/plan_repair.hpp; with a deadline, wider windows for a
//                quarter of the time left); a weighted search out of nodes hands over to the last.
//                It reports the best plan and a proven bound (see PlanningResult::bound). With time
//                to finish it ends optimal.
//
// Every search stops when PlanningOptions::stop says so (polled before every node and child,
// early enough to free its memory by the deadline), at the node
// budget or at the memory limit: found = false and problem "cancelled" / "deadline" / the
// budget / the memory, except that the anytime search keeps its best plan so far (found = true,
// problem names why it stopped early).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/goal_action.hpp"
#include "inference/knowledge.hpp"
#include "inference/planning/admissible_cost.hpp"
#include "inference/planning/algorithm.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate {

struct PlanStep {
  Term action;        // full term, e.g. release(soup,shelf2)
  std::string label;  // contract action string, e.g. release(soup)
  double success = 1.0;
  double time = 0.0;
  double reward = 0.0;
};

struct Plan {
  std::vector<PlanStep> steps;
  double probability = 1.0;  // of every step succeeding
  double time = 0.0;
  double reward = 0.0;
  double cost = 0.0;
};

struct PlanningResult {
  bool found = false;
  std::string problem;           // why no plan, when !found
  std::vector<std::string> bag;  // B, as full terms, in decision order
  Plan plan;
  SearchAlgorithm algorithm = SearchAlgorithm::kAstar;
  // plan.cost <= bound x the optimal cost: 1 when the algorithm is exact and ran to the end;
  // for anytime, the weight of the last weighted search that finished (1 once the search at
  // weight 1 finishes or a search finds nothing cheaper than the plan it had), infinity when
  // no plan was found. Weighted A* with an admissible h, reopening states reached more
  // cheaply, returns at most w x optimal; a search pruned at the incumbent's cost U that
  // finds nothing proves U optimal (the optimal path was cut only if its f <= C* reached U).
  // Anytime also proves a lower bound L on the optimal cost (see Search::lower_bound in
  // planning.cpp) and bound <= cost / L.
  double bound = 1.0;
  double lower_bound = 0.0;    // anytime: proven lower bound on the optimal cost (0: none)
  int iterations = 0;          // anytime: weighted searches that finished
  int repaired_windows = 0;    // anytime: windows of plan repair that made the plan cheaper
  bool out_of_memory = false;  // a search stopped at the memory limit
  double start_heuristic =
      0.0;  // astar, anytime: h at the start, a lower bound on the optimal cost
  StopReason stopped_by = StopReason::kNone;  // a deadline or cancellation that stopped a search
  InferenceTree tree;                         // the explored part of the planning tree
  StageStats stats;
};

struct PlanningOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::kAstar;
  std::size_t max_nodes = 0;  // 0: the domain's planning.max_nodes
  // How many explored nodes the result keeps for display: 2000, like the diagnosis's display
  // tree and situate-infer's --tree-limit (4096 cost a tenth of the 8/30/8/3 cycle).
  std::size_t tree_nodes = 2000;
  StopCondition stop;  // deadline and cancel flag
  // kAnytime, each >= 1: a weighted search for a first plan, then A* pruned by the repaired plan
  // (weights between them cost more nodes than they save: BENCHMARKS.md).
  std::vector<double> anytime_weights = {5.0, 1.0};
  // kAnytime: A* first, for at most this many nodes (0: none); small tasks end there, optimal.
  std::size_t anytime_probe_nodes = 50000;
  bool repair = true;  // kAnytime: repair each weighted search's plan
  // Bytes each search may take (0: the domain's planning.max_memory_mb).
  std::size_t max_memory_bytes = 0;
  // kAnytime: called each time the best plan gets cheaper (its cost, the proven lower bound so
  // far, the microseconds since planning started), on the planning thread.
  std::function<void(double cost, double lower_bound, double microseconds)> progress;
};

// Plans for `goals` from the robot's position and the knowledge `facts` (believed_at,
// holding, free arms, ...). Free arms are added for every domain arm that holds nothing.
PlanningResult plan(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                    const std::vector<GoalAction>& goals, const PlanningOptions& options = {});

}  // namespace situate
