// The planner's heuristic (AdmissibleHeuristic in inference/planning/heuristic.cpp: steps owed,
// trips the arms' capacity forces, carrying) on many seeded small problems, restocking and
// ordinary:
//  - A* returns the same optimal cost as BFS and, where it finishes, the whole tree;
//  - h at the start never exceeds the optimal cost;
//  - h is consistent on every edge A* explored: h(parent) <= step cost + h(child), so g + h
//    never decreases from a node to its child (and with h = 0 at goals, h is admissible);
//  - on restocking, the bound at the start is close to the optimum (the trips and carrying
//    count), which is what lets anytime prove its bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "inference/cycle.hpp"
#include "inference/generator.hpp"
#include "inference/planning.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

constexpr double kEps = 1e-6;

PlanningResult run(const PlanProblem& p, SearchAlgorithm a) {
  PlanningOptions o;
  o.algorithm = a;
  o.tree_nodes = 1u << 20;  // keep the whole explored tree: every edge is checked
  return plan(p.domain, p.facts, p.robot_at, p.goals, o);
}

double h_of(const TreeNode& n) {
  auto it = n.values.find("h");
  return it == n.values.end() ? 0.0 : it->second;  // h = 0 is not stored
}

// g + h never decreases along an explored edge (the root's children against h at the start).
// Returns the number of edges checked.
int expect_consistent(const PlanningResult& astar) {
  int edges = 0;
  for (const TreeNode& n : astar.tree.nodes) {
    const double parent_f = n.parent < 0
                                ? astar.start_heuristic
                                : astar.tree.nodes[static_cast<std::size_t>(n.parent)].score +
                                      h_of(astar.tree.nodes[static_cast<std::size_t>(n.parent)]);
    EXPECT_GE(n.score + h_of(n), parent_f - kEps) << n.label << ": f decreased from its parent";
    ++edges;
  }
  return edges;
}

void expect_exact_and_consistent(const PlanProblem& p, const PlanningResult& oracle, int& edges) {
  const PlanningResult a = run(p, SearchAlgorithm::kAstar);
  ASSERT_EQ(a.found, oracle.found) << a.problem;
  if (!oracle.found) return;
  EXPECT_DOUBLE_EQ(a.plan.cost, oracle.plan.cost);
  EXPECT_LE(a.start_heuristic, oracle.plan.cost + kEps) << "h at the start overestimates";
  EXPECT_GT(a.start_heuristic, 0.0);
  // Along the optimal path, h(n) <= C* - g(n): the rest of an optimal plan is optimal from n.
  for (const auto id : a.tree.chosen) {
    const TreeNode& n = a.tree.nodes[static_cast<std::size_t>(id)];
    EXPECT_LE(n.score + h_of(n), oracle.plan.cost + kEps) << n.label << ": h overestimates";
  }
  edges += expect_consistent(a);
}

class PlanningHeuristic : public ::testing::Test {
 protected:
  Domain templ_ = testing::shipped_domain("supermarket");
};

// Restocking W = 1..4 items with two arms, stores of 2-5 shelves, against BFS (exact) and for
// one item the whole tree.
TEST_F(PlanningHeuristic, RestockingIsExactAndConsistent) {
  int problems = 0, edges = 0;
  for (int items = 1; items <= 4; ++items)
    for (int shelves = 2; shelves <= 5; ++shelves)
      for (std::uint64_t seed = 1; seed <= (items <= 3 ? 6u : shelves <= 3 ? 2u : 0u); ++seed) {
        SCOPED_TRACE("W=" + std::to_string(items) + " shelves=" + std::to_string(shelves) +
                     " seed=" + std::to_string(seed));
        GeneratorSpec spec{shelves, shelves, 0,
                           0,       1,       seed * 131 + static_cast<std::uint64_t>(items)};
        spec.restock = items;
        const PlanProblem p = restock_problem(testing::generated(templ_, spec));
        const PlanningResult oracle = run(p, SearchAlgorithm::kBfs);
        ASSERT_TRUE(oracle.stats.exhausted);
        ASSERT_TRUE(oracle.found) << oracle.problem;
        if (items == 1) {
          const PlanningResult whole = run(p, SearchAlgorithm::kExhaustive);
          ASSERT_TRUE(whole.stats.exhausted);
          EXPECT_DOUBLE_EQ(whole.plan.cost, oracle.plan.cost);
        }
        expect_exact_and_consistent(p, oracle, edges);
        ++problems;
      }
  EXPECT_EQ(problems, 76);
  EXPECT_GT(edges, 4000);
}

