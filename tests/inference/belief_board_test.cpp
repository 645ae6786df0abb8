// The fleet's shared beliefs (inference/task/belief_board.hpp): what one robot's step changed
// reaches the board and, adopted, another robot's beliefs, without undoing what a third
// changed meanwhile; the units a robot serves or holds are reserved from the others.
#include "inference/task/belief_board.hpp"

#include <gtest/gtest.h>

#include "inference/stock.hpp"
#include "inference/task/beliefs.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

class BeliefBoardTest : public ::testing::Test {
 protected:
  BeliefBoardTest() : domain_(testing::shipped_domain("supermarket")) {
    start_.report = {{"soda", "shelf1"}, {"soda.2", "shelf1"}, {"beer", "shelf2"}};
    start_.robot_at = "customer";
  }
  Domain domain_;
  WorldState start_;
};

TEST_F(BeliefBoardTest, AStepsChangeReachesTheOthersAndConcurrentChangesBothStay) {
  Beliefs a(domain_, start_), b(domain_, start_), c(domain_, start_);
  BeliefBoard board(shared_part(a.state()));

  // a takes soda at shelf1; meanwhile b sees that the beer is not at shelf2.
  const SharedBeliefs a0 = shared_part(a.state()), b0 = shared_part(b.state());
  a.moved_to("shelf1");
  a.grasped("", "soda");
  b.moved_to("shelf2");
  b.observe("shelf2", {});
  board.publish("a", belief_change(a0, shared_part(a.state())), {"soda"});
  board.publish("b", belief_change(b0, shared_part(b.state())), {});
  EXPECT_EQ(board.version(), 3u);  // a's claim, a's change, b's change

  c.adopt(board.shared(), board.reserved_for("c"));
  const auto where = [&](const Beliefs& x, const std::string& unit) -> std::string {
    for (const auto& p : believed(x.state()))
      if (p.item == unit) return p.location;
    return "";
  };
  EXPECT_EQ(where(c, "soda"), "");            // a holds it
  EXPECT_EQ(where(c, "beer"), "");            // b saw it is not at shelf2
  EXPECT_EQ(where(c, "soda.2"), "shelf1");    // nobody changed it
  EXPECT_EQ(c.state().robot_at, "customer");  // c's own place stays its own
  EXPECT_TRUE(c.state().holding.empty());
  ASSERT_EQ(c.state().observations.size(), 1u);
  EXPECT_EQ(*c.state().observations[0].at, "shelf2");

  // The soda a serves is not c's to serve: c's request is for the other unit.
  EXPECT_EQ(c.state().reserved, std::vector<std::string>{"soda"});
  EXPECT_EQ(serving_unit(domain_, c.state(), "soda"), "soda.2");
  // a's held soda is still in stock, as the fleet sees it.
  EXPECT_EQ(units_in_stock(domain_, c.state()).at("soda"), 2);
}

TEST_F(BeliefBoardTest, HandedOverReportedAndFactsMerge) {
  Beliefs a(domain_, start_), b(domain_, start_);
  BeliefBoard board(shared_part(a.state()));
  const SharedBeliefs a0 = shared_part(a.state());
  a.moved_to("shelf1");
  a.grasped("", "soda");
  a.moved_to("customer");
  a.released("soda");
  a.know(Term("wet", {Term("door")}));
  a.reported("beer", "shelf3", true);
  const BeliefChange change = belief_change(a0, shared_part(a.state()));
  EXPECT_FALSE(change.empty());
  board.publish("a", change, {});
  b.adopt(board.shared(), board.reserved_for("b"));
  EXPECT_NE(std::find(b.state().handed_over.begin(), b.state().handed_over.end(), "soda"),
            b.state().handed_over.end());
  EXPECT_NE(std::find(b.state().facts.begin(), b.state().facts.end(), Term("wet", {Term("door")})),
            b.state().facts.end());
  EXPECT_EQ(units_in_stock(domain_, b.state()).at("soda"), 1);
  EXPECT_TRUE(b.state().reserved.empty());
  // A change adopted and published back is no change.
  const SharedBeliefs b0 = shared_part(b.state());
  EXPECT_TRUE(belief_change(b0, shared_part(b.state())).empty());
}

// Between its steps a robot publishes, then adopts: its own observation, made before another
// robot's came in, stays the last of its own list, the one its diagnosis takes as current.
TEST_F(BeliefBoardTest, ARobotsOwnLastObservationStaysItsCurrentOne) {
  Beliefs a(domain_, start_), b(domain_, start_);
  BeliefBoard board(shared_part(a.state()));
  const SharedBeliefs b0 = shared_part(b.state()), a0 = shared_part(a.state());
  b.moved_to("shelf1");
  b.observe("shelf1", {"soda", "soda.2"});
  a.moved_to("shelf2");
  a.observe("shelf2", {});
  board.publish("b", belief_change(b0, shared_part(b.state())), {});
  board.publish("a", belief_change(a0, shared_part(a.state())), {});
  ASSERT_EQ(board.shared().observations.size(), 2u);
  EXPECT_EQ(*board.shared().observations.back().at, "shelf2");  // a's came last
  b.adopt(board.shared(), board.reserved_for("b"));
  ASSERT_EQ(b.state().observations.size(), 2u);
  EXPECT_EQ(*b.state().observations.back().at, "shelf1");  // b's own stays its current one
  a.adopt(board.shared(), board.reserved_for("a"));
  EXPECT_EQ(*a.state().observations.back().at, "shelf2");
}

}  // namespace
}  // namespace situate
