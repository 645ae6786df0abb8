// Stock: units of a product as objects of the world (inference/unit.hpp, inference/stock.hpp).
// Their names; which unit a sighting, a request or a report means; and the whole cycle over a
// store with several sodas, where a misplaced soda and the sodas where they belong are
// different facts.
#include "inference/stock.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "inference/cycle.hpp"
#include "schemas/state_io.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using nlohmann::json;

TEST(Unit, NamesAndProducts) {
  EXPECT_EQ(product_of("soda.2"), "soda");
  EXPECT_EQ(product_of("soda.12"), "soda");
  EXPECT_EQ(product_of("soda"), "soda");
  // Not unit suffixes: index 1, a leading zero, no digits, nothing before the dot.
  EXPECT_EQ(product_of("soda.1"), "soda.1");
  EXPECT_EQ(product_of("soda.02"), "soda.02");
  EXPECT_EQ(product_of("soda."), "soda.");
  EXPECT_EQ(product_of(".2"), ".2");
  EXPECT_EQ(unit_index("soda.3"), 3u);
  EXPECT_EQ(unit_index("soda"), 1u);
  EXPECT_EQ(unit_name("soda", 1), "soda");
  EXPECT_EQ(unit_name("soda", 4), "soda.4");
  EXPECT_TRUE(has_unit_suffix("v1.0"));
  EXPECT_FALSE(has_unit_suffix("shelf1"));
}

TEST(Unit, ANamerGivesEachMentionTheNextUnit) {
  UnitNamer n;
  EXPECT_EQ(n.name("soda.2"), "soda.2");
  EXPECT_EQ(n.name("soda"), "soda");
  EXPECT_EQ(n.name("soda"), "soda.3");
  EXPECT_EQ(n.name("beer"), "beer");
  EXPECT_EQ(n.name("soda.3"), "");  // named twice
}

TEST(Unit, TheDomainKnowsUnitsAsTheirProduct) {
  const Domain d = testing::shipped_domain("supermarket");
  ASSERT_NE(d.item("soda.7"), nullptr);
  EXPECT_EQ(d.item("soda.7")->id, "soda");
  EXPECT_EQ(d.home_of("soda.7"), "shelf1");
  EXPECT_EQ(d.item("soda.1"), nullptr);
  EXPECT_FALSE(d.in_catalogue("soda.7"));  // people order products
}

WorldState state(const Domain& d, const json& j) {
  auto s = parse_state(j, d, "test-state.json");
  if (!s) throw std::runtime_error(s.error().str());
  return std::move(s).value();
}

TEST(Stock, AStateFileCountsUnits) {
  const Domain d = testing::shipped_domain("supermarket");
  const WorldState s = state(
      d,
      {{"robot", {{"at", "customer"}, {"holding", {{"left", "beer"}, {"right", "beer"}}}}},
       {"report",
        {{{"item", "soda"}, {"at", "shelf1"}, {"count", 3}}, {{"item", "soda"}, {"at", "shelf2"}}}},
       {"observations", {{{"at", "shelf1"}, {"seen", {"soda", "soda"}}}}},
       {"requests", {"soda", "soda"}}});
  ASSERT_EQ(s.report.size(), 4u);
  EXPECT_EQ(s.report[0], (Placement{"soda", "shelf1"}));
  EXPECT_EQ(s.report[2], (Placement{"soda.3", "shelf1"}));
  EXPECT_EQ(s.report[3], (Placement{"soda.4", "shelf2"}));
  EXPECT_EQ(s.holding.at("left"), "beer");
  EXPECT_EQ(s.holding.at("right"), "beer.2");
  EXPECT_EQ(s.observations[0].seen, (std::vector<Term>{Term("soda"), Term("soda.2")}));
  EXPECT_EQ(s.requests, (std::vector<std::string>{"soda", "soda.2"}));
  // Written back, every unit is named: it reads the same.
  const WorldState again = state(d, state_to_json(s));
  EXPECT_EQ(again.report, s.report);
  EXPECT_EQ(again.holding, s.holding);
  EXPECT_EQ(again.observations[0].seen, s.observations[0].seen);
  EXPECT_EQ(units_in_stock(d, s).at("soda"), 4);
  EXPECT_EQ(units_in_stock(d, s).at("beer"), 2);
  EXPECT_EQ(further_units(d, s),
            (std::vector<std::string>{"soda.2", "soda.3", "soda.4", "beer.2"}));
}

