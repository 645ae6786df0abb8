// The robot's beliefs on their own: how they start, what sightings, the robot's own grasps and
// releases, people's reports, the robot's own report and accepted diagnoses make of them.
#include "inference/task/beliefs.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "inference/cycle.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::HasSubstr;

std::optional<std::string> where_believed(const WorldState& s, const std::string& item) {
  for (const auto& p : s.beliefs)
    if (p.item == item) return p.location;
  return std::nullopt;
}

std::vector<std::string> seen_in(const Observation& o) {
  std::vector<std::string> out;
  for (const auto& t : o.seen) out.push_back(t.str());
  std::sort(out.begin(), out.end());
  return out;
}

class BeliefsTest : public ::testing::Test {
 protected:
  Domain domain_ = testing::shipped_domain("supermarket");
  WorldState paper_ = testing::shipped_state("supermarket", "paper-state.json", domain_);
};

TEST_F(BeliefsTest, TheyStartFromTheReportWithTheRobotAtHome) {
  WorldState s;
  s.report = {{"soda", "shelf1"}};
  const Beliefs b(domain_, s);
  EXPECT_EQ(b.state().robot_at, "customer");
  EXPECT_TRUE(b.state().own_beliefs);
  EXPECT_EQ(where_believed(b.state(), "soda"), "shelf1");
  EXPECT_TRUE(b.knowledge().contains(Term("believed_at", {Term("soda"), Term("shelf1")})));
  EXPECT_TRUE(b.knowledge().contains(Term("robot_at", {Term("customer")})));
}

TEST_F(BeliefsTest, ObservationsRecordWhatTheUnseenAgentLeft) {
  Beliefs b(domain_, paper_);  // at shelf1: soda, beer reported there
  b.grasped("", "beer");       // the robot takes the beer from shelf1
  EXPECT_EQ(b.state().holding.at("right"), "beer");
  EXPECT_EQ(where_believed(b.state(), "beer"), std::nullopt);
  b.observe("shelf1", {"soup"});  // it sees soup only: the soda is not here
  EXPECT_EQ(seen_in(b.state().observations.back()), (std::vector<std::string>{"beer", "soup"}));
  EXPECT_EQ(where_believed(b.state(), "soda"), std::nullopt);
  EXPECT_EQ(where_believed(b.state(), "soup"), "shelf1");
  b.moved_to("shelf2");
  b.released("beer");  // put down at shelf2 by the robot itself
  EXPECT_TRUE(b.state().holding.empty());
  EXPECT_EQ(where_believed(b.state(), "beer"), "shelf2");
  b.observe("shelf2", {"beer", "cereal"});
  EXPECT_EQ(seen_in(b.state().observations.back()), (std::vector<std::string>{"cereal"}));
  EXPECT_EQ(where_believed(b.state(), "cereal"), "shelf2");
}

TEST_F(BeliefsTest, AnItemAtAHandOverPlaceHasLeftTheWorld) {
  Beliefs b(domain_, paper_);
  b.set_belief("soda", "customer");
  EXPECT_EQ(where_believed(b.state(), "soda"), std::nullopt);
  EXPECT_EQ(b.state().handed_over, (std::vector<std::string>{"soda"}));
  b.set_belief("soda", "shelf3");  // back in the world
  EXPECT_TRUE(b.state().handed_over.empty());
  EXPECT_EQ(where_believed(b.state(), "soda"), "shelf3");
}

TEST_F(BeliefsTest, AReportNamesTheUnitMeant) {
  Beliefs b(domain_, paper_);
  // The one soda, believed at shelf1, reported at shelf3: it was moved.
  EXPECT_EQ(b.reported("soda", "shelf3", true), "soda");
  EXPECT_EQ(where_believed(b.state(), "soda"), "shelf3");
  EXPECT_EQ(std::count_if(b.state().report.begin(), b.state().report.end(),
                          [](const Placement& p) { return p.item == "soda"; }),
            1);
  EXPECT_EQ(b.state().report.back(), (Placement{"soda", "shelf3"}));
  // A unit named is that unit.
  EXPECT_EQ(b.reported("soda.2", "shelf1", true), "soda.2");
  EXPECT_EQ(where_believed(b.state(), "soda.2"), "shelf1");
  EXPECT_EQ(where_believed(b.state(), "soda"), "shelf3");
  // believe: the one believed there; the beliefs only, the report stays as it was.
  const std::size_t reported = b.state().report.size();
  EXPECT_EQ(b.reported("soda", "shelf1", false), "soda.2");
  EXPECT_EQ(b.state().report.size(), reported);
  // A pending where(U) names the unit its answer means.
  EXPECT_EQ(b.placed_unit("soda", "shelf2", Term("where", {Term("soda.2")})), "soda.2");
  EXPECT_EQ(b.placed_unit("soda", "shelf3", Term()), "soda");
}

