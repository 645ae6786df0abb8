// The autonomous reactive systems over DDS (robot/coordinator.hpp behind SimNode): moves that
// take the domain's travel time, the emergency stop on situate/safety stopping one at once and
// refusing motion until released (also for a robot that starts after it was engaged), an
// obstacle injected through situate/sim/control, all reported as OUTCOME_STOPPED and in the
// robot's status; and speech in that carries only a transcription, interpreted by DdsRobot.
// In process, on a domain id of their own.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <future>
#include <thread>

#include "robot/dds/core/dds_robot.hpp"
#include "robot/dds/core/wire.hpp"
#include "robot/sim/sim_node.hpp"
#include "tests/robot/run_support.hpp"

namespace situate::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kDomain = 76;  // these tests' own domain

std::string unique_partition() {
  return std::string("reactive-") +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" +
         std::to_string(::getpid());
}

DdsRobotOptions options_for(const std::string& partition) {
  DdsRobotOptions o;
  o.domain = kDomain;
  o.partition = partition;
  o.stopped_hold = 100ms;  // refusals come back quickly; the hold itself has its own test
  o.move_timeout = 20s;    // a long move a stop failed to end fails the test in 20 s
  return o;
}

// Polls the robot's status until `pred` holds (bounded); the last status seen.
template <class Pred>
std::optional<RobotStatusView> status_until(const DdsRobot& robot, Pred pred,
                                            std::chrono::milliseconds bound = 5s) {
  const auto until = Clock::now() + bound;
  std::optional<RobotStatusView> s;
  while (Clock::now() < until) {
    s = robot.status();
    if (s && pred(*s)) return s;
    std::this_thread::sleep_for(5ms);
  }
  return s;
}

// What a simulator's operator (or a test) writes: run-time controls and heard words.
struct Operator {
  Participant participant{static_cast<dds_domainid_t>(kDomain)};
  Publisher pub;
  Topic<situate_wire_SimControl> control_topic{participant, topic::kSimControl, command_qos()};
  Writer<situate_wire_SimControl> control{pub, control_topic, command_qos()};
  Topic<situate_wire_SpeechIn> speech_topic{participant, topic::kSpeechIn, speech_in_qos()};
  Writer<situate_wire_SpeechIn> speech{pub, speech_topic, speech_in_qos()};
  explicit Operator(const std::string& partition) : pub(participant, partition_qos(partition)) {}

