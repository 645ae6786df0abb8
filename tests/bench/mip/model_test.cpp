// The model writer of issue 15's plan-quality check (tests/bench/mip/model.hpp) over the task
// read from the domain (domain_task.hpp), without a solver: a plan the planner's state space
// accepts, set as the model's solution, satisfies every row at the planner's cost (and costs
// as much in the domain's task, simulate); a sequence it refuses violates some row.
#include "tests/bench/mip/model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "inference/cycle.hpp"
#include "inference/generator.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"
#include "tests/bench/mip/domain_task.hpp"

namespace situate::mip {
namespace {

using planning::Cost;
using planning::OpId;
using planning::State;
using planning::StateSpace;
using planning::Task;

// A grounded task and its state space (which refers to the task: both stay put).
struct Grounded {
  std::unique_ptr<Task> task = std::make_unique<Task>();
  std::unique_ptr<StateSpace> space;
};

Grounded ground(const Domain& d, const FactBase& facts, const std::string& robot_at,
                const std::vector<GoalAction>& goals) {
  Grounded g;
  auto task = domain_task(d, facts, robot_at, goals);
  EXPECT_TRUE(task) << task.error().str();
  if (task) *g.task = std::move(task).value();
  g.space = std::make_unique<StateSpace>(*g.task);
  return g;
}

const std::string kDir = std::string(SITUATE_SOURCE_DIR) + "/inference/domains/supermarket/";

struct Paper {
  Domain domain;
  WorldState state;
  CycleResult cycle;
  FactBase facts;
};

const Paper& paper() {
  static const Paper p = [] {
    Paper x;
    auto d = load_domain_file(kDir + "domain.json");
    if (!d) throw std::runtime_error(d.error().str());
    x.domain = std::move(d).value();
    auto s = load_state_file(kDir + "paper-state.json", x.domain);
    if (!s) throw std::runtime_error(s.error().str());
    x.state = std::move(s).value();
    x.cycle = run_cycle(x.domain, x.state);
    x.facts = decision_facts(x.domain, x.state, x.cycle.diagnosis);
    return x;
  }();
  return p;
}

double objective_of(const PlanModel& pm, const StateSpace& space, const std::vector<OpId>& ops) {
  return pm.model.objective_value(assignment(pm, space, ops));
}

TEST(MipModel, AStarsPaperPlanIsASolutionAtItsCost) {
  const Paper& p = paper();
  ASSERT_TRUE(p.cycle.ok());
  const Grounded g = ground(p.domain, p.facts, p.state.robot_at, p.cycle.decision.chosen);
  const Plan& plan = p.cycle.planning.plan;
  const auto ops = ops_of_plan(*g.space, plan);
  ASSERT_TRUE(ops.has_value());
  EXPECT_EQ(ops->size(), plan.steps.size());
  const StepBound b = step_bound(*g.task, *g.space, plan.cost, plan.steps.size(), 4);
  EXPECT_TRUE(b.proven) << b.why;
  EXPECT_GE(b.steps, static_cast<int>(plan.steps.size()));
  const PlanModel pm = build_model(*g.task, *g.space, b.steps);
  EXPECT_TRUE(pm.symmetry.found);  // the two arms
  EXPECT_EQ(pm.model.trivially_infeasible(), "");
  const auto mirrored = canonical(*g.space, pm.symmetry, *ops);
  Cost c = 0;
  ASSERT_EQ(replay(*g.space, mirrored, c), "");
  EXPECT_EQ(c, planning::to_units(plan.cost));
  const auto values = assignment(pm, *g.space, mirrored);
  EXPECT_EQ(pm.model.violations(values, 1e-9), std::vector<std::string>{});
  EXPECT_NEAR(pm.model.objective_value(values), plan.cost, 1e-6 * (b.steps + 1));
  std::string why;
  const auto back = plan_of(pm, values, why);
  ASSERT_TRUE(back.has_value()) << why;
  EXPECT_EQ(*back, mirrored);
  // Without the symmetry rows A*'s own plan is a solution too, at the same cost.
  const PlanModel plain = build_model(*g.task, *g.space, b.steps, false);
  EXPECT_EQ(plain.model.violations(assignment(plain, *g.space, *ops), 1e-9),
            std::vector<std::string>{});
  EXPECT_NEAR(objective_of(plain, *g.space, *ops), plan.cost, 1e-6 * (b.steps + 1));
}

TEST(MipModel, BrokenPaperPlansViolateTheModel) {
  const Paper& p = paper();
  const Grounded g = ground(p.domain, p.facts, p.state.robot_at, p.cycle.decision.chosen);
  const Plan& plan = p.cycle.planning.plan;
  const auto ops = ops_of_plan(*g.space, plan);
  ASSERT_TRUE(ops.has_value());
  const PlanModel pm = build_model(*g.task, *g.space, static_cast<int>(ops->size()) + 2, false);
  auto rejected = [&](const std::vector<OpId>& bad) {
    Cost c = 0;
    EXPECT_NE(replay(*g.space, bad, c), "");
    return !pm.model.violations(assignment(pm, *g.space, bad), 1e-9).empty();
  };
  for (std::size_t i = 0; i + 1 < ops->size(); ++i) {
    auto swapped = *ops;
    std::swap(swapped[i], swapped[i + 1]);
    Cost c = 0;
    if (replay(*g.space, swapped, c).empty()) continue;  // another valid order
    EXPECT_TRUE(rejected(swapped)) << "steps " << i + 1 << " and " << i + 2 << " swapped";
  }
  auto shorter = *ops;
  shorter.pop_back();
  EXPECT_TRUE(rejected(shorter));
  auto twice = *ops;
  twice.push_back(twice[1]);  // a search done again
  EXPECT_TRUE(rejected(twice));
}

// Random walks through the state space: every complete plan of at most T steps (its mirror
// image kept) is a solution of the model at its planner cost; every sequence the state space
// refuses (a step replaced at random) violates some row.
void random_plans(const Task& task, const StateSpace& space, int steps, std::uint64_t seed,
                  int walks, int& complete, int& refused) {
  const PlanModel pm = build_model(task, space, steps);
  std::mt19937_64 rng(seed);
  for (int w = 0; w < walks; ++w) {
    // Depth first from the start, successors in random order, until a goal (or 20,000 nodes).
    std::vector<OpId> ops;
    int nodes = 0;
    std::function<bool(const State&)> dfs = [&](const State& s) {
      if (space.goal(s)) return true;
      if (static_cast<int>(ops.size()) == steps || ++nodes > 20000) return false;
      std::vector<OpId> can;
      for (const OpId o : task.ops.ids())
        if (space.applicable(s, task.ops[o])) can.push_back(o);
      std::shuffle(can.begin(), can.end(), rng);
      for (const OpId o : can) {
        ops.push_back(o);
        if (dfs(space.apply(s, task.ops[o]))) return true;
        ops.pop_back();
      }
      return false;
    };
    if (!dfs(space.initial())) continue;
    ++complete;
    const auto mirrored = canonical(space, pm.symmetry, ops);
    Cost c = 0, cm = 0;
    ASSERT_EQ(replay(space, ops, c), "");
    ASSERT_EQ(replay(space, mirrored, cm), "");
    EXPECT_EQ(c, cm);
    const auto values = assignment(pm, space, mirrored);
    EXPECT_EQ(pm.model.violations(values, 1e-9), std::vector<std::string>{}) << "walk " << w;
    EXPECT_NEAR(pm.model.objective_value(values), static_cast<double>(c) / planning::kUnits,
                1e-6 * (steps + 1))
        << "walk " << w;
    double real = 0.0;
    EXPECT_EQ(simulate(task, ops, real), "") << "walk " << w;
    EXPECT_NEAR(real, static_cast<double>(c) / planning::kUnits, 1e-6 * (steps + 1));
    // One step replaced by any operator.
    auto bad = ops;
    bad[rng() % bad.size()] = OpId(rng() % task.ops.size());
    if (replay(space, bad, c).empty()) continue;
    ++refused;
    EXPECT_FALSE(pm.model.violations(assignment(pm, space, bad), 1e-9).empty()) << "walk " << w;
    EXPECT_NE(simulate(task, bad, real), "") << "walk " << w;
  }
}

TEST(MipModel, RandomPlansCostInTheModelWhatThePlannerSays) {
  const Paper& p = paper();
  const Domain& templ = p.domain;
  int complete = 0, refused = 0;
  {
    const Grounded g = ground(p.domain, p.facts, p.state.robot_at, p.cycle.decision.chosen);
    const StepBound b =
        step_bound(*g.task, *g.space, 1e9, p.cycle.planning.plan.steps.size(), 4);  // no cost cut
    random_plans(*g.task, *g.space, b.steps, 1, 300, complete, refused);
  }
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    PlanProblemSpec spec;
    spec.shelves = 4;
    spec.items = 8;
    spec.goals = 2 + static_cast<int>(seed % 2);
    spec.seed = seed;
    auto pp = plan_problem(templ, spec);
    ASSERT_TRUE(pp) << pp.error().str();
    const Grounded g = ground(pp->domain, pp->facts, pp->robot_at, pp->goals);
    const StepBound b = step_bound(*g.task, *g.space, 1e9, 0, 4);
    random_plans(*g.task, *g.space, b.steps, seed, 150, complete, refused);
  }
  {
    // Restocking: both arms carry, so the carrying cost counts.
    GeneratorSpec spec;
    spec.shelves = 4;
    spec.items = 8;
    spec.misplaced = 1;
    spec.requests = 1;
    spec.restock = 3;
    auto store = generate_supermarket(templ, spec);
    ASSERT_TRUE(store) << store.error().str();
    const PlanProblem pp = restock_problem(*store);
    const Grounded g = ground(pp.domain, pp.facts, pp.robot_at, pp.goals);
    const StepBound b = step_bound(*g.task, *g.space, 1e9, 0, 4);
    random_plans(*g.task, *g.space, b.steps, 7, 300, complete, refused);
  }
  EXPECT_GT(complete, 100);
  EXPECT_GT(refused, 50);
}

}  // namespace
}  // namespace situate::mip
