#pragma once
// Seeded generators of supermarket problems, for property tests and benchmarks at scale.
//
// A template Domain (the shipped supermarket) gives the rules, scoring features, decision rules,
// primitives and goal actions; the generator replaces the store: S shelves along aisles, one
// category per shelf, N items, the customer point and the warehouse. Pure and deterministic:
// the same spec and template give the same problem on every machine (std::mt19937_64 is
// specified by the standard; the distributions are not, so the generator draws through its
// own integer arithmetic).
#include <cstdint>
#include <string>
#include <vector>

#include "inference/decision.hpp"
#include "inference/domain.hpp"
#include "inference/knowledge.hpp"
#include "inference/result.hpp"
#include "inference/state.hpp"

namespace situate {

struct GeneratorSpec {
  int shelves = 3;     // S >= 1, shelves shelf1..shelfS, four to an aisle
  int items = 5;       // N >= 1, items item1..itemN, categories round robin over the shelves
  int misplaced = 2;   // K: reported items that are really on another shelf (needs S >= 2)
  int unreported = 1;  // U: items placed without being reported
  int requests = 1;    // R: items customers ask for (reported ones), R >= 1
  std::uint64_t seed = 1;
  int restock =
      0;  // W: further items waiting in the warehouse (last: specs list S, N, K, U, R, seed)
};

struct GeneratedProblem {
  Domain domain;
  WorldState state;
  // The ground truth the robot does not know: item -> shelf it is really on.
  std::vector<Placement> truth;
};

// Builds a supermarket after `spec` from `templ` (its diagnosis rules and scoring features,
// decision rules and bonuses, primitives and goal actions are kept; locations, categories, items
// and explicit travel costs are replaced; travel is Euclidean over the positions).
//
// The state: the assistant reports the N-U reported items at their home shelves, shelf by
// shelf; in truth K of them are on another shelf and the U unreported ones on random shelves.
// The first request is a misplaced item when K > 0; the robot stands at that item's reported
// shelf and observes its true contents (the paper's moment of failure).
// With W > 0 the store has W more items, item(N+1)..item(N+W), known to be in the warehouse
// (state facts believed_at(I,warehouse)); the cycle leaves them alone, restock_problem() plans
// carrying them.
// Errors (a value, not a crash) when the counts do not fit: K + U > N, R > N - U, K > 0 with
// one shelf, non-positive S, N or R.
Result<GeneratedProblem> generate_supermarket(const Domain& templ, const GeneratorSpec& spec);

// A small planning problem: `goals` goal actions on distinct items of a generated store
// (bring to the customer or rearrange to another shelf, from random believed shelves), the
// robot at a random location. `facts` is what plan() starts from.
struct PlanProblem {
  Domain domain;
  FactBase facts;
  std::string robot_at;
  std::vector<GoalAction> goals;
};

struct PlanProblemSpec {
  int shelves = 3;  // locations = shelves + customer + warehouse
  int items = 5;
  int goals = 2;  // <= items
  std::uint64_t seed = 1;
};

Result<PlanProblem> plan_problem(const Domain& templ, const PlanProblemSpec& spec);

// Restocking: the robot at the warehouse, every item believed there carried to its home shelf
// (one rearrange goal each, as the dialogue manager's restock does). A pickup-and-delivery
// problem for the two arms.
PlanProblem restock_problem(const GeneratedProblem& store);

}  // namespace situate
