// What the decision chooses, the planner can do: the decision rules and the planner read one
// picture of where items are (issue 18, item 6). A burst of orders on the paper's supermarket
// reached a cycle that decided bring(cereal,shelf2) while the planner proved search(cereal)
// impossible: the diagnosis explained the old sighting of cereal on shelf2 (the world as the
// assistant left it) and the rule read its on(cereal,shelf2), but the robot had carried the
// cereal away since and no longer believed it anywhere.
#include <gtest/gtest.h>

#include "inference/cycle.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

Observation seen_at(const std::string& at, const std::vector<std::string>& items) {
  Observation o;
  o.at = at;
  for (const auto& i : items) o.seen.emplace_back(i);
  return o;
}

// The paper's report, and every shelf seen once as the assistant left it: shelf2's cereal,
// which the robot has taken away since (a taken item stays in the observation of its place).
WorldState served_state() {
  WorldState s;
  s.robot_at = "customer";
  s.report = {{"soda", "shelf1"}, {"beer", "shelf1"}, {"soup", "shelf2"}, {"biscuits", "shelf3"}};
  s.observations = {seen_at("shelf3", {"soda", "biscuits"}), seen_at("shelf1", {"soup", "beer"}),
                    seen_at("shelf2", {"cereal"})};
  s.requests = {"cereal"};
  return s;
}

// Each goal action the cycle chose, and all of them together, have a plan from where the
// cycle's planner starts.
void expect_plannable(const Domain& d, const WorldState& s, const CycleResult& r) {
  ASSERT_TRUE(r.diagnosis.found) << r.diagnosis.problem;
  if (!r.decision.chosen.empty()) {
    EXPECT_TRUE(r.planning.found) << r.planning.problem;
  }
  const FactBase facts = decision_facts(d, s, r.diagnosis);
  for (const auto& g : r.decision.chosen) {
    const PlanningResult p = plan(d, facts, s.robot_at, {g});
    EXPECT_TRUE(p.found) << g.action.str() << ": " << p.problem;
  }
}

bool decides_on(const CycleResult& r, const std::string& object) {
  for (const auto& g : r.decision.chosen)
    if (g.object == object) return true;
  return false;
}

std::string decided(const CycleResult& r) {
  std::string out;
  for (const auto& g : r.decision.chosen) out += g.action.str() + " ";
  return out;
}

class DecisionPlannable : public ::testing::Test {
 protected:
  Domain domain_ = testing::shipped_domain("supermarket");
};

// The state of the burst's failing cycle: every item delivered to the customer point, cereal
// taken from there again and not seen there now (the last observation, of what the robot did
// not put there itself, is empty); the robot believes cereal nowhere.
TEST_F(DecisionPlannable, AnItemCarriedAwayAndNotSeenSinceIsNotFetchedFromWhereItWasLeft) {
  WorldState s = served_state();
  s.observations.push_back(seen_at("customer", {}));
  s.beliefs = {
      {"soda", "customer"}, {"soup", "customer"}, {"beer", "customer"}, {"biscuits", "customer"}};
  const CycleResult r = run_cycle(domain_, s);
  // The diagnosis still tells what the assistant did; the decision does not send the robot
  // to shelf2 for cereal that is not there as far as it knows.
  ASSERT_TRUE(r.diagnosis.found) << r.diagnosis.problem;
  bool placed_cereal = false;
  for (const auto& a : r.diagnosis.best.actions)
    placed_cereal |= a.action.str() == "place(cereal)" && a.context == "shelf2";
  EXPECT_TRUE(placed_cereal);
  EXPECT_FALSE(decides_on(r, "cereal")) << decided(r);
  expect_plannable(domain_, s, r);
}

// The cereal carried to the customer point and believed there: it is fetched from there,
// not from shelf2 where the assistant left it.
TEST_F(DecisionPlannable, AnItemCarriedElsewhereIsFetchedFromWhereItIsBelieved) {
  WorldState s = served_state();
  s.observations.push_back(seen_at("customer", {}));
  s.beliefs = {{"soda", "customer"},
               {"soup", "customer"},
               {"beer", "customer"},
               {"biscuits", "customer"},
               {"cereal", "customer"}};
  const CycleResult r = run_cycle(domain_, s);
  const std::string d = decided(r);
  EXPECT_NE(d.find("bring(cereal,customer)"), std::string::npos) << d;
  EXPECT_EQ(d.find("bring(cereal,shelf2)"), std::string::npos) << d;
  expect_plannable(domain_, s, r);
}

// The soup the assistant misplaced on shelf1, delivered since, taken from the customer point
// again and not seen there now: it is not rearranged from nowhere (the goal action's `where`,
// believed_at(soup,From), holds for no place).
TEST_F(DecisionPlannable, AMisplacedItemBelievedNowhereIsNotRearranged) {
  WorldState s = served_state();
  s.observations.push_back(seen_at("customer", {}));
  s.beliefs = {
      {"soda", "customer"}, {"beer", "customer"}, {"biscuits", "customer"}, {"cereal", "customer"}};
  s.requests = {"soup"};
  const CycleResult r = run_cycle(domain_, s);
  EXPECT_FALSE(decides_on(r, "soup")) << decided(r);
  expect_plannable(domain_, s, r);
}

// The robot holds the cereal (a move to the customer failed on the way): no decision to
// fetch it from shelf2.
TEST_F(DecisionPlannable, AHeldItemIsNotFetchedFromWhereItWasLeft) {
  WorldState s = served_state();
  s.robot_at = "shelf2";
  s.holding = {{"right", "cereal"}};
  s.beliefs = {{"soda", "shelf1"}, {"beer", "shelf1"}, {"soup", "shelf2"}, {"biscuits", "shelf3"}};
  const CycleResult r = run_cycle(domain_, s);
  EXPECT_EQ(decided(r).find("bring(cereal,shelf2)"), std::string::npos) << decided(r);
  expect_plannable(domain_, s, r);
}

}  // namespace
}  // namespace situate