// Once everything is sold the robot's own beliefs are empty, and that means none is left: the
// report does not come back (found by tests/soak/soak.py, where the store sold out and every
// later order was accepted for units the robot then could not find).
TEST(Stock, BeliefsOfItsOwnThatAreEmptyMeanNothingLeft) {
  const Domain d = testing::shipped_domain("supermarket");
  WorldState s = state(d, {{"robot", {{"at", "customer"}}},
                           {"report", {{{"item", "soda"}, {"at", "shelf1"}, {"count", 2}}}}});
  EXPECT_FALSE(s.own_beliefs);
  EXPECT_EQ(units_in_stock(d, s).at("soda"), 2);  // no beliefs of its own: the report stands
  s.own_beliefs = true;                           // formed, then every unit sold
  EXPECT_TRUE(believed(s).empty());
  EXPECT_TRUE(units_in_stock(d, s).empty());
  // Written and read back, a state file keeps the difference: "beliefs": [] is the robot's own.
  const json written = state_to_json(s);
  ASSERT_TRUE(written.contains("beliefs"));
  EXPECT_TRUE(written["beliefs"].empty());
  EXPECT_TRUE(state(d, written).own_beliefs);
  EXPECT_FALSE(state_to_json(state(d, {{"robot", {{"at", "customer"}}}})).contains("beliefs"));
}

// Sodas seen on two shelves are different sodas; the same place seen again may show the same.
TEST(Stock, SightingsAtTwoPlacesAreDifferentUnits) {
  const Domain d = testing::shipped_domain("supermarket");
  const WorldState s = state(d, {{"robot", {{"at", "shelf1"}}},
                                 {"report", {{{"item", "soda"}, {"at", "shelf1"}, {"count", 4}}}},
                                 {"observations",
                                  {{{"at", "shelf2"}, {"seen", {"soup", "soda"}}},
                                   {{"at", "shelf1"}, {"seen", {"soda", "soda"}}},
                                   {{"at", "shelf2"}, {"seen", {"soda"}}},
                                   {{"at", "shelf3"}, {"seen", {"soda.4", "soda"}}}}}});
  EXPECT_EQ(s.observations[0].seen, (std::vector<Term>{Term("soup"), Term("soda")}));
  EXPECT_EQ(s.observations[1].seen, (std::vector<Term>{Term("soda.2"), Term("soda.3")}));
  EXPECT_EQ(s.observations[2].seen, (std::vector<Term>{Term("soda")}));  // shelf2 again
  EXPECT_EQ(s.observations[3].seen, (std::vector<Term>{Term("soda.4"), Term("soda.5")}));
  // Bare names never take a unit another place names, even one named later in the file.
  const WorldState t = state(
      d, {{"robot", {{"at", "shelf1"}}},
          {"observations",
           {{{"at", "shelf1"}, {"seen", {"soda"}}}, {{"at", "shelf2"}, {"seen", {"soda"}}}}}});
  EXPECT_EQ(t.observations[1].seen, (std::vector<Term>{Term("soda.2")}));
  const WorldState u = state(d, {{"robot", {{"at", "shelf1"}}},
                                 {"observations",
                                  {{{"at", "shelf1"}, {"seen", {"soda"}}},
                                   {{"at", "shelf2"}, {"seen", {"soda"}}},
                                   {{"at", "shelf3"}, {"seen", {"soda"}}}}}});
  EXPECT_EQ(u.observations[0].seen, (std::vector<Term>{Term("soda")}));
  EXPECT_EQ(u.observations[2].seen, (std::vector<Term>{Term("soda.3")}));
  const WorldState again = state(d, state_to_json(s));
  for (std::size_t i = 0; i < s.observations.size(); ++i)
    EXPECT_EQ(again.observations[i].seen, s.observations[i].seen);
}

