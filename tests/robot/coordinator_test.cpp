// The robot's coordinator (robot/coordinator.hpp), the autonomous reactive systems below the
// dialogue manager, on a clock of the test's own: motion over time, the emergency stop and
// obstacles stopping it at once, refusals while they act; and the world's move in two halves.
#include "robot/coordinator.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

using namespace std::chrono_literals;
using Clock = Coordinator::Clock;

struct CoordinatorTest : ::testing::Test {
  Coordinator c;
  Clock::time_point t0 = Clock::time_point{} + 1000s;
  void start_move(std::uint64_t id = 7) { c.start({id, "customer", "shelf3", t0, t0 + 3s}); }
};

TEST_F(CoordinatorTest, AMoveArrivesWhenItsTimeIsUp) {
  EXPECT_FALSE(c.refusal("move", "shelf3", t0));
  start_move();
  EXPECT_TRUE(c.moving());
  EXPECT_EQ(c.next_change(), t0 + 3s);
  EXPECT_FALSE(c.poll(t0 + 1s));
  EXPECT_FALSE(c.poll(t0 + 2999ms));
  const auto e = c.poll(t0 + 3s);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->arrived);
  EXPECT_EQ(e->motion.command_id, 7u);
  EXPECT_EQ(e->motion.to, "shelf3");
  EXPECT_TRUE(e->by.empty());
  EXPECT_FALSE(c.moving());
  EXPECT_FALSE(c.next_change());
  EXPECT_EQ(c.reactive(t0 + 3s), "");
}

TEST_F(CoordinatorTest, TheEmergencyStopStopsAMoveAtOnceAndRefusesMotionUntilReleased) {
  start_move();
  const auto e = c.emergency_stop(true, "operator", t0 + 1s);
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->arrived);
  EXPECT_EQ(e->by, "emergency_stop");
  EXPECT_NE(e->reason.find("the robot is at customer"), std::string::npos) << e->reason;
  EXPECT_NE(e->reason.find("by operator"), std::string::npos) << e->reason;
  EXPECT_FALSE(c.moving());
  EXPECT_EQ(c.reactive(t0 + 1s), "emergency_stop");
  for (const char* cmd : {"move", "grasp", "release", "skill"})
    EXPECT_TRUE(c.refusal(cmd, "shelf1", t0 + 2s)) << cmd;
  EXPECT_THAT(c.refusal("skill", "", t0 + 2s, "sweep(door)").value_or(""),
              ::testing::HasSubstr("sweep(door) refused"));
  // Perception, the face and speech are not motion.
  EXPECT_FALSE(c.refusal("search", "", t0 + 2s));
  EXPECT_FALSE(c.refusal("say", "", t0 + 2s));
  // Engaging it again with nothing under way stops nothing.
  EXPECT_FALSE(c.emergency_stop(true, "operator", t0 + 2s));
  EXPECT_FALSE(c.emergency_stop(false, "", t0 + 3s));
  EXPECT_EQ(c.reactive(t0 + 3s), "");
  EXPECT_FALSE(c.refusal("move", "shelf1", t0 + 3s));
}

TEST_F(CoordinatorTest, AnObstacleOnTheWayStopsTheMoveAndRefusesThatWayUntilItClears) {
  start_move();
  // An obstacle on another way leaves the move alone.
  EXPECT_FALSE(c.obstacle("shelf1", t0 + 10s, t0 + 500ms));
  EXPECT_TRUE(c.moving());
  EXPECT_EQ(c.reactive(t0 + 500ms), "obstacle");
  EXPECT_TRUE(c.refusal("move", "shelf1", t0 + 600ms));
  EXPECT_FALSE(c.refusal("grasp", "", t0 + 600ms));  // an obstacle blocks ways, not arms
  EXPECT_FALSE(c.refusal("skill", "", t0 + 600ms));
  // On its way: stopped at once, the robot where it came from.
  const auto e = c.obstacle("shelf3", t0 + 2s, t0 + 1s);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->by, "obstacle");
  EXPECT_NE(e->reason.find("the way to shelf3"), std::string::npos) << e->reason;
  EXPECT_TRUE(c.refusal("move", "shelf3", t0 + 1500ms));
  EXPECT_EQ(c.next_change(), t0 + 2s);
  // It clears by itself at its time.
  EXPECT_FALSE(c.poll(t0 + 2s));
  EXPECT_EQ(c.reactive(t0 + 2s), "");
  EXPECT_FALSE(c.refusal("move", "shelf3", t0 + 2s));
}

