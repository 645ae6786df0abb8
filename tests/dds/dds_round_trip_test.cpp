// DdsRobot against the robot side of the DDS topics in the same process (SimNode over a
// SimWorld), on a domain id of its own and a partition unique to this process: commands,
// results, the face and speech, speech in, status, and a robot that falls silent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "robot/dds/core/dds_robot.hpp"
#include "robot/sim/sim_node.hpp"
#include "tests/robot/run_support.hpp"

namespace situate::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kDomain = 71;  // the in-process DDS tests' own domain

std::string unique_partition(const std::string& test) {
  return "test-" + test + "-" + std::to_string(::getpid());
}

struct InProcess : ::testing::Test {
  Domain domain = testing::shipped_domain("supermarket");
  sim::SimWorld world{domain, testing::shipped_world("paper.json", domain)};
  std::string partition =
      unique_partition(::testing::UnitTest::GetInstance()->current_test_info()->name());
  sim::SimNode node{world, domain, kDomain, partition};
  DdsRobot robot{[this] {
    DdsRobotOptions o;
    o.domain = kDomain;
    o.partition = partition;
    return o;
  }()};

  void SetUp() override {
    node.start();
    ASSERT_TRUE(robot.wait_for_robot(10s)) << "robot never matched: " << to_string(robot.link());
  }
};

TEST_F(InProcess, PaperMovesSearchesGraspsAndReleases) {
  EXPECT_EQ(robot.link(), RobotLink::kAlive);
  ASSERT_TRUE(robot.move("shelf1").ok());
  auto seen = robot.search("soda");
  EXPECT_EQ(seen.failure, FailureKind::kNotFound) << seen.detail;
  EXPECT_EQ(seen.seen, (std::vector<std::string>{"soup", "beer"}));
  auto soup = robot.search("soup");
  EXPECT_TRUE(soup.ok()) << soup.detail;
  auto g = robot.grasp("soup");
  ASSERT_TRUE(g.ok()) << g.detail;
  EXPECT_FALSE(g.arm.empty());
  ASSERT_TRUE(robot.move("shelf2").ok());
  ASSERT_TRUE(robot.release("soup").ok());
  auto lock = node.lock_world();
  EXPECT_EQ(world.contents("shelf2"), (std::vector<std::string>{"cereal", "soup"}));
  EXPECT_EQ(world.log(),
            (std::vector<std::string>{"move(shelf1)", "search(soda)", "search(soup)", "grasp(soup)",
                                      "move(shelf2)", "release(soup)"}));
}

// Specification on the wire: goals carry the place's pose in the map frame, and a pose that is
// not where the place is on the robot's map is refused rather than driven to.
TEST_F(InProcess, GoalsCarryThePlacesPoses) {
  DdsRobotOptions o;
  o.domain = kDomain;
  o.partition = partition;
  o.places = place_poses(domain);
  DdsRobot posed(o);
  ASSERT_TRUE(posed.wait_for_robot(10s));
  EXPECT_TRUE(posed.move("shelf2").ok());
  o.places["shelf3"].x += 5.0;  // a map that disagrees with the robot's
  DdsRobot wrong(o);
  ASSERT_TRUE(wrong.wait_for_robot(10s));
  const auto r = wrong.move("shelf3");
  EXPECT_EQ(r.failure, FailureKind::kNavigationFailed);
  EXPECT_THAT(r.detail, ::testing::HasSubstr("not where shelf3 is on the map"));
}

TEST_F(InProcess, FailuresCrossTheWireWithTheirKind) {
  {
    auto lock = node.lock_world();
    world.inject("grasp", FailureKind::kNotGrasped, 1);
  }
  ASSERT_TRUE(robot.move("shelf3").ok());
  auto g = robot.grasp("soda");
  EXPECT_EQ(g.failure, FailureKind::kNotGrasped);
  EXPECT_EQ(g.detail, "soda slipped");
  EXPECT_EQ(robot.release("beer").failure, FailureKind::kOther);
  EXPECT_EQ(robot.move("nowhere").failure, FailureKind::kNavigationFailed);
  EXPECT_EQ(robot.search("").failure, FailureKind::kNone);
  ASSERT_TRUE(robot.move("warehouse").ok());
  EXPECT_EQ(robot.search("").failure, FailureKind::kNothingSeen);
}

