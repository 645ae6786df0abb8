// Plan repair (inference/planning/plan_repair.hpp) on its own, and the anytime planner that uses
// it: a repaired plan is valid and costs what repair says, never more than before nor less than
// the optimum (the whole planning tree); some plans really get cheaper; a stop leaves the plan
// as it was; a finished anytime search answers A*'s own plan; the memory limit is honoured.
#include "inference/planning/plan_repair.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include "inference/generator.hpp"
#include "inference/planning.hpp"
#include "inference/planning/grounder.hpp"
#include "inference/planning/heuristic.hpp"
#include "inference/planning/search.hpp"
#include "inference/planning/state_space.hpp"
#include "tests/support/paths.hpp"

namespace situate::planning {
namespace {

struct Grounded {
  Task task;
  explicit Grounded(const PlanProblem& p) {
    const std::string err = ground_task(p.domain, p.facts, p.robot_at, p.goals, task);
    if (!err.empty()) throw std::runtime_error(err);
  }
};

// The first plan a depth-first search finds, in bag order: valid and usually poor.
std::vector<OpId> first_plan(const StateSpace& space, Cost& cost) {
  StopCondition none;
  StopCheck stop(none);
  SearchConfig c;
  c.order = OpenOrder::kLifo;
  c.stop_at_first_goal = true;
  Search search(space, c, SearchLimits{200000}, stop);
  StageStats st;
  const NodeId goal = search.search(st);
  cost = goal.valid() ? search.nodes()[goal].g : kInfinite;
  return goal.valid() ? search.path_to(goal) : std::vector<OpId>{};
}

Cost optimum(const PlanProblem& p) {
  PlanningOptions o;
  o.algorithm = SearchAlgorithm::kExhaustive;
  const PlanningResult r = plan(p.domain, p.facts, p.robot_at, p.goals, o);
  EXPECT_TRUE(r.stats.exhausted);
  return r.found ? to_units(r.plan.cost) : kInfinite;
}

TEST(PlanRepair, RepairedPlansAreValidNoDearerAndNoCheaperThanTheOptimum) {
  const Domain templ = testing::shipped_domain("supermarket");
  int problems = 0, improved = 0;
  for (int goals = 2; goals <= 3; ++goals)
    for (int shelves = 2; shelves <= 4; ++shelves)
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const std::uint64_t s = seed * 7919 + static_cast<std::uint64_t>(goals * 10 + shelves);
        auto p = plan_problem(templ, {shelves, 6, goals, s});
        ASSERT_TRUE(p) << p.error().str();
        SCOPED_TRACE("goals=" + std::to_string(goals) + " shelves=" + std::to_string(shelves) +
                     " seed=" + std::to_string(s));
        const Grounded g(*p);
        const StateSpace space(g.task);
        Cost before = kInfinite;
        std::vector<OpId> ops = first_plan(space, before);
        if (ops.empty()) continue;
        ASSERT_EQ(plan_cost(space, ops), before);
        StopCondition none;
        StopCheck stop(none);
        StageStats st;
        RepairOptions ro;
        ro.first_window = 4;
        int calls = 0;
        Cost last = before;
        const RepairOutcome r =
            repair_plan(space, ops, ro, stop, st, [&](const std::vector<OpId>& now, Cost c) {
              ++calls;
              EXPECT_LT(c, last);  // each call is a cheaper plan
              EXPECT_EQ(plan_cost(space, now), c);
              last = c;
            });
        EXPECT_EQ(r.before, before);
        EXPECT_EQ(plan_cost(space, ops), r.after);  // valid, and it costs what repair says
        EXPECT_LE(r.after, r.before);
        EXPECT_GE(r.after, optimum(*p) - static_cast<Cost>(ops.size()));  // rounding per step
        EXPECT_EQ(calls, r.improved);
        EXPECT_GT(r.windows, 0);
        if (r.after < r.before) ++improved;
        ++problems;
      }
  EXPECT_GE(problems, 30);
  EXPECT_GT(improved, problems / 4);  // depth-first plans are poor: repair finds better ones
}

TEST(PlanRepair, RejectsAnInvalidPlanAndStopsWhenTold) {
  const Domain templ = testing::shipped_domain("supermarket");
  auto p = plan_problem(templ, {4, 8, 3, 5});
  ASSERT_TRUE(p) << p.error().str();
  const Grounded g(*p);
  const StateSpace space(g.task);
  Cost before = kInfinite;
  std::vector<OpId> ops = first_plan(space, before);
  ASSERT_FALSE(ops.empty());
  // A plan missing its last step does not reach the goal; one with a step out of place does
  // not apply: neither is repaired.
  std::vector<OpId> cut(ops.begin(), ops.end() - 1);
  EXPECT_EQ(plan_cost(space, cut), kInfinite);
  std::vector<OpId> swapped = ops;
  std::swap(swapped.front(), swapped.back());
  EXPECT_EQ(plan_cost(space, swapped), kInfinite);
  StopCondition none;
  StopCheck go(none);
  StageStats st;
  const RepairOutcome bad = repair_plan(space, cut, RepairOptions{}, go, st);
  EXPECT_EQ(bad.windows, 0);
  EXPECT_EQ(bad.after, kInfinite);
  // Cancelled before it starts: the plan is left as it was.
  std::atomic<bool> cancel{true};
  StopCheck stop(StopCondition{std::nullopt, &cancel});
  const std::vector<OpId> kept = ops;
  const RepairOutcome r = repair_plan(space, ops, RepairOptions{}, stop, st);
  EXPECT_EQ(ops, kept);
  EXPECT_EQ(r.after, before);
  EXPECT_EQ(r.improved, 0);
}

// With no limit the anytime planner ends with a plan as cheap as A*'s, proven optimal, on
// generated problems; when its last search (at weight 1, pruned just above the incumbent) is
// the one that finds the optimum, it is A*'s own plan, step for step.
TEST(PlanningAnytimeRepair, FinishedAnytimeIsOptimalAndAtWeightOneAStarsOwnPlan) {
  const Domain templ = testing::shipped_domain("supermarket");
  int compared = 0, repaired = 0, at_weight_one = 0;
  for (int goals = 2; goals <= 5; ++goals)
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      auto p = plan_problem(templ, {6, 20, goals, seed * 131 + static_cast<std::uint64_t>(goals)});
      ASSERT_TRUE(p) << p.error().str();
      const PlanningResult a = plan(p->domain, p->facts, p->robot_at, p->goals);
      PlanningOptions o;
      o.algorithm = SearchAlgorithm::kAnytime;
      // By default these small tasks end in the A* probe: A*'s own plan, no weighted search.
      const PlanningResult probed = plan(p->domain, p->facts, p->robot_at, p->goals, o);
      ASSERT_EQ(a.found, probed.found);
      if (!a.found) continue;
      EXPECT_EQ(probed.iterations, 0);
      EXPECT_EQ(probed.bound, 1.0);
      ASSERT_EQ(a.plan.steps.size(), probed.plan.steps.size());
      for (std::size_t i = 0; i < a.plan.steps.size(); ++i)
        EXPECT_EQ(a.plan.steps[i].action.str(), probed.plan.steps[i].action.str()) << "step " << i;
      // Without the probe: the weighted searches, repair and the last search.
      o.anytime_probe_nodes = 0;
      const PlanningResult b = plan(p->domain, p->facts, p->robot_at, p->goals, o);
      ASSERT_EQ(a.found, b.found);
      EXPECT_DOUBLE_EQ(a.plan.cost, b.plan.cost);
      EXPECT_EQ(b.bound, 1.0);
      // Weights {1}: one A* search, pruned by nothing: A*'s plan.
      o.anytime_weights = {1.0};
      const PlanningResult c = plan(p->domain, p->facts, p->robot_at, p->goals, o);
      ASSERT_EQ(a.plan.steps.size(), c.plan.steps.size());
      for (std::size_t i = 0; i < a.plan.steps.size(); ++i)
        EXPECT_EQ(a.plan.steps[i].action.str(), c.plan.steps[i].action.str()) << "step " << i;
      // Weights {5, 1}: a weighted plan, repaired, then A* pruned just above it.
      o.anytime_weights = {5.0, 1.0};
      const PlanningResult d = plan(p->domain, p->facts, p->robot_at, p->goals, o);
      if (d.iterations == 2) {
        ASSERT_EQ(a.plan.steps.size(), d.plan.steps.size());
        for (std::size_t i = 0; i < a.plan.steps.size(); ++i)
          EXPECT_EQ(a.plan.steps[i].action.str(), d.plan.steps[i].action.str()) << "step " << i;
        ++at_weight_one;
      }
      EXPECT_EQ(b.tree.chosen.size(), b.plan.steps.size());
      repaired += b.repaired_windows > 0;
      ++compared;
    }
  EXPECT_GE(compared, 15);
  EXPECT_GT(repaired, 0);       // repair ran and improved some weighted plans on the way
  EXPECT_GT(at_weight_one, 0);  // and the last search was the one that proved the optimum
}

