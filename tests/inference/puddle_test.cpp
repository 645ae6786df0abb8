// The paper's introduction as a second domain: which diagnosis wins follows from the state.
#include <gtest/gtest.h>

#include "inference/cycle.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

std::vector<std::string> plan_of(const CycleResult& c) {
  std::vector<std::string> out;
  for (const auto& s : c.planning.plan.steps) out.push_back(s.label);
  return out;
}

class Puddle : public ::testing::Test {
 protected:
  CycleResult run(const std::string& state_file) {
    const WorldState s = testing::shipped_state("puddle", state_file, domain_);
    return run_cycle(domain_, s);
  }
  Domain domain_ = testing::shipped_domain("puddle");
};

TEST_F(Puddle, OnARainyDayItRainedAndTheRobotSweeps) {
  const CycleResult c = run("rainy-state.json");
  ASSERT_TRUE(c.ok()) << c.planning.problem;
  ASSERT_EQ(c.diagnosis.best.actions.size(), 1u);
  EXPECT_EQ(c.diagnosis.best.actions[0].action.str(), "rain");
  ASSERT_EQ(c.decision.chosen.size(), 1u);
  EXPECT_EQ(c.decision.chosen[0].action.str(), "clean(door)");
  EXPECT_EQ(plan_of(c),
            (std::vector<std::string>{"move(closet)", "take(broom)", "move(door)", "sweep(door)"}));
}

TEST_F(Puddle, OnADryDayAPipeIsBrokenAndTheRobotFixesIt) {
  const CycleResult c = run("sunny-state.json");
  ASSERT_TRUE(c.ok()) << c.planning.problem;
  EXPECT_EQ(c.diagnosis.best.actions.at(0).action.str(), "break(pipe)");
  EXPECT_EQ(c.decision.chosen.at(0).action.str(), "fix(pipe)");
  const auto p = plan_of(c);
  auto at = [&](const std::string& a) { return std::find(p.begin(), p.end(), a) - p.begin(); };
  // Inspect, find the leak, close the faucet, plug the hole; sweep only once it no longer
  // leaks; open the faucet again after the plug.
  for (const char* a : {"inspect(pipe)", "find(leak)", "close(faucet)", "plug(hole)", "sweep(door)",
                        "open(faucet)"})
    ASSERT_LT(at(a), static_cast<long>(p.size())) << a;
  EXPECT_LT(at("inspect(pipe)"), at("find(leak)"));
  EXPECT_LT(at("find(leak)"), at("close(faucet)"));
  EXPECT_LT(at("close(faucet)"), at("plug(hole)"));
  EXPECT_LT(at("plug(hole)"), at("sweep(door)"));
  EXPECT_LT(at("plug(hole)"), at("open(faucet)"));
  EXPECT_LT(at("take(broom)"), at("sweep(door)"));
}

TEST_F(Puddle, HearingDrippingOutweighsThePriorForRain) {
  const CycleResult c = run("dripping-state.json");
  ASSERT_TRUE(c.diagnosis.found);
  EXPECT_EQ(c.diagnosis.best.actions.at(0).action.str(), "break(pipe)");
}

TEST_F(Puddle, WithNothingKnownThePriorDecides) {
  WorldState s = testing::shipped_state("puddle", "rainy-state.json", domain_);
  s.facts.clear();
  const CycleResult c = run_cycle(domain_, s);
  EXPECT_EQ(c.diagnosis.best.actions.at(0).action.str(), "rain");
  domain_.diagnosis.rules[1].prior = 0.9;  // a house whose pipes break more often than it rains
  EXPECT_EQ(run_cycle(domain_, s).diagnosis.best.actions.at(0).action.str(), "break(pipe)");
}

TEST_F(Puddle, BothExplanationsAreInTheTree) {
  const CycleResult c = run("rainy-state.json");
  ASSERT_EQ(c.diagnosis.tree.nodes.size(), 2u);
  EXPECT_EQ(c.diagnosis.hypotheses, 2u);
}

}  // namespace
}  // namespace situate