  bool wait_matched() const {
    const auto until = Clock::now() + 10s;
    while (Clock::now() < until) {
      if (control.matched() > 0 && speech.matched() > 0) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  void send(const std::string& verb, const std::string& arg, const std::string& arg2,
            std::int32_t times) {
    const std::string none;
    situate_wire_SimControl c{wire_str(verb), wire_str(arg), wire_str(arg2), wire_str(none), times};
    control.write(c);
  }
  void heard(std::uint64_t id, const std::string& transcript) {
    const std::string none;
    situate_wire_SpeechIn s{id, wire_str(transcript), wire_str(none), wire_str(none), 0.9};
    speech.write(s);
  }
};

// A robot whose moves take travel time x `scale` seconds: at 1, customer -> shelf3 is 3 m, 3 s.
struct Reactive : ::testing::Test {
  Domain domain = testing::shipped_domain("supermarket");
  sim::SimWorld world{domain, testing::shipped_world("paper.json", domain)};
  std::string partition = unique_partition();
  double scale = 1.0;
  std::unique_ptr<sim::SimNode> node_;
  DdsRobot robot{options_for(partition)};

  void SetUp() override {
    node_ = std::make_unique<sim::SimNode>(world, domain, kDomain, partition,
                                           sim::SimNodeOptions{scale});
    node_->start();
    ASSERT_TRUE(robot.wait_for_robot(10s)) << to_string(robot.link());
  }
  void TearDown() override { node_.reset(); }  // before the world it serves
  sim::SimNode& node() { return *node_; }
  std::string at() {
    auto lock = node().lock_world();
    return world.robot_at();
  }
};

// Moves that would take an hour: only a reactive system ends them within a test.
struct ReactiveLongMoves : Reactive {
  ReactiveLongMoves() { scale = 1200.0; }
};

// Not before its travel time (the lower bound is the simulator's own wait, so it cannot be
// flaky); the upper bound is the robot's move timeout.
TEST_F(Reactive, AMoveArrivesAfterItsTravelTime) {
  const double travel_s =
      domain.travel("customer", "shelf2") * domain.planning.time_per_distance * scale;  // 2 s
  ASSERT_GT(travel_s, 1.0);
  const auto t0 = Clock::now();
  auto move = std::async(std::launch::async, [&] { return robot.move("shelf2"); });
  const auto busy = status_until(robot, [](const RobotStatusView& s) { return s.state == "busy"; });
  ASSERT_TRUE(busy && busy->state == "busy");
  EXPECT_EQ(busy->destination, "shelf2");
  EXPECT_EQ(busy->at, "customer");  // until it arrives
  EXPECT_NE(busy->busy_command_id, 0u);
  const RobotResult r = move.get();
  const auto took = Clock::now() - t0;
  EXPECT_TRUE(r.ok()) << r.detail;
  EXPECT_GE(std::chrono::duration<double>(took).count(), travel_s)
      << "arrived before its travel time";
  EXPECT_EQ(at(), "shelf2");
  const auto idle = status_until(
      robot, [](const RobotStatusView& s) { return s.state == "idle" && s.at == "shelf2"; });
  ASSERT_TRUE(idle && idle->at == "shelf2");
  EXPECT_EQ(idle->destination, "");
  EXPECT_EQ(idle->busy_command_id, 0u);
  ::testing::Test::RecordProperty(
      "move_2m_ms",
      std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(took).count()));
}

TEST_F(ReactiveLongMoves, TheEmergencyStopStopsAMoveAtOnceAndRefusesMotionUntilReleased) {
  auto move = std::async(std::launch::async, [&] { return robot.move("shelf3"); });  // an hour
  const auto busy = status_until(robot, [](const RobotStatusView& s) { return s.state == "busy"; });
  ASSERT_TRUE(busy && busy->state == "busy");
  // Under way: the face and speech are answered, the heartbeat keeps the link alive.
  EXPECT_TRUE(robot.face(Emotion::kHappy, 0.5).ok());
  EXPECT_TRUE(robot.say("on my way").ok());
  EXPECT_EQ(robot.link(), RobotLink::kAlive);
  EXPECT_EQ(at(), "customer");
  EXPECT_EQ(move.wait_for(0s), std::future_status::timeout);

  const auto engaged = Clock::now();
  ASSERT_TRUE(robot.emergency_stop(true, "test"));
  const RobotResult r = move.get();
  const auto stopped_after = Clock::now() - engaged;
  EXPECT_EQ(r.failure, FailureKind::kStopped) << r.detail;
  EXPECT_THAT(r.detail, ::testing::HasSubstr("emergency stop"));
  EXPECT_THAT(r.detail, ::testing::HasSubstr("the robot is at customer"));
  // The robot stayed where it came from, in the world's truth and in its status.
  EXPECT_EQ(at(), "customer");
  const auto st =
      status_until(robot, [](const RobotStatusView& s) { return s.reactive == "emergency_stop"; });
  ASSERT_TRUE(st);
  EXPECT_EQ(st->reactive, "emergency_stop");
  EXPECT_THAT(st->reactive_detail, ::testing::HasSubstr("by test"));
  EXPECT_EQ(st->at, "customer");
  EXPECT_EQ(st->state, "idle");
  EXPECT_EQ(robot.reactive(), "emergency_stop");
  ::testing::Test::RecordProperty(
      "stopped_after_ms",
      std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(stopped_after).count()));

  // Engaged: every motion and manipulation refused; perception, face and speech go on.
  EXPECT_EQ(robot.move("shelf1").failure, FailureKind::kStopped);
  EXPECT_EQ(robot.grasp("soda").failure, FailureKind::kStopped);
  EXPECT_EQ(robot.release("soda").failure, FailureKind::kStopped);
  EXPECT_NE(robot.search("").failure, FailureKind::kStopped);
  EXPECT_TRUE(robot.say("I am stopped").ok());
  EXPECT_EQ(at(), "customer");

