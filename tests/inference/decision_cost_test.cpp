// The cost-aware decision (DecisionSpec::Weighing::kBonusLessCost): each candidate's expected
// cost is the planner's admissible estimate for it alone (a lower bound on its optimal plan), its
// value its bonus less the weighed cost, and the decision takes per object the best value that
// pays, or nothing; the paper's weighing is untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "inference/cycle.hpp"
#include "inference/decision.hpp"
#include "inference/diagnosis.hpp"
#include "inference/generator.hpp"
#include "inference/planning.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

std::set<std::string> actions_of(const std::vector<GoalAction>& v) {
  std::set<std::string> out;
  for (const auto& g : v) out.insert(g.action.str());
  return out;
}

Domain weighing_costs(Domain d, double weight) {
  d.decision.weighing = DecisionSpec::Weighing::kBonusLessCost;
  d.decision.cost_weight = weight;
  return d;
}

class DecisionCost : public ::testing::Test {
 protected:
  const Domain templ = testing::shipped_domain("supermarket");
};

TEST_F(DecisionCost, AnExpectedCostIsThePlannersBoundForThatGoalAlone) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const GeneratedProblem g = testing::generated(templ, {12, 48, 12, 0, 4, seed});
    const Domain d = weighing_costs(g.domain, 0.2);
    const DiagnosisResult dx = diagnose(d, g.state);
    ASSERT_TRUE(dx.found) << dx.problem;
    const FactBase facts = decision_facts(d, g.state, dx);
    const DecisionResult r = decide(d, g.state, dx);
    ASSERT_FALSE(r.candidates.empty());
    for (const auto& c : r.candidates) {
      ASSERT_TRUE(c.expected_cost.has_value()) << c.action.str();
      // The planner's own h at the start for this goal alone, and at most its optimal cost.
      const PlanningResult alone = plan(d, facts, g.state.robot_at, {c});
      ASSERT_TRUE(alone.found) << c.action.str() << ": " << alone.problem;
      EXPECT_NEAR(*c.expected_cost, alone.start_heuristic, 1e-9) << c.action.str();
      EXPECT_LE(*c.expected_cost, alone.plan.cost + 1e-9) << c.action.str();
      EXPECT_GT(*c.expected_cost, 0.0) << c.action.str();
      EXPECT_DOUBLE_EQ(c.worth(), c.bonus - 0.2 * *c.expected_cost);
      ++checked;
    }
  }
  EXPECT_GE(checked, 15);
}

TEST_F(DecisionCost, EachObjectGetsItsBestValueThatPaysOrNothing) {
  int dropped = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const GeneratedProblem g = testing::generated(templ, {20, 100, 20, 0, 5, seed});
    const Domain d = weighing_costs(g.domain, 0.2);
    const DiagnosisResult dx = diagnose(d, g.state);
    ASSERT_TRUE(dx.found) << dx.problem;
    const DecisionResult r = decide(d, g.state, dx);
    std::map<std::string, const GoalAction*> best;  // per object, by value
    for (const auto& c : r.candidates) {
      const GoalAction*& b = best[c.object];
      if (!b || c.worth() > b->worth()) b = &c;
    }
    std::set<std::string> want;
    double score = 0.0;
    for (const auto& [object, b] : best)
      if (b->worth() >= 0.0) {
        want.insert(b->action.str());
        score += b->worth();
      } else {
        ++dropped;
      }
    EXPECT_EQ(actions_of(r.chosen), want) << "seed " << seed;
    EXPECT_NEAR(r.score, score, 1e-9) << "seed " << seed;
    // Served first: what a customer asked for is brought (a bring pays 10 against a few units
    // of travel), and the paper's weighing takes at least as many goal actions.
    for (const auto& c : r.candidates) {
      if (c.action.functor != "bring") continue;
      const auto chosen = std::find_if(r.chosen.begin(), r.chosen.end(),
                                       [&](const GoalAction& x) { return x.object == c.object; });
      ASSERT_NE(chosen, r.chosen.end()) << c.action.str();
      EXPECT_EQ(chosen->action.functor, "bring") << c.action.str();
    }
    const DecisionResult paper = decide(g.domain, g.state, dx);
    EXPECT_GE(paper.chosen.size(), r.chosen.size());
  }
  EXPECT_GT(dropped, 0);  // some rearrangements do not pay now
}

TEST_F(DecisionCost, AWeightOfZeroIsThePapersChoice) {
  const GeneratedProblem g = testing::generated(templ, {8, 30, 8, 0, 3, 1});
  const DiagnosisResult dx = diagnose(g.domain, g.state);
  ASSERT_TRUE(dx.found) << dx.problem;
  const DecisionResult paper = decide(g.domain, g.state, dx);
  const DecisionResult free = decide(weighing_costs(g.domain, 0.0), g.state, dx);
  EXPECT_EQ(actions_of(paper.chosen), actions_of(free.chosen));
  EXPECT_DOUBLE_EQ(paper.score, free.score);
  for (const auto& c : paper.candidates) EXPECT_FALSE(c.expected_cost.has_value());
}

TEST_F(DecisionCost, TheCycleWeighsWhereTheRobotIs) {
  // The same store with the robot elsewhere: the expected costs follow it.
  const GeneratedProblem g = testing::generated(templ, {12, 48, 12, 0, 4, 2});
  const Domain d = weighing_costs(g.domain, 0.2);
  const CycleResult here = run_cycle(d, g.state);
  WorldState moved = g.state;
  moved.robot_at = "warehouse";
  const CycleResult there = run_cycle(d, moved);
  ASSERT_TRUE(here.diagnosis.found && there.diagnosis.found);
  ASSERT_FALSE(here.decision.candidates.empty());
  bool differs = false;
  for (std::size_t i = 0; i < here.decision.candidates.size(); ++i) {
    ASSERT_TRUE(here.decision.candidates[i].expected_cost.has_value());
    if (i < there.decision.candidates.size() &&
        *there.decision.candidates[i].expected_cost != *here.decision.candidates[i].expected_cost)
      differs = true;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace situate