TEST(Stock, AUnitNamedTwiceOrACountedUnitIsAClearError) {
  const Domain d = testing::shipped_domain("supermarket");
  auto twice = parse_state(
      {{"robot", {{"at", "customer"}}},
       {"report",
        {{{"item", "soda.2"}, {"at", "shelf1"}}, {{"item", "soda.2"}, {"at", "shelf2"}}}}},
      d, "s.json");
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().pointer, "/report/1/item");
  EXPECT_NE(twice.error().message.find("named twice"), std::string::npos);
  auto counted = parse_state({{"robot", {{"at", "customer"}}},
                              {"report", {{{"item", "soda.2"}, {"at", "shelf1"}, {"count", 2}}}}},
                             d, "s.json");
  ASSERT_FALSE(counted);
  EXPECT_EQ(counted.error().pointer, "/report/0/count");
}

TEST(Stock, StaticFactsCoverEveryUnit) {
  const Domain d = testing::shipped_domain("supermarket");
  WorldState s;
  s.report = {{"soda", "shelf1"}, {"soda.2", "shelf2"}};
  const FactBase kb = static_facts(d, s);
  EXPECT_TRUE(kb.contains(Term("belongs", {Term("soda.2"), Term("shelf1")})));
  EXPECT_TRUE(kb.contains(Term("category", {Term("soda.2"), Term("drinks")})));
  EXPECT_TRUE(kb.contains(Term("item", {Term("soda.2")})));
  EXPECT_FALSE(kb.contains(Term("item", {Term("soda.3")})));
}

TEST(Stock, ASightingNamesTheUnitsBelievedThereFirst) {
  const Domain d = testing::shipped_domain("supermarket");
  WorldState s;
  s.report = {{"soda", "shelf1"}, {"soda.2", "shelf1"}, {"soda.3", "shelf2"}, {"beer", "shelf1"}};
  s.requests = {"soda.2"};
  // One soda seen at shelf1: the requested one of the two believed there.
  EXPECT_EQ(name_seen(d, s, "shelf1", {"soda", "beer"}),
            (std::vector<std::string>{"soda.2", "beer"}));
  // What is searched for comes first.
  EXPECT_EQ(name_seen(d, s, "shelf1", {"soda"}, {"soda"}), (std::vector<std::string>{"soda"}));
  // Three at shelf1: the two believed there, then the one believed at shelf2.
  EXPECT_EQ(name_seen(d, s, "shelf1", {"soda", "soda", "soda"}),
            (std::vector<std::string>{"soda.2", "soda", "soda.3"}));
  // Four: a new one.
  EXPECT_EQ(name_seen(d, s, "shelf1", {"soda", "soda", "soda", "soda"}).back(), "soda.4");
  // Units believed nowhere (reported, not believed now) come before one from elsewhere; the
  // requested one first.
  s.beliefs = {{"soda.3", "shelf2"}};
  EXPECT_EQ(name_seen(d, s, "shelf1", {"soda"}), (std::vector<std::string>{"soda.2"}));
  EXPECT_EQ(name_seen(d, s, "shelf1", {"soda", "soda", "soda"}),
            (std::vector<std::string>{"soda.2", "soda", "soda.3"}));
  // Never one the robot holds or has handed over; ids that are no item stay.
  s.holding = {{"left", "soda"}};
  s.handed_over = {"soda.2"};
  EXPECT_EQ(name_seen(d, s, "shelf1", {"soda", "puddle"}),
            (std::vector<std::string>{"soda.3", "puddle"}));
}

TEST(Stock, ARequestIsServedByAUnitInTheStoreNoOtherRequestNames) {
  const Domain d = testing::shipped_domain("supermarket");
  WorldState s;
  s.beliefs = {{"soda", "shelf1"}, {"soda.2", "shelf1"}, {"soda.3", "customer"}};
  EXPECT_EQ(serving_unit(d, s, "soda"), "soda");
  s.requests = {"soda"};
  EXPECT_EQ(serving_unit(d, s, "soda"), "soda.2");
  s.requests = {"soda", "soda.2"};
  // soda.3 is at the hand-over place: it has left the store; a new unit, believed nowhere.
  EXPECT_EQ(serving_unit(d, s, "soda"), "soda.4");
  s.holding = {{"right", "soda.5"}};
  EXPECT_EQ(serving_unit(d, s, "soda"), "soda.5");
  EXPECT_EQ(serving_unit(d, s, "cereal"), "cereal");  // none known: the first unit
}

