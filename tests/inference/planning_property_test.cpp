// Property tests on many seeded random small problems: A*, BFS and DFS find plans exactly as
// cheap as the whole planning tree (kExhaustive, the oracle); A*'s heuristic never
// overestimates along the optimal path; decide() and the power-set baseline agree.
#include <gtest/gtest.h>

#include <set>

#include "inference/cycle.hpp"
#include "inference/generator.hpp"
#include "tests/support/decision_checks.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

constexpr SearchAlgorithm kExact[] = {SearchAlgorithm::kAstar, SearchAlgorithm::kBfs,
                                      SearchAlgorithm::kDfs};

PlanningResult run(const PlanProblem& p, SearchAlgorithm a) {
  PlanningOptions o;
  o.algorithm = a;
  o.tree_nodes = 1u << 20;  // keep A*'s whole explored tree for the heuristic checks
  return plan(p.domain, p.facts, p.robot_at, p.goals, o);
}

double h_of(const TreeNode& n) {
  auto it = n.values.find("h");
  return it == n.values.end() ? 0.0 : it->second;  // h = 0 is not stored
}

// Along A*'s (optimal) path, g + h never exceeds the optimal cost C*: h(n) <= C* - g(n), the
// true cost still to pay from n on that path. f = g + h never decreases along it (consistency).
void expect_heuristic_admissible_on_path(const PlanningResult& astar, double optimal) {
  constexpr double kEps = 1e-6;
  double last_f = 0.0;
  ASSERT_FALSE(astar.tree.chosen.empty());
  for (const auto id : astar.tree.chosen) {
    const TreeNode& n = astar.tree.nodes[static_cast<std::size_t>(id)];
    const double f = n.score + h_of(n);
    EXPECT_LE(f, optimal + kEps) << n.label << ": h overestimates";
    EXPECT_GE(f, last_f - kEps) << n.label << ": f decreased along the path";
    last_f = f;
  }
  EXPECT_DOUBLE_EQ(h_of(astar.tree.nodes[static_cast<std::size_t>(astar.tree.chosen.back())]), 0.0);
  // Every explored node with a goal below it in the tree: h(n) <= g(goal) - g(n).
  std::vector<double> best_below(astar.tree.nodes.size(), 1e300);
  for (std::size_t i = astar.tree.nodes.size(); i-- > 0;) {
    const TreeNode& n = astar.tree.nodes[i];
    if (n.complete) best_below[i] = std::min(best_below[i], n.score);
    if (n.parent >= 0) {
      auto& up = best_below[static_cast<std::size_t>(n.parent)];
      up = std::min(up, best_below[i]);
    }
  }
  for (std::size_t i = 0; i < astar.tree.nodes.size(); ++i)
    if (best_below[i] < 1e300) {
      EXPECT_LE(astar.tree.nodes[i].score + h_of(astar.tree.nodes[i]), best_below[i] + kEps);
    }
}

class PlanningProperty : public ::testing::Test {
 protected:
  Domain templ_ = testing::shipped_domain("supermarket");
};

// Random goal sets (1-3 bring/rearrange actions) with random believed shelves and robot
// positions, in stores of 1-3 shelves (3-5 locations).
TEST_F(PlanningProperty, ExactAlgorithmsMatchTheWholeTree) {
  int problems = 0, with_plan = 0;
  for (int goals = 1; goals <= 3; ++goals)
    for (int shelves = 1; shelves <= 3; ++shelves)
      for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const std::uint64_t s = seed * 1000 + static_cast<std::uint64_t>(goals * 10 + shelves);
        auto p = plan_problem(templ_, {shelves, 4, goals, s});
        ASSERT_TRUE(p) << p.error().str();
        SCOPED_TRACE("goals=" + std::to_string(goals) + " shelves=" + std::to_string(shelves) +
                     " seed=" + std::to_string(s));
        const PlanningResult oracle = run(*p, SearchAlgorithm::kExhaustive);
        ASSERT_TRUE(oracle.stats.exhausted) << "the oracle must see the whole tree";
        ++problems;
        for (const auto a : kExact) {
          const PlanningResult r = run(*p, a);
          SCOPED_TRACE(to_string(a));
          ASSERT_EQ(r.found, oracle.found) << r.problem;
          EXPECT_TRUE(r.stats.exhausted);
          if (!oracle.found) continue;
          EXPECT_DOUBLE_EQ(r.plan.cost, oracle.plan.cost);
          EXPECT_GE(r.plan.steps.size(), r.bag.size());  // every entry of B at least once
          EXPECT_LE(r.stats.expanded, oracle.stats.expanded);
          if (a == SearchAlgorithm::kAstar)
            expect_heuristic_admissible_on_path(r, oracle.plan.cost);
        }
        if (oracle.found) ++with_plan;
      }
  EXPECT_GE(problems, 100);
  EXPECT_GE(with_plan, 100);
}