// Cut short, the anytime planner answers a repaired plan when repair made it: the plan shown is
// the path the tree marks, and it costs what the result says.
TEST(PlanningAnytimeRepair, ARepairedPlanIsTheOneShown) {
  const Domain templ = testing::shipped_domain("supermarket");
  int shown = 0;
  for (std::uint64_t seed = 1; seed <= 12 && shown < 3; ++seed) {
    auto p = plan_problem(templ, {8, 30, 6, seed});
    ASSERT_TRUE(p) << p.error().str();
    PlanningOptions o;
    o.algorithm = SearchAlgorithm::kAnytime;
    o.anytime_weights = {5.0};  // one weighted search, its plan repaired
    o.anytime_probe_nodes = 0;
    const PlanningResult r = plan(p->domain, p->facts, p->robot_at, p->goals, o);
    ASSERT_TRUE(r.found) << r.problem;
    if (r.repaired_windows == 0) continue;
    ++shown;
    ASSERT_EQ(r.tree.chosen.size(), r.plan.steps.size());
    for (std::size_t i = 0; i < r.plan.steps.size(); ++i) {
      const TreeNode& n = r.tree.nodes[static_cast<std::size_t>(r.tree.chosen[i])];
      EXPECT_EQ(n.label, r.plan.steps[i].label);
      EXPECT_EQ(n.parent, i == 0 ? -1 : r.tree.chosen[i - 1]);
    }
    const TreeNode& last = r.tree.nodes[static_cast<std::size_t>(r.tree.chosen.back())];
    EXPECT_TRUE(last.complete);
    EXPECT_NEAR(last.score, r.plan.cost, 1e-6);
    EXPECT_LE(r.plan.cost,
              r.bound * plan(p->domain, p->facts, p->robot_at, p->goals).plan.cost + 1e-6);
  }
  EXPECT_GT(shown, 0);
}