  // Released: commands work again (a move here to where the robot is arrives at once).
  ASSERT_TRUE(robot.emergency_stop(false, "test"));
  ASSERT_EQ(
      status_until(robot, [](const RobotStatusView& s) { return s.reactive.empty(); })->reactive,
      "");
  const RobotResult again = robot.move("customer");
  EXPECT_TRUE(again.ok()) << again.detail;
  const RobotResult grasp = robot.grasp("soda");  // nothing here to take: the world says so
  EXPECT_EQ(grasp.failure, FailureKind::kNotGrasped) << grasp.detail;
  {
    auto lock = node().lock_world();
    EXPECT_EQ(world.log(), (std::vector<std::string>{"move(shelf3)", "search()", "move(customer)",
                                                     "grasp(soda)"}));
  }
}

TEST_F(Reactive, AStoppedResultIsHeldWhileTheStopLastsSoARepeaterDoesNotSpin) {
  DdsRobotOptions o = options_for(partition);
  o.stopped_hold = 300ms;
  DdsRobot held(o);
  ASSERT_TRUE(held.wait_for_robot(10s));
  ASSERT_TRUE(held.emergency_stop(true));
  ASSERT_TRUE(
      status_until(held, [](const RobotStatusView& s) { return s.reactive == "emergency_stop"; }));
  // A dialogue manager repeating the stopped command at once: a few repeats, not thousands.
  int repeats = 0;
  const auto t0 = Clock::now();
  while (Clock::now() - t0 < 1s) {
    EXPECT_EQ(held.move("shelf1").failure, FailureKind::kStopped);
    ++repeats;
  }
  EXPECT_LE(repeats, 5);
  ::testing::Test::RecordProperty("repeats_in_1s", std::to_string(repeats));
  ASSERT_TRUE(held.emergency_stop(false));
}

TEST_F(Reactive, AnObstacleStopsTheMoveOnItsWayAndIsReportedInTheStatus) {
  Operator op(partition);
  ASSERT_TRUE(op.wait_matched());
  // An obstacle on the way to shelf3 until cleared.
  op.send("obstacle", "shelf3", "", 0);
  auto st = status_until(robot, [](const RobotStatusView& s) { return s.reactive == "obstacle"; });
  ASSERT_TRUE(st && st->reactive == "obstacle");
  EXPECT_THAT(st->reactive_detail, ::testing::HasSubstr("shelf3"));
  const RobotResult blocked = robot.move("shelf3");
  EXPECT_EQ(blocked.failure, FailureKind::kStopped);
  EXPECT_THAT(blocked.detail, ::testing::HasSubstr("obstacle"));
  EXPECT_EQ(at(), "customer");
  // Other ways are free.
  ASSERT_TRUE(robot.move("shelf1").ok());
  op.send("obstacle", "", "clear", 0);
  ASSERT_TRUE(status_until(robot, [](const RobotStatusView& s) {
                return s.reactive.empty();
              })->reactive.empty());

  // The obstacle clears by itself after its time, and the way is free again.
  op.send("obstacle", "shelf2", "", 1000);
  ASSERT_TRUE(
      status_until(robot, [](const RobotStatusView& s) { return s.reactive == "obstacle"; }));
  ASSERT_TRUE(status_until(robot, [](const RobotStatusView& s) {
                return s.reactive.empty();
              })->reactive.empty());
  const RobotResult after = robot.move("shelf2");
  EXPECT_TRUE(after.ok()) << after.detail;
  EXPECT_EQ(at(), "shelf2");
}

// An obstacle that appears on the way of a move under way stops it: the robot stays where it
// came from.
TEST_F(ReactiveLongMoves, AnObstacleOnTheWayOfAMoveUnderWayStopsIt) {
  Operator op(partition);
  ASSERT_TRUE(op.wait_matched());
  auto move = std::async(std::launch::async, [&] { return robot.move("shelf3"); });
  ASSERT_TRUE(status_until(robot, [](const RobotStatusView& s) {
                return s.state == "busy";
              })->state == "busy");
  op.send("obstacle", "", "", 0);
  const RobotResult r = move.get();
  EXPECT_EQ(r.failure, FailureKind::kStopped) << r.detail;
  EXPECT_THAT(r.detail, ::testing::HasSubstr("obstacle"));
  EXPECT_THAT(r.detail, ::testing::HasSubstr("the robot is at customer"));
  EXPECT_EQ(at(), "customer");
  const auto st = status_until(robot, [](const RobotStatusView& s) {
    return s.reactive == "obstacle" && s.state == "idle";
  });
  ASSERT_TRUE(st);
  EXPECT_EQ(st->reactive, "obstacle");
  EXPECT_EQ(st->at, "customer");
  EXPECT_EQ(robot.move("shelf1").failure, FailureKind::kStopped);
}