// Ordinary plan problems (bring / rearrange, robot anywhere), against the whole tree.
TEST_F(PlanningHeuristic, GoalActionsAreExactAndConsistent) {
  int problems = 0, edges = 0;
  for (int goals = 1; goals <= 3; ++goals)
    for (int shelves = 1; shelves <= 4; ++shelves)
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const std::uint64_t s = seed * 7919 + static_cast<std::uint64_t>(goals * 10 + shelves);
        auto p = plan_problem(templ_, {shelves, 5, goals, s});
        ASSERT_TRUE(p) << p.error().str();
        SCOPED_TRACE("goals=" + std::to_string(goals) + " shelves=" + std::to_string(shelves) +
                     " seed=" + std::to_string(s));
        const PlanningResult oracle =
            run(*p, goals <= 2 ? SearchAlgorithm::kExhaustive : SearchAlgorithm::kBfs);
        ASSERT_TRUE(oracle.stats.exhausted);
        expect_exact_and_consistent(*p, oracle, edges);
        ++problems;
      }
  EXPECT_EQ(problems, 120);
  EXPECT_GT(edges, 5000);
}

// The trips, the deliveries per trip and the carrying count: on the benchmark's restocking store
// (8 shelves) the bound at the start is within 3 % of the optimum, where counting each place
// once gave 80-93 % (W = 8: 123.5 of 153.17).
TEST_F(PlanningHeuristic, RestockingBoundAtTheStartIsClose) {
  for (int items = 2; items <= 8; items += 2) {
    SCOPED_TRACE("W=" + std::to_string(items));
    GeneratorSpec spec{8, 8, 0, 0, 1, 1};
    spec.restock = items;
    const PlanProblem p = restock_problem(testing::generated(templ_, spec));
    const PlanningResult a = run(p, SearchAlgorithm::kAstar);
    ASSERT_TRUE(a.found) << a.problem;
    EXPECT_LE(a.start_heuristic, a.plan.cost + kEps);
    EXPECT_GE(a.start_heuristic, 0.97 * a.plan.cost);
  }
}

// The trips to a place where several items are delivered (the customer): on generated stores
// where customers ask for four to eight items, more than the arms hold, the bound at the start
// is within 10 % of the optimum (0.92-0.96 of it; 0.81-0.93 without the trips), and it stays
// consistent.
TEST_F(PlanningHeuristic, TripsToWhereItemsAreDeliveredCount) {
  double worst = 1.0;
  int edges = 0;
  for (int requests = 4; requests <= 8; requests += 2)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const GeneratedProblem g = testing::generated(templ_, {12, 48, 0, 0, requests, seed});
      SCOPED_TRACE("requests=" + std::to_string(requests) + " seed=" + std::to_string(seed));
      CycleOptions o;
      o.planning.tree_nodes = 1u << 20;
      const CycleResult r = run_cycle(g.domain, g.state, o);
      ASSERT_TRUE(r.planning.found) << r.planning.problem;
      const PlanningResult& a = r.planning;
      EXPECT_LE(a.start_heuristic, a.plan.cost + kEps);
      worst = std::min(worst, a.start_heuristic / a.plan.cost);
      edges += expect_consistent(a);
    }
  RecordProperty("worst_start_ratio", std::to_string(worst));
  std::printf("worst h(start) / optimum: %.3f over %d edges\n", worst, edges);
  EXPECT_GE(worst, 0.9);
}

// Anytime reports h at the start as a lower bound, and its lower bound is never above the optimum.
TEST_F(PlanningHeuristic, AnytimeLowerBoundStartsAtTheHeuristic) {
  GeneratorSpec spec{6, 6, 0, 0, 1, 3};
  spec.restock = 4;
  const PlanProblem p = restock_problem(testing::generated(templ_, spec));
  const PlanningResult exact = run(p, SearchAlgorithm::kAstar);
  ASSERT_TRUE(exact.found);
  for (const std::size_t budget : {std::size_t{1}, std::size_t{50}, std::size_t{0}}) {
    PlanningOptions o;
    o.algorithm = SearchAlgorithm::kAnytime;
    o.max_nodes = budget;
    const PlanningResult r = plan(p.domain, p.facts, p.robot_at, p.goals, o);
    SCOPED_TRACE("budget " + std::to_string(budget));
    EXPECT_DOUBLE_EQ(r.start_heuristic, exact.start_heuristic);
    EXPECT_GE(r.lower_bound, r.start_heuristic - kEps);
    EXPECT_LE(r.lower_bound, exact.plan.cost + kEps);
    EXPECT_EQ(r.stopped_by, StopReason::kNone);  // a node budget is not a stop condition
    if (r.found) {
      EXPECT_LE(r.plan.cost, r.bound * exact.plan.cost + kEps);
    }
  }
}

}  // namespace
}  // namespace situate
