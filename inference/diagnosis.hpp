#pragma once
// Diagnosis: abduction from what is seen to what must have happened (the paper, section 3).
//
// The paper's tree. Working backwards in time from the current observation, each node of the
// diagnosis tree adds one earlier action of the unseen agent: an action that explains an
// observed fact through a rule A -> O, a visit (move) that opens the context in which such
// actions happened, or an element of the set S of possible actions on unobserved contexts and
// unaccounted items. "A move cannot be preceded by a move": every visit is followed by at
// least one action in its context. Every context is visited at most once; an observed
// context's segment holds exactly its observed facts (in the order seen), an observed empty
// context is never visited, and the current observation's segment is the latest. Within one
// context the actions follow the order of the assistant's report, strictly (a symmetry the
// tree does not branch over; so two unreported items, which share the last rank, never share
// a context).
//
// Every node where all observations are explained and the earliest action is a visit is a
// complete hypothesis; items it does not place are hypothesized lost. Hypotheses are ranked
// by the domain's weighted scoring features (higher score first, scores within 1e-9 tie); ties go
// to the shorter route for the agent (from its origin, through the contexts in time order, the
// current one last; within 1e-9), then to the alphabetically first sequence key (the
// time-ordered "action@context " tokens, visits included).
//
// The exact method (DiagnosisMethod::kExact, the default) returns the same best hypothesis
// without building every ordering. With contexts, a hypothesis's score depends only on the
// choices: each observed fact's explanation, and for each unaccounted item one explanation at
// one unobserved context, or lost. Count, prior and support features add up per choice; the
// distribution feature sum_g |h_g - r_g| is bounded below by excess + max(0, deficit - M)
// (counts only grow, and each of the M facts still to come lowers the deficit by at most one).
// With one penalised distribution feature (weight w < 0) and one fact per action, a tighter
// bound: each remaining choice scores at most its best value + w unless it closes a deficit
// (then at most value - w), and at most deficit_g choices close one in group g (at most the
// whole deficit in all): the best gains under those caps are added.
//  1. Branch and bound over the choices (observed facts, then items in report order; options
//     tried best-first by their value given the current counts) keeps the incumbent under the
//     full order (score, route, key); a subtree is cut when its bound is below the best score
//     by more than 1e-9, or, when it can only tie and travel obeys the triangle inequality,
//     when the route through the contexts it already visits is longer than the incumbent's.
//     Two unreported items (equal rank) never share a context, as in the tree.
//  2. The route depends only on the set of visited contexts: the minimum, with the current
//     context last, is a Held-Karp dynamic programme b(R, v) (cost from v through R to the
//     current context), evaluated lazily and shared by all hypotheses.
//  3. Among the minimum routes of one choice, the smallest key is rebuilt greedily from the
//     origin: the next context is the one with the smallest segment string that can still
//     finish within the minimum (the segment strings begin with distinct visits, so comparing
//     keys segment by segment is comparing the strings).
// The final hypothesis is rebuilt as a tree path and scored by the tree's own evaluation. The
// tree itself is built only up to DiagnosisOptions::display_nodes for display, and the chosen
// path is grafted into it (and marked) when the cut left it out. Domains without contexts (the
// puddle), stores with more than 16 visitable contexts, and context names whose visit strings
// are prefixes of one another use the full tree.
#include <map>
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
