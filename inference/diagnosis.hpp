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
  bool found = false;   // false: no hypothesis explains the observations
  std::string problem;  // why not, when found is false
  Hypothesis best;
  std::vector<std::string> feature_names;
  std::vector<std::string> unaccounted;    // items expected somewhere but not seen
  std::vector<std::string> candidates;     // the set S, as action strings (context in @)
  std::size_t hypotheses = 0;              // complete hypotheses evaluated (see diagnose)
  StopReason stopped = StopReason::kNone;  // stopped from outside: found = false, problem its word
  // Stopped during the exact method: the best score it had found (none before its first
  // hypothesis) and a proven upper bound on the score of any hypothesis, the best included.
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
  StopCondition stop;  // deadline and cancel flag: found = false, problem "cancelled"/"deadline"
};

// kExact: `stats` counts the branch-and-bound nodes, `hypotheses` its complete assignments
// plus the display tree's complete nodes; stats.exhausted is true (the answer is exact) unless
// it fell back to the full tree and that stopped at its budget. tree.truncated says the
// display tree was cut.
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
