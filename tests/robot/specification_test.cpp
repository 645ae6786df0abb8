// Specification: symbolic places to poses in the map frame (Eigen), from the domain file.
#include "robot/specification.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/paths.hpp"

namespace situate {
namespace {

TEST(Specification, ThePapersShelvesLieAlongOneAisleFromTheCustomer) {
  const Domain d = testing::shipped_domain("supermarket");
  const auto poses = place_poses(d);
  ASSERT_EQ(poses.size(), d.locations.size());
  for (const auto& l : d.locations) {
    const PlacePose& p = poses.at(l.id);
    EXPECT_DOUBLE_EQ(p.x, l.position.x()) << l.id;
    EXPECT_DOUBLE_EQ(p.y, l.position.y()) << l.id;
  }
  EXPECT_DOUBLE_EQ(poses.at(d.robot.home).theta, 0.0);
  EXPECT_FALSE(place_pose(d, "atlantis"));
}

TEST(Specification, HeadingsFaceThePlaceFromHomeAndWhatIsSeenLiesAlongItsFace) {
  Domain d;
  d.robot.home = "door";
  d.locations = {{"door", {0.0, 0.0}}, {"north", {0.0, 3.0}}, {"east", {2.0, 0.0}}};
  const PlacePose north = *place_pose(d, "north");
  EXPECT_NEAR(north.theta, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(place_pose(d, "east")->theta, 0.0, 1e-12);
  // Facing north, the face runs east-west: three things 0.25 m apart, centred on the place.
  const PlacePose left = seen_pose(north, 0, 3), mid = seen_pose(north, 1, 3),
                  right = seen_pose(north, 2, 3);
  EXPECT_NEAR(mid.x, 0.0, 1e-12);
  EXPECT_NEAR(mid.y, 3.0, 1e-12);
  EXPECT_NEAR(left.x, 0.25, 1e-12);
  EXPECT_NEAR(right.x, -0.25, 1e-12);
  EXPECT_NEAR(left.y, 3.0, 1e-12);
  // The transform is a rigid one: the place's own origin is the place.
  const Eigen::Vector2d o = north.map_from_place() * Eigen::Vector2d::Zero();
  EXPECT_NEAR((o - Eigen::Vector2d(0.0, 3.0)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace situate