// The original's permutation baseline uses every bag entry exactly once; it can never beat the
// whole tree, which also allows extra moves, and where the tree's best plan uses every entry
// exactly once (as many steps as the bag has entries) it finds that cost. Only runs that found
// a plan are counted.
TEST_F(PlanningProperty, PermutationsNeverBeatTheWholeTree) {
  int compared = 0, equal = 0;
  for (int shelves = 1; shelves <= 3; ++shelves)
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      auto p = plan_problem(templ_, {shelves, 4, 1 + static_cast<int>(seed % 2), seed + 77});
      ASSERT_TRUE(p);
      const PlanningResult oracle = run(*p, SearchAlgorithm::kExhaustive);
      if (oracle.bag.size() > 9) continue;  // 9! orderings at most
      const PlanningResult perm = run(*p, SearchAlgorithm::kPermutations);
      SCOPED_TRACE("shelves=" + std::to_string(shelves) + " seed=" + std::to_string(seed));
      ASSERT_TRUE(perm.stats.exhausted);
      if (!oracle.found) {
        EXPECT_FALSE(perm.found);
        continue;
      }
      if (oracle.plan.steps.size() == oracle.bag.size()) {
        ASSERT_TRUE(perm.found) << "the tree's best plan is itself an ordering of the bag";
        EXPECT_NEAR(perm.plan.cost, oracle.plan.cost, 1e-9);
        ++equal;
      }
      if (!perm.found) continue;
      EXPECT_EQ(perm.plan.steps.size(), perm.bag.size());
      EXPECT_GE(perm.plan.cost, oracle.plan.cost - 1e-9);
      ++compared;
    }
  EXPECT_GE(compared, 20);
  EXPECT_GT(equal, 0);
}

// Whole cycles on small generated stores: the decision's goals planned by every algorithm.
TEST_F(PlanningProperty, GeneratedCyclesPlanOptimally) {
  int planned = 0;
  for (int shelves = 2; shelves <= 3; ++shelves)
    for (std::uint64_t seed = 1; seed <= 15; ++seed) {
      auto g = generate_supermarket(templ_, {shelves, 5, 1 + static_cast<int>(seed % 2),
                                             static_cast<int>(seed % 2), 1, seed});
      ASSERT_TRUE(g) << g.error().str();
      SCOPED_TRACE("shelves=" + std::to_string(shelves) + " seed=" + std::to_string(seed));
      CycleOptions o;
      o.planning.algorithm = SearchAlgorithm::kExhaustive;
      const CycleResult oracle = run_cycle(g->domain, g->state, o);
      ASSERT_TRUE(oracle.diagnosis.found);
      if (oracle.decision.chosen.size() > 3) continue;
      ASSERT_TRUE(oracle.planning.stats.exhausted);
      for (const auto a : kExact) {
        o.planning.algorithm = a;
        const CycleResult c = run_cycle(g->domain, g->state, o);
        ASSERT_EQ(c.planning.found, oracle.planning.found) << to_string(a);
        if (c.planning.found) {
          EXPECT_DOUBLE_EQ(c.planning.plan.cost, oracle.planning.plan.cost) << to_string(a);
        }
      }
      ++planned;
    }
  EXPECT_GE(planned, 25);
}

// decide() (the tree, whole or by branch and bound) and decide_exhaustive() (the power set)
// reach the same score, with random bonuses, with and without one action per object.
TEST_F(PlanningProperty, DecisionMatchesThePowerSet) {
  int compared = 0, nontrivial = 0;
  for (int shelves = 2; shelves <= 3; ++shelves)
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      Domain d = templ_;
      const int items = 6;
      auto g = generate_supermarket(
          d, {shelves, items, 1 + static_cast<int>(seed % 3), static_cast<int>(seed % 2),
              1 + static_cast<int>(seed % 2), seed});
      ASSERT_TRUE(g) << g.error().str();
      SCOPED_TRACE("shelves=" + std::to_string(shelves) + " seed=" + std::to_string(seed));
      const DiagnosisResult dx = diagnose(g->domain, g->state);
      ASSERT_TRUE(dx.found);
      for (const bool one_per_object : {true, false})
        for (const double beta : {10.0, 3.0}) {
          Domain gd = g->domain;
          gd.decision.one_action_per_object = one_per_object;
          gd.decision.bonuses["beta"] = beta;
          gd.decision.bonuses["gamma"] = 4.0 + static_cast<double>(seed % 3);
          const DecisionResult oracle = decide_exhaustive(gd, g->state, dx);
          ASSERT_TRUE(oracle.stats.exhausted);
          for (const std::size_t limit :
               {std::size_t{0}, std::size_t{4096}}) {  // branch and bound, whole tree
            DecisionOptions o;
            o.full_tree_limit = limit;
            const DecisionResult r = decide(gd, g->state, dx, o);
            EXPECT_DOUBLE_EQ(r.score, oracle.score) << "limit " << limit;
            testing::expect_valid_decision(r, one_per_object);
          }
          ++compared;
          if (oracle.candidates.size() >= 3) ++nontrivial;
        }
    }
  EXPECT_GE(compared, 100);
  EXPECT_GE(nontrivial, 20);
}

}  // namespace
}  // namespace situate
