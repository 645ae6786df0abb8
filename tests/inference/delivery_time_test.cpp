// The time of one delivery from the domain's travel and action times (what the queue's wait
// estimate adds up): the supermarket's bring, timed as the planner times its steps; a domain
// without a hand-over place has none.
#include "inference/delivery_time.hpp"

#include <gtest/gtest.h>

#include "tests/support/paths.hpp"

namespace situate {
namespace {

TEST(DeliveryTime, TheSupermarketsBringIsTimedByItsSteps) {
  const Domain d = testing::shipped_domain("supermarket");
  // move(shelf1): 1 m at 1 s/m; search 1; grasp 5; move(customer) 1; release 1.
  EXPECT_DOUBLE_EQ(delivery_time(d, "soda", "shelf1").value(), 9.0);
  // From shelf3, 3 m each way.
  EXPECT_DOUBLE_EQ(delivery_time(d, "biscuits", "shelf3").value(), 13.0);
}

TEST(DeliveryTime, TravelAndActionTimesComeFromTheDomain) {
  Domain d = testing::shipped_domain("supermarket");
  d.planning.time_per_distance = 2.0;
  for (auto& p : d.planning.primitives)
    if (p.name == "grasp") p.time.constant = 10.0;
  EXPECT_DOUBLE_EQ(delivery_time(d, "soda", "shelf1").value(), 2.0 + 1.0 + 10.0 + 2.0 + 1.0);
}

TEST(DeliveryTime, NoHandOverPlaceNoEstimate) {
  Domain d = testing::shipped_domain("supermarket");
  d.robot.handover.clear();
  EXPECT_FALSE(delivery_time(d, "soda", "shelf1").has_value());
  EXPECT_FALSE(delivery_time(testing::shipped_domain("ward"), "insulin", "pharmacy").has_value());
}

}  // namespace
}  // namespace situate