TEST_F(InProcess, FaceSpeechAndStatus) {
  EXPECT_TRUE(robot.face(Emotion::kFear, 0.7).ok());
  EXPECT_TRUE(robot.say("hello").ok());
  {
    auto lock = node.lock_world();
    ASSERT_EQ(world.faces().size(), 1u);
    EXPECT_EQ(world.faces()[0].first, Emotion::kFear);
    EXPECT_DOUBLE_EQ(world.faces()[0].second, 0.7);
    EXPECT_EQ(world.said(), (std::vector<std::string>{"hello"}));
  }
  ASSERT_TRUE(robot.move("shelf3").ok());
  ASSERT_TRUE(robot.grasp("soda").ok());
  // The status follows every command; it may arrive a moment after the result.
  auto holds_soda = [](const RobotStatusView& v) {
    for (const auto& [arm, item] : v.arms)
      if (item == "soda") return true;
    return false;
  };
  const auto until = Clock::now() + 5s;
  std::optional<RobotStatusView> s;
  while (Clock::now() < until) {
    s = robot.status();
    if (s && holds_soda(*s)) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(s);
  EXPECT_EQ(s->at, "shelf3");
  EXPECT_EQ(s->state, "idle");  // exactly: no move under way
  EXPECT_EQ(s->robot, partition);
  EXPECT_EQ(s->arms.size(), domain.robot.arms.size());
  EXPECT_TRUE(holds_soda(*s));
}

TEST_F(InProcess, WhatPeopleSayArrivesAsSpeechIn) {
  EXPECT_FALSE(robot.listen().heard);
  {
    auto lock = node.lock_world();
    world.hear(Term("request", {Term("soda")}), "order-7");
  }
  ListenResult h;
  const auto until = Clock::now() + 5s;
  while (!(h = robot.listen()).heard && Clock::now() < until) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(h.heard);
  EXPECT_EQ(h.event.content.str(), "request(soda)");
  EXPECT_EQ(h.event.order_id.str(), "order-7");
}

TEST_F(InProcess, ASilentRobotIsLostWithinTheBound) {
  ASSERT_TRUE(robot.move("shelf1").ok());
  node.set_heartbeat(false);
  const auto silent = Clock::now();
  while (robot.link() == RobotLink::kAlive && Clock::now() - silent < 5s)
    std::this_thread::sleep_for(5ms);
  const auto noticed = Clock::now() - silent;
  EXPECT_EQ(robot.link(), RobotLink::kLost);
  // The stated bound is lost_after + poll (1.05 s), plus a heartbeat period for the beat that
  // may have been in flight; the test holds it to three times that, which no loaded machine
  // misses unless the link is never noticed lost, and records the figure (noticed_ms).
  EXPECT_LE(noticed, 3 * (robot.options().lost_after + robot.options().poll));
  ::testing::Test::RecordProperty(
      "noticed_ms",
      std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(noticed).count()));
  const auto t0 = Clock::now();
  auto r = robot.move("shelf2");
  EXPECT_EQ(r.failure, FailureKind::kRobotLost);
  EXPECT_EQ(r.detail.rfind("robot lost", 0), 0u) << r.detail;
  // Known lost, a command fails at once; three times lost_after rules out waiting it out.
  EXPECT_LE(Clock::now() - t0, 3 * robot.options().lost_after);
  node.set_heartbeat(true);
  ASSERT_TRUE(robot.wait_for_robot(5s));
  EXPECT_TRUE(robot.move("shelf2").ok());
}

TEST(DdsRobotAlone, NoRobotIsAFailureNotAHang) {
  DdsRobotOptions o;
  o.domain = kDomain;
  o.partition = unique_partition("nobody");
  o.lost_after = 300ms;
  DdsRobot robot(o);
  EXPECT_EQ(robot.link(), RobotLink::kNeverSeen);
  const auto t0 = Clock::now();
  auto r = robot.grasp("soda");
  EXPECT_EQ(r.failure, FailureKind::kRobotLost);
  EXPECT_EQ(r.detail.rfind("robot lost", 0), 0u) << r.detail;
  EXPECT_LE(Clock::now() - t0, 3s);  // never a hang: it fails, it does not wait for a robot
  EXPECT_FALSE(robot.listen().heard);
}

}  // namespace
}  // namespace situate::dds