// Of the units in the store, the one nearest the robot and the customer point.
TEST(Stock, ARequestIsServedByTheUnitWithTheShortestWay) {
  const Domain d = testing::shipped_domain("supermarket");
  WorldState s;
  s.beliefs = {{"soda", "shelf3"}, {"soda.2", "shelf1"}, {"soda.3", "shelf2"}};
  s.robot_at = "shelf3";
  // From shelf3: to shelf3 0 m and back 3 m; to shelf1 2 m and back 1 m: a tie, the first wins.
  EXPECT_EQ(serving_unit(d, s, "soda"), "soda");
  s.robot_at = "customer";  // 3 + 3, 1 + 1, 2 + 2
  EXPECT_EQ(serving_unit(d, s, "soda"), "soda.2");
  s.requests = {"soda.2"};
  EXPECT_EQ(serving_unit(d, s, "soda"), "soda.3");
}

TEST(Stock, UnitsTradeNamesEverywhereButInTheRequests) {
  WorldState s;
  s.report = {{"soda", "shelf1"}, {"soda.2", "shelf2"}};
  s.beliefs = {{"soda.2", "shelf2"}};
  s.holding = {{"left", "soda"}};
  s.observations = {Observation{"shelf2", {Term("soda.2"), Term("soup")}}};
  s.handed_over = {"soda.3"};
  s.requests = {"soda"};
  swap_units(s, "soda", "soda.2");
  EXPECT_EQ(s.report, (std::vector<Placement>{{"soda.2", "shelf1"}, {"soda", "shelf2"}}));
  EXPECT_EQ(s.beliefs, (std::vector<Placement>{{"soda", "shelf2"}}));
  EXPECT_EQ(s.holding.at("left"), "soda.2");
  EXPECT_EQ(s.observations[0].seen, (std::vector<Term>{Term("soda"), Term("soup")}));
  EXPECT_EQ(s.handed_over, (std::vector<std::string>{"soda.3"}));
  EXPECT_EQ(s.requests, (std::vector<std::string>{"soda"}));
}

// A store with three sodas reported on shelf1: two are seen there and one on shelf2. The
// diagnosis places two and misplaces one; the decision brings the customer one of the sodas
// where they belong and carries the misplaced one back.
TEST(Stock, TheCycleReasonsAboutUnits) {
  const Domain d = testing::shipped_domain("supermarket");
  const WorldState s = state(
      d,
      {{"robot", {{"at", "shelf2"}}},
       {"report",
        {{{"item", "soda"}, {"at", "shelf1"}, {"count", 3}}, {{"item", "soup"}, {"at", "shelf2"}}}},
       {"observations",
        {{{"at", "shelf1"}, {"seen", {"soda", "soda"}}},
         {{"at", "shelf2"}, {"seen", {"soup", "soda.3"}}}}},
       {"requests", {"soda"}}});
  const CycleResult r = run_cycle(d, s, {});
  ASSERT_TRUE(r.diagnosis.found) << r.diagnosis.problem;
  std::vector<std::string> actions;
  for (const auto& a : r.diagnosis.best.actions)
    actions.push_back(a.action.str() + "@" + a.context);
  EXPECT_NE(std::find(actions.begin(), actions.end(), "misplace(soda.3)@shelf2"), actions.end());
  EXPECT_NE(std::find(actions.begin(), actions.end(), "place(soda)@shelf1"), actions.end());
  EXPECT_NE(std::find(actions.begin(), actions.end(), "place(soda.2)@shelf1"), actions.end());
  std::vector<std::string> chosen;
  for (const auto& g : r.decision.chosen) chosen.push_back(g.action.str());
  std::sort(chosen.begin(), chosen.end());
  EXPECT_EQ(chosen, (std::vector<std::string>{"bring(soda,shelf1)", "rearrange(soda.3,shelf1)"}));
  ASSERT_TRUE(r.planning.found) << r.planning.problem;
  std::vector<std::string> steps;
  for (const auto& st : r.planning.plan.steps) steps.push_back(st.label);
  EXPECT_NE(std::find(steps.begin(), steps.end(), "grasp(soda.3)"), steps.end());
  EXPECT_NE(std::find(steps.begin(), steps.end(), "grasp(soda)"), steps.end());
  EXPECT_EQ(std::find(steps.begin(), steps.end(), "grasp(soda.2)"), steps.end());
}

}  // namespace
}  // namespace situate
