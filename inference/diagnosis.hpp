#pragma once
// Diagnosis: abduction from what is seen to what must have happened (the paper, section 3).
//
// The parts, in inference/diagnosis/:
//   problem.*           what was seen and its explanations, built once and read by both methods
//   explanation.*       the rules A -> O that explain a fact seen
//   full_tree.*         the paper's tree (the reference method, and the tree shown)
//   branch_and_bound.*  the exact method: the same best hypothesis without every ordering
//   routes.*            the agent's shortest route through a set of contexts
//   shortest_paths.*    the shortest path through a set of points (Held-Karp, branch and bound)
//   ranking.*           the order on hypotheses: score, then route, then sequence key
//
// The exact method (DiagnosisMethod::kExact, the default) returns the hypothesis the full tree
// would rank first. Its final hypothesis is rebuilt as a tree path and scored by the tree's own
// evaluation. The tree itself is built only up to DiagnosisOptions::display_nodes for display,
// and the chosen path is grafted into it (and marked) when the cut left it out. Domains without
// contexts (the puddle), stores with more than kMaxRoutePoints visitable contexts, and context
// names whose visit strings are prefixes of one another use the full tree.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/state.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate {

struct DiagnosedAction {
  Term action;                 // e.g. misplace(soda)
  std::string context;         // where it happened ("" in a domain without visits)
  std::vector<Term> produces;  // what it made true, e.g. on(soda,shelf2)
};

struct Hypothesis {
  std::vector<DiagnosedAction> actions;       // in time order (earliest first)
  std::map<std::string, std::string> placed;  // unaccounted item -> context it was put in
  std::vector<std::string> lost;              // unaccounted items placed nowhere
  std::vector<double> features;               // one per scoring feature of the domain
  double score = 0.0;
  double route = 0.0;
};

struct DiagnosisResult {
  // True: `best` explains the observations. It is the best hypothesis (proven) when
  // stats.exhausted; a search stopped before the end (a deadline, a cancel, the exact method's
  // budget) answers with the best it had found, if it had found one, and says so: exhausted false,
  // `problem` the reason's word, score_found and score_bound.
  bool found = false;
  std::string problem;  // why there is no answer, or why the answer is not proven the best
  Hypothesis best;
  std::vector<std::string> feature_names;
  std::vector<std::string> unaccounted;  // items expected somewhere but not seen
  std::vector<std::string> candidates;   // the set S, as action strings (context in @)
  std::size_t hypotheses = 0;            // complete hypotheses evaluated (see diagnose)
  // Stopped from outside: why; problem is its word ("deadline", "cancelled"). A budget that
  // stops the search is no stop from outside: kNone, problem "budget".
  StopReason stopped = StopReason::kNone;
  // A search that did not finish: the best score it had found (none before its first
  // hypothesis) and a proven upper bound on the score of any hypothesis, the best included (the
  // incumbent's and the bounds of every subtree left unexplored; the paper's tree cut at its
  // budget or stopped gives the exact method's bound before any choice, when the store has
  // contexts).
  std::optional<double> score_found, score_bound;
  InferenceTree tree;
  StageStats stats;
};

enum class DiagnosisMethod {
  kExact,     // branch and bound over assignments, orderings recovered (see above)
  kFullTree,  // the paper's whole tree, up to DiagnosisSpec::max_tree_nodes (the reference)
};

struct DiagnosisOptions {
  DiagnosisMethod method = DiagnosisMethod::kExact;
  // kExact: the tree is kept for display only, up to this many nodes plus the chosen path.
  std::size_t display_nodes = 2000;
  // kExact: a budget of branch-and-bound nodes (0: none); past it the answer is the best
  // hypothesis found, problem "budget" (see DiagnosisResult).
  std::size_t max_nodes = 0;
  // Deadline and cancel flag: problem "deadline"/"cancelled", `stopped` the reason, and the best
  // hypothesis found as the answer when there is one (found true, not exhausted).
  StopCondition stop;
  // Once it has a hypothesis, it also stops by then (the cycle's share of its deadline for the
  // diagnosis); until then only `stop` does, since without a hypothesis the cycle has nothing
  // to decide or plan for.
  std::optional<StopCondition::Clock::time_point> answer_by;
};

// kExact: `stats` counts the branch-and-bound nodes, `hypotheses` its complete assignments
// plus the display tree's complete nodes; stats.exhausted is true (the answer is exact) unless
// it was stopped (then the tree is only the answer's path) or fell back to the full tree and
// that stopped at its budget. tree.truncated says the display tree was cut.
DiagnosisResult diagnose(const Domain& domain, const WorldState& state,
                         const DiagnosisOptions& options = {});

// The robot's picture of the world once the diagnosis is accepted: item -> location.
// Beliefs (or the report) overridden by what was seen, unaccounted items where the
// hypothesis put them; lost items are absent.
std::map<std::string, std::string> hypothesized_world(const Domain& domain, const WorldState& state,
                                                      const DiagnosisResult& diagnosis);

// What the accepted hypothesis makes true now, over the same picture of the world: the facts
// its actions produce, except that a fact on where an item is (the domain's `observes`
// pattern, on(I,N)) says where `world` (hypothesized_world) has the item, and is left out when
// the world has it nowhere. The actions explain the world as the agent left it; the robot may
// have moved an item since (taken cereal from shelf2, carried it, not seen it again), and a
// decision on where an item was would be one the planner, which starts from the world, cannot
// carry out.
std::vector<Term> hypothesized_facts(const Domain& domain, const DiagnosisResult& diagnosis,
                                     const std::map<std::string, std::string>& world);

}  // namespace situate