TEST_F(CoordinatorTest, AnObstacleOnEveryWayStaysUntilCleared) {
  EXPECT_FALSE(c.obstacle("", std::nullopt, t0));
  EXPECT_TRUE(c.refusal("move", "shelf2", t0 + 1000s));
  EXPECT_EQ(c.reactive(t0 + 1000s), "obstacle");
  EXPECT_FALSE(c.next_change());
  // A move started anyway (a caller that did not ask) is stopped at the next poll.
  start_move();
  const auto e = c.poll(t0 + 1s);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->by, "obstacle");
  c.clear_obstacle();
  EXPECT_FALSE(c.refusal("move", "shelf2", t0 + 1s));
}

TEST_F(CoordinatorTest, TheEmergencyStopWinsOverAnObstacle) {
  c.obstacle("", std::nullopt, t0);
  c.emergency_stop(true, "", t0);
  EXPECT_EQ(c.reactive(t0), "emergency_stop");
  EXPECT_EQ(c.reactive_detail(t0), "the emergency stop is engaged");
  c.emergency_stop(false, "", t0);
  EXPECT_EQ(c.reactive(t0), "obstacle");
}

// The world's move in two halves: between departing and arriving the robot is where it was.
TEST(WorldMotion, DepartThenArriveAndTheTravelTimeFromTheDomain) {
  const Domain d = testing::shipped_domain("supermarket");
  sim::SimWorld w(d, testing::shipped_world("paper.json", d));
  ASSERT_EQ(w.robot_at(), "customer");
  // Distance (customer at 0, shelf3 at 3 m) x time_per_distance (1).
  EXPECT_DOUBLE_EQ(w.travel_time("shelf3"), 3.0);
  EXPECT_DOUBLE_EQ(w.travel_time("customer"), 0.0);
  EXPECT_DOUBLE_EQ(w.travel_time("nowhere"), 0.0);
  EXPECT_TRUE(w.depart("shelf3").ok());
  EXPECT_EQ(w.robot_at(), "customer");
  w.arrive("shelf3");
  EXPECT_EQ(w.robot_at(), "shelf3");
  EXPECT_EQ(w.depart("nowhere").failure, FailureKind::kNavigationFailed);
  w.inject("move", FailureKind::kNavigationFailed, 1);
  EXPECT_EQ(w.depart("shelf1").failure, FailureKind::kNavigationFailed);
  EXPECT_EQ(w.robot_at(), "shelf3");
  EXPECT_EQ(w.log(), (std::vector<std::string>{"move(shelf3)", "move(nowhere)", "move(shelf1)"}));
}

}  // namespace
}  // namespace situate

namespace situate {
namespace {

std::size_t count_stopped(const RecordingSink& sink, const std::string& command) {
  std::size_t n = 0;
  for (const auto& r : sink.all<RobotEvent>())
    if (r.command == command && r.failure == FailureKind::kStopped) ++n;
  return n;
}

// What the dialogue manager does with a stopped command (the robot's reactive layer stopped
// it: an obstacle, the emergency stop): not a fault of the world, so no recovery protocol and
// no inference cycle; it performs the same command again, in a situation and in a plan alike.
TEST(StoppedCommands, AreRepeatedInASituationAndInAPlanWithoutAnInferenceCycle) {
  testing::SimRun clean("paper.json");
  clean.paper_report_and_order("soda");
  ASSERT_EQ(clean.dm.run(400), DmStatus::kWaitingForInput) << clean.dump();

  testing::SimRun run("paper.json");
  run.world.inject("move", FailureKind::kStopped, 1, "shelf1");  // the bring situation's own move
  run.world.inject("move", FailureKind::kStopped, 2, "shelf3");  // a step of the cycle's plan
  run.paper_report_and_order("soda");
  ASSERT_EQ(run.dm.run(400), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(count_stopped(run.sink, "move(shelf1)"), 1u) << run.dump();
  EXPECT_EQ(count_stopped(run.sink, "move(shelf3)"), 2u) << run.dump();
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), clean.sink.all<CycleEvent>().size()) << run.dump();
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
  // Nobody was told "let me try that way again": that is the navigation protocol's.
  EXPECT_EQ(run.world.said(), clean.world.said());
}

}  // namespace
}  // namespace situate
