// DdsRobot against situate-sim as a separate process, as the server runs it: the paper's
// plan's commands over DDS on loopback, start-time fault injection, and the lost robot when
// the process is killed (SIGKILL: no goodbye) or stopped (SIGTERM: a clean exit).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robot/dds/core/dds_robot.hpp"
#include "tests/dds/sim_process.hpp"
#include "tests/support/paths.hpp"

namespace situate::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kDomain = 72;  // the two-process DDS tests' own domain

// situate-sim on this file's domain (tests/dds/sim_process.hpp).
class SimProcess : public testing::SimProcess {
 public:
  explicit SimProcess(const std::string& partition, std::vector<std::string> extra = {})
      : testing::SimProcess(kDomain, partition, {std::move(extra), {}, {}}) {}
};

DdsRobotOptions options_for(const std::string& partition) {
  DdsRobotOptions o;
  o.domain = kDomain;
  o.partition = partition;
  return o;
}

std::string unique_partition(const std::string& test) {
  return "proc-" + test + "-" + std::to_string(::getpid());
}

TEST(SimProcess, ThePaperPlanRunsOverDds) {
  const std::string partition = unique_partition("plan");
  SimProcess sim(partition);
  ASSERT_GT(sim.pid(), 0);
  DdsRobot robot(options_for(partition));
  ASSERT_TRUE(robot.wait_for_robot(15s)) << to_string(robot.link());

  // The paper's first plan against the true world: the soup is on shelf1, the soda is not
  // on shelf2.
  EXPECT_TRUE(robot.move("shelf1").ok());
  EXPECT_TRUE(robot.search("soup").ok());
  auto g = robot.grasp("soup");
  ASSERT_TRUE(g.ok()) << g.detail;
  EXPECT_FALSE(g.arm.empty());
  EXPECT_TRUE(robot.move("shelf2").ok());
  EXPECT_TRUE(robot.release("soup").ok());
  auto soda = robot.search("soda");
  EXPECT_EQ(soda.failure, FailureKind::kNotFound);
  EXPECT_EQ(soda.seen, (std::vector<std::string>{"cereal", "soup"}));
  // Where the soda really is.
  EXPECT_TRUE(robot.move("shelf3").ok());
  EXPECT_TRUE(robot.grasp("soda").ok());
  EXPECT_TRUE(robot.move("customer").ok());
  EXPECT_TRUE(robot.release("soda").ok());
  EXPECT_TRUE(robot.face(Emotion::kHappy, 1.0).ok());
  EXPECT_TRUE(robot.say("here is your soda").ok());
  EXPECT_EQ(robot.link(), RobotLink::kAlive);
}