// The memory limit: A* stops at it without a plan and says so; anytime answers its best plan so
// far; neither search's structures pass the limit.
TEST(PlanningMemoryLimit, IsHonouredAndSaidSo) {
  const Domain templ = testing::shipped_domain("supermarket");
  auto p = plan_problem(templ, {12, 48, 8, 3});
  ASSERT_TRUE(p) << p.error().str();
  const PlanningResult free = plan(p->domain, p->facts, p->robot_at, p->goals);
  ASSERT_TRUE(free.found);
  const std::size_t limit = free.stats.memory_bytes / 8;
  ASSERT_GT(limit, std::size_t{1} << 16);
  PlanningOptions o;
  o.max_memory_bytes = limit;
  const PlanningResult a = plan(p->domain, p->facts, p->robot_at, p->goals, o);
  EXPECT_FALSE(a.found);
  EXPECT_TRUE(a.out_of_memory);
  EXPECT_NE(a.problem.find("memory"), std::string::npos) << a.problem;
  EXPECT_LE(a.stats.memory_bytes, limit);
  o.algorithm = SearchAlgorithm::kAnytime;
  const PlanningResult b = plan(p->domain, p->facts, p->robot_at, p->goals, o);
  ASSERT_TRUE(b.found) << b.problem;
  EXPECT_TRUE(b.out_of_memory);
  EXPECT_LE(b.stats.memory_bytes, limit);
  EXPECT_GE(b.plan.cost, free.plan.cost - 1e-6);
  EXPECT_LE(b.plan.cost, b.bound * free.plan.cost + 1e-6);
}

// A search reserves the time it takes to end (its bound, freeing its memory) from a deadline:
// with a deadline an hour away and freeing costed at a second per byte, it stops at once and
// says the deadline stopped it; costed at nothing, the same search finds its plan.
TEST(PlanningDeadline, ASearchStopsInTimeToFreeItsMemory) {
  const Domain templ = testing::shipped_domain("supermarket");
  auto p = plan_problem(templ, {4, 12, 3, 5});
  ASSERT_TRUE(p) << p.error().str();
  const Grounded g(*p);
  const StateSpace space(g.task);
  const AdmissibleHeuristic h(g.task, space);
  for (const double ns_per_byte : {1e9, 0.0}) {
    SCOPED_TRACE(ns_per_byte);
    StopCheck stop(StopCondition::within(std::chrono::hours(1)), 1);
    SearchLimits limits{200000};
    limits.finish_ns_per_byte = ns_per_byte;
    Search search(space, astar(h), limits, stop);
    StageStats st;
    const NodeId goal = search.search(st);
    EXPECT_EQ(goal.valid(), ns_per_byte == 0.0);
    EXPECT_EQ(stop.reason(), ns_per_byte == 0.0 ? StopReason::kNone : StopReason::kDeadline);
    EXPECT_EQ(st.expanded == 0, ns_per_byte != 0.0);
  }
}

}  // namespace
}  // namespace situate::planning