TEST_F(Reactive, BadObstacleControlsAreRefusedWithoutHarm) {
  Operator op(partition);
  ASSERT_TRUE(op.wait_matched());
  op.send("obstacle", "nowhere", "", 0);
  op.send("obstacle", "", "maybe", 0);
  ASSERT_TRUE(robot.move("shelf1").ok());  // served after the controls: none took effect
  EXPECT_EQ(robot.reactive(), "");
}

// A robot that heard words but did not understand them: DdsRobot interprets the
// transcription in the domain's words, or asks back, never guesses.
TEST_F(Reactive, ATranscriptionAloneIsInterpretedOrAskedAbout) {
  DdsRobotOptions o = options_for(partition);
  o.vocabulary = &domain;
  DdsRobot listening(o);
  ASSERT_TRUE(listening.wait_for_robot(10s));
  Operator op(partition);
  ASSERT_TRUE(op.wait_matched());
  op.heard(1, "bring me a soda please");
  op.heard(2, "I left soup and beer on the drinks shelf");
  std::vector<std::string> got;
  const auto until = Clock::now() + 5s;
  while (got.size() < 3 && Clock::now() < until) {
    if (auto h = listening.listen(); h.heard)
      got.push_back(h.event.content.str());
    else
      std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(got, (std::vector<std::string>{"request(soda)", "report(soup,shelf1)",
                                           "report(beer,shelf1)"}));

  op.heard(3, "bring me a flurble");
  const auto asked_until = Clock::now() + 5s;
  std::vector<std::string> said;
  while (Clock::now() < asked_until) {
    EXPECT_FALSE(listening.listen().heard) << "an unknown word is never guessed at";
    {
      auto lock = node().lock_world();
      said = world.said();
    }
    if (!said.empty()) break;
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(said.size(), 1u);
  EXPECT_THAT(said[0], ::testing::HasSubstr("flurble"));
  // Without a vocabulary the words come in as they were heard.
  op.heard(4, "bring me a soda");
  ListenResult plain;
  const auto plain_until = Clock::now() + 5s;
  while (!(plain = robot.listen()).heard && Clock::now() < plain_until)
    std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(plain.heard);
  EXPECT_EQ(plain.event.content.functor, "utterance");
}

// Transient-local safety: a stop engaged before the robot starts reaches it when it comes up.
TEST(ReactiveLateRobot, ComesUpStoppedWhenTheStopWasEngagedBefore) {
  const Domain domain = testing::shipped_domain("supermarket");
  sim::SimWorld world{domain, testing::shipped_world("paper.json", domain)};
  const std::string partition = unique_partition();
  DdsRobot robot(options_for(partition));
  ASSERT_TRUE(robot.emergency_stop(true, "operator"));
  sim::SimNode node(world, domain, kDomain, partition, sim::SimNodeOptions{0.0});
  node.start();
  ASSERT_TRUE(robot.wait_for_robot(10s));
  const auto st =
      status_until(robot, [](const RobotStatusView& s) { return s.reactive == "emergency_stop"; });
  ASSERT_TRUE(st);
  EXPECT_EQ(st->reactive, "emergency_stop");
  EXPECT_EQ(robot.move("shelf1").failure, FailureKind::kStopped);
  ASSERT_TRUE(robot.emergency_stop(false, "operator"));
  ASSERT_TRUE(status_until(robot, [](const RobotStatusView& s) {
                return s.reactive.empty();
              })->reactive.empty());
  EXPECT_TRUE(robot.move("shelf1").ok());
  auto lock = node.lock_world();
  EXPECT_EQ(world.robot_at(), "shelf1");
}

}  // namespace
}  // namespace situate::dds