// situate-sim on another domain: the puddle's skills, perception's facts and the true facts
// over DDS between two processes.
TEST(SimProcess, ThePuddleDomainsSkillsRunOverDds) {
  const std::string partition = unique_partition("puddle");
  SimProcess sim(
      partition,
      {"--world", situate::testing::source_path("robot/sim/worlds/puddle.json"), "--domain",
       situate::testing::source_path("inference/domains/puddle/domain.json")});
  DdsRobot robot(options_for(partition));
  ASSERT_TRUE(robot.wait_for_robot(15s)) << to_string(robot.link());
  ASSERT_TRUE(robot.move("door").ok());
  const SearchResult seen = robot.search("");
  ASSERT_TRUE(seen.ok()) << seen.detail;
  ASSERT_EQ(seen.facts.size(), 1u);
  EXPECT_EQ(seen.facts[0].str(), "puddle(door)");
  ASSERT_TRUE(robot.move("kitchen").ok());
  const SkillResult inspect = robot.skill("inspect", {Term("pipe")});
  ASSERT_TRUE(inspect.ok()) << inspect.detail;
  ASSERT_EQ(inspect.observed.size(), 1u);
  EXPECT_EQ(inspect.observed[0].str(), "inspected(pipe)");
  EXPECT_EQ(robot.skill("sweep", {Term("kitchen")}).failure, FailureKind::kOther);
  // The true facts, as the simulator publishes them after every command.
  std::string facts;
  const auto until = Clock::now() + 5s;
  while (Clock::now() < until && facts.find("inspected(pipe)") == std::string::npos) {
    facts = robot.sim_truth_facts().value_or("");
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_NE(facts.find("\"inspected(pipe)\""), std::string::npos) << facts;
  EXPECT_NE(facts.find("\"leaking(pipe)\""), std::string::npos) << facts;
}

// What the robot reports of itself (DdsRobot::whereabouts): never a status from before this
// commander's last move or grasp (it could undo the command's effect in the beliefs), and a
// move or a grasp by another commander, which this one never saw commanded, once it is done.
TEST(SimProcess, WhereaboutsAreNeverStaleAndShowAnotherCommandersMoves) {
  const std::string partition = unique_partition("whereabouts");
  SimProcess sim(partition);
  DdsRobot robot(options_for(partition));
  DdsRobot other(options_for(partition));  // someone else on the same robot
  ASSERT_TRUE(robot.wait_for_robot(15s));
  ASSERT_TRUE(other.wait_for_robot(15s));
  // Each own command's effect: right after the result, either nothing yet or the new place.
  int current = 0;
  for (const std::string place : {"shelf1", "shelf2", "shelf1", "shelf3"}) {
    ASSERT_TRUE(robot.move(place).ok());
    for (int i = 0; i < 200; ++i) {
      const auto w = robot.whereabouts();
      if (!w) continue;
      ++current;
      ASSERT_EQ(w->at, place) << "a status from before move(" << place << ")";
    }
  }
  ASSERT_TRUE(robot.grasp("soda").ok());
  for (int i = 0; i < 200; ++i)
    if (const auto w = robot.whereabouts()) {
      ++current;
      ASSERT_EQ(w->holding.size(), 1u) << "a status from before grasp(soda)";
    }
  ::testing::Test::RecordProperty("current_reports", std::to_string(current));

  auto wait_until = [&](auto&& pred) {
    const auto until = Clock::now() + 10s;
    while (Clock::now() < until) {
      if (const auto w = robot.whereabouts(); w && pred(*w)) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  };
  ASSERT_TRUE(other.move("warehouse").ok());
  EXPECT_TRUE(wait_until([](const RobotWhereabouts& w) { return w.at == "warehouse"; }));
  ASSERT_TRUE(other.release("soda").ok());
  EXPECT_TRUE(wait_until([](const RobotWhereabouts& w) { return w.holding.empty(); }));
}

TEST(SimProcess, StartTimeFaultsFail) {
  const std::string partition = unique_partition("faults");
  SimProcess sim(partition, {"--fail", "grasp", "navigation", "camera:2"});
  DdsRobot robot(options_for(partition));
  ASSERT_TRUE(robot.wait_for_robot(15s));
  EXPECT_EQ(robot.move("shelf1").failure, FailureKind::kNavigationFailed);
  EXPECT_TRUE(robot.move("shelf1").ok());
  EXPECT_EQ(robot.search("soup").failure, FailureKind::kNothingSeen);
  EXPECT_EQ(robot.search("soup").failure, FailureKind::kNothingSeen);
  EXPECT_TRUE(robot.search("soup").ok());
  EXPECT_EQ(robot.grasp("soup").failure, FailureKind::kNotGrasped);
  EXPECT_TRUE(robot.grasp("soup").ok());
}

TEST(SimProcess, AKilledSimIsLostWithinTheBound) {
  const std::string partition = unique_partition("killed");
  auto sim = std::make_unique<SimProcess>(partition);
  DdsRobot robot(options_for(partition));
  ASSERT_TRUE(robot.wait_for_robot(15s));
  ASSERT_TRUE(robot.move("shelf1").ok());

  sim->stop(SIGKILL);
  const auto killed = Clock::now();
  // A command issued right after the kill: a failure within the bound, never a hang.
  auto r = robot.grasp("soup");
  const auto failed_after = Clock::now() - killed;
  EXPECT_EQ(r.failure, FailureKind::kRobotLost);
  EXPECT_EQ(r.detail.rfind("robot lost", 0), 0u) << r.detail;
  EXPECT_EQ(robot.link(), RobotLink::kLost);
  // The stated bound is lost_after + poll = 1.05 s after the robot fell silent; the test holds
  // the command to three times that, which rules out a hang on however loaded a machine, and
  // records the figure itself (failed_after_ms in the test's XML output).
  EXPECT_LE(failed_after, 3 * (robot.options().lost_after + robot.options().poll))
      << std::chrono::duration_cast<std::chrono::milliseconds>(failed_after).count() << " ms";
  ::testing::Test::RecordProperty(
      "failed_after_ms",
      std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(failed_after).count()));

  // A restarted simulator is found again, and commands work: the task can resume.
  sim = std::make_unique<SimProcess>(partition);
  ASSERT_TRUE(robot.wait_for_robot(15s));
  EXPECT_TRUE(robot.move("shelf2").ok());
}

// A fleet in one world (situate-sim --name NAME --shared-truth FILE): two robots, each its own
// process and partition, share the paper's one soda; the one that takes it keeps it through a
// kill -9 and finds it in its arm when restarted under its name.
TEST(SimProcess, TwoRobotsShareOneWorldAndAKilledOneKeepsWhatItHeld) {
  const std::string pa = unique_partition("fleet-a"), pb = unique_partition("fleet-b");
  const std::string truth = ::testing::TempDir() + "/" + pa + ".truth.json";
  std::remove(truth.c_str());
  auto fleet = [&](const std::string& name, const std::string& partition) {
    return std::make_unique<SimProcess>(
        partition, std::vector<std::string>{"--name", name, "--shared-truth", truth});
  };
  auto sim_a = fleet("a", pa);
  auto sim_b = fleet("b", pb);
  DdsRobot a(options_for(pa)), b(options_for(pb));
  ASSERT_TRUE(a.wait_for_robot(15s));
  ASSERT_TRUE(b.wait_for_robot(15s));
  ASSERT_TRUE(a.move("shelf3").ok());
  ASSERT_TRUE(b.move("shelf3").ok());
  ASSERT_TRUE(a.grasp("soda").ok());
  EXPECT_EQ(b.search("soda").failure, FailureKind::kNotFound);
  EXPECT_EQ(b.grasp("soda").failure, FailureKind::kNotGrasped);

  sim_a->stop(SIGKILL);
  sim_a = fleet("a", pa);
  DdsRobot a_again(options_for(pa));
  ASSERT_TRUE(a_again.wait_for_robot(15s));
  std::optional<RobotWhereabouts> w;
  for (const auto until = Clock::now() + 10s; Clock::now() < until && !w;
       std::this_thread::sleep_for(5ms))
    w = a_again.whereabouts();
  ASSERT_TRUE(w);
  EXPECT_EQ(w->at, "shelf3");
  ASSERT_EQ(w->holding.size(), 1u);
  EXPECT_EQ(w->holding.begin()->second, "soda");
  EXPECT_EQ(b.grasp("soda").failure, FailureKind::kNotGrasped);  // still in a's arm
  std::remove(truth.c_str());
  std::remove((truth + ".lock").c_str());
}

TEST(SimProcess, ACleanlyStoppedSimIsLostAtOnce) {
  const std::string partition = unique_partition("stopped");
  SimProcess sim(partition);
  DdsRobot robot(options_for(partition));
  ASSERT_TRUE(robot.wait_for_robot(15s));
  const int status = sim.stop(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const auto stopped = Clock::now();
  while (robot.link() == RobotLink::kAlive && Clock::now() - stopped < 5s)
    std::this_thread::sleep_for(5ms);
  EXPECT_EQ(robot.link(), RobotLink::kLost);
  const auto noticed = Clock::now() - stopped;
  ::testing::Test::RecordProperty(
      "noticed_ms",
      std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(noticed).count()));
  // A participant that leaves is noticed at once (well inside lost_after + poll); held to three
  // times that bound, so that only a link never noticed lost fails here on a loaded machine.
  EXPECT_LE(noticed, 3 * (robot.options().lost_after + robot.options().poll));
  auto r = robot.move("shelf1");
  EXPECT_EQ(r.detail.rfind("robot lost", 0), 0u) << r.detail;
}

// The reactive systems in situate-sim as its own process: an obstacle given at start (until
// cleared), moves that take their travel time, and the emergency stop from the commander
// stopping a move under way.
TEST(SimProcess, AnObstacleAtStartAndTheEmergencyStopActInTheProcess) {
  const std::string partition = unique_partition("reactive");
  // Moves that would take an hour: only a reactive system ends them within the test.
  SimProcess sim(partition, {"--time-scale", "1200", "--obstacle", "shelf1"});
  DdsRobotOptions o = options_for(partition);
  o.stopped_hold = 100ms;
  o.move_timeout = 20s;  // a move the stop failed to end fails the test in 20 s, not 2 minutes
  DdsRobot robot(o);
  ASSERT_TRUE(robot.wait_for_robot(15s));
  const auto blocked = robot.move("shelf1");
  EXPECT_EQ(blocked.failure, FailureKind::kStopped) << blocked.detail;
  EXPECT_NE(blocked.detail.find("obstacle"), std::string::npos) << blocked.detail;
  RobotResult stopped;
  auto move = std::thread([&] { stopped = robot.move("shelf3"); });  // another way is free
  const auto until = Clock::now() + 10s;
  while (Clock::now() < until) {
    const auto st = robot.status();
    if (st && st->state == "busy") break;
    std::this_thread::sleep_for(5ms);
  }
  const auto under_way = robot.status();
  EXPECT_TRUE(under_way && under_way->destination == "shelf3");
  EXPECT_TRUE(robot.emergency_stop(true, "test"));  // (no ASSERT before the join)
  move.join();
  EXPECT_EQ(stopped.failure, FailureKind::kStopped) << stopped.detail;
  EXPECT_EQ(robot.status().value_or(RobotStatusView{}).at, "customer");
  EXPECT_EQ(robot.grasp("soda").failure, FailureKind::kStopped);
  ASSERT_TRUE(robot.emergency_stop(false, "test"));
  const auto r = robot.move("customer");  // where it is: at once
  EXPECT_TRUE(r.ok()) << r.detail;
}

// The status' `state` is exactly "idle" or "busy" on the wire. It was once written from a
// temporary std::string that was gone before the sample was (ASan: stack-use-after-scope), so
// the bytes sent were whatever that stack slot held by then.
TEST(SimProcess, TheStatusSaysIdleOrBusyExactly) {
  const std::string partition = unique_partition("state");
  SimProcess sim(partition, {"--time-scale", "1200"});  // a move takes long enough to be seen
  DdsRobotOptions o = options_for(partition);
  o.stopped_hold = 100ms;
  o.move_timeout = 20s;
  DdsRobot robot(o);
  ASSERT_TRUE(robot.wait_for_robot(15s));
  auto status_until = [&](auto done) {
    const auto until = Clock::now() + 10s;
    std::optional<RobotStatusView> st;
    while (Clock::now() < until && !((st = robot.status()) && done(*st)))
      std::this_thread::sleep_for(5ms);
    return st;
  };
  const auto first = status_until([](const RobotStatusView&) { return true; });
  ASSERT_TRUE(first);
  EXPECT_EQ(first->state, "idle");
  RobotResult stopped;
  auto move = std::thread([&] { stopped = robot.move("shelf3"); });
  const auto busy =
      status_until([](const RobotStatusView& s) { return s.destination == "shelf3"; });
  const bool under_way = busy && busy->destination == "shelf3";
  if (under_way) {
    EXPECT_EQ(busy->state, "busy");
  }
  EXPECT_TRUE(robot.emergency_stop(true, "test"));  // (no ASSERT before the join)
  move.join();
  EXPECT_TRUE(under_way);
  EXPECT_EQ(stopped.failure, FailureKind::kStopped) << stopped.detail;
  ASSERT_TRUE(robot.emergency_stop(false, "test"));
  EXPECT_TRUE(robot.move("customer").ok());  // where it is: at once, and a status after it
  const auto idle = status_until(
      [](const RobotStatusView& s) { return s.destination.empty() && s.state != "stopping"; });
  ASSERT_TRUE(idle);
  EXPECT_EQ(idle->state, "idle");
  EXPECT_EQ(idle->at, "customer");
}

TEST(SimProcess, BadReactiveFlagsAreRefusedClearly) {
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--time-scale", "-1"},
        std::vector<std::string>{"--time-scale", "fast"},
        std::vector<std::string>{"--obstacle", "nowhere"},
        std::vector<std::string>{"--obstacle", "shelf1:soon"}}) {
    SimProcess sim(unique_partition("bad"), bad);
    const int status = sim.wait_exit(std::chrono::seconds(10));
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2)
        << bad[0] << " " << bad[1] << ": " << status;
  }
}

}  // namespace
}  // namespace situate::dds