TEST_F(BeliefsTest, TheRobotsOwnReportIsFollowed) {
  Beliefs b(domain_, paper_);
  EXPECT_EQ(b.follow_robot("shelf1", {}), "");  // as believed: nothing to say
  const std::string noticed = b.follow_robot("shelf2", {{"left", "soup"}});
  EXPECT_THAT(noticed, HasSubstr("at shelf2 (believed at shelf1)"));
  EXPECT_THAT(noticed, HasSubstr("holding soup in left (believed nothing)"));
  EXPECT_EQ(b.state().robot_at, "shelf2");
  EXPECT_EQ(b.state().holding.at("left"), "soup");
  EXPECT_EQ(where_believed(b.state(), "soup"), std::nullopt);  // in a hand: at no place
  b.follow_robot("nowhere", {{"left", "soup"}});               // no location of the domain
  EXPECT_EQ(b.state().robot_at, "shelf2");
}

TEST_F(BeliefsTest, FactsAreKnownAndForgotten) {
  Beliefs b(domain_, paper_);
  const Term wet("wet", {Term("floor")});
  b.know(wet);
  b.know(wet);
  EXPECT_EQ(std::count(b.state().facts.begin(), b.state().facts.end(), wet), 1);
  b.forget(wet);
  EXPECT_TRUE(b.state().facts.empty());
  EXPECT_TRUE(b.state().retracted.empty());  // not a static fact: nothing to retract
  ASSERT_FALSE(domain_.static_facts().facts().empty());
  const Term fixed = *domain_.static_facts().facts().begin();
  b.forget(fixed);
  EXPECT_EQ(b.state().retracted, (std::vector<Term>{fixed}));
  const std::vector<Term> known = b.known_facts();
  EXPECT_EQ(std::count(known.begin(), known.end(), fixed), 0);
  b.know(fixed);
  EXPECT_TRUE(b.state().retracted.empty());
}

TEST_F(BeliefsTest, RequestsAreForUnits) {
  WorldState s = paper_;
  s.requests.clear();
  Beliefs b(domain_, s);
  EXPECT_EQ(b.heard_as_units(Term("request", {Term("soda")})), Term("request", {Term("soda")}));
  b.request("soda");
  b.request("soda");
  EXPECT_EQ(b.state().requests, (std::vector<std::string>{"soda"}));
  EXPECT_TRUE(b.requested("soda"));
  EXPECT_TRUE(b.knowledge().contains(Term("requested", {Term("soda")})));
  b.served("soda");
  EXPECT_FALSE(b.requested("soda"));
  b.grasped("right", "soda");
  EXPECT_TRUE(b.holds_only(Term("grasp", {Term("soda")})));
  EXPECT_FALSE(b.holds_only(Term("grasp", {Term("beer")})));
}

TEST_F(BeliefsTest, AnAcceptedDiagnosisIsBelieved) {
  Beliefs b(domain_, paper_);
  const CycleResult r = run_cycle(domain_, b.state(), {});
  ASSERT_TRUE(r.diagnosis.found);
  const auto world = hypothesized_world(domain_, b.state(), r.diagnosis);
  b.accept(r.diagnosis);
  ASSERT_EQ(b.state().beliefs.size(), world.size());
  for (const auto& [item, at] : world) EXPECT_EQ(where_believed(b.state(), item), at) << item;
  EXPECT_NE(where_believed(b.state(), "soda"), "shelf1");  // not where it was not seen
}

}  // namespace
}  // namespace situate
