// The puddle at the door (the paper's introduction) run live against the simulated world: the
// robot walks home, sees the puddle, and the daily-life inference cycle finds the cause and
// what to do; the domain's own skills (inspect, plug, sweep, ...) change the simulated world,
// which ends dry. Nothing of it is written in code: the domain, task and world are data.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

bool has(const std::vector<Term>& facts, const std::string& fact) {
  return std::find(facts.begin(), facts.end(), *parse_term(fact)) != facts.end();
}

TEST(PuddleRun, ADryDayMeansABrokenPipeFixedThenTheWaterSwept) {
  testing::DomainRun run("puddle", "inference/domains/puddle/task.json", "puddle.json");
  ASSERT_EQ(run.dm.run(200), DmStatus::kWaitingForInput) << run.dm.error();
  EXPECT_EQ(run.dm.where().situation, "rest");

  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(cycles[0].situation, "look");
  EXPECT_EQ(testing::actions(cycles[0].result.diagnosis),
            (std::vector<std::string>{"break(pipe)"}));
  EXPECT_EQ(testing::goals(cycles[0].result.decision), (std::vector<std::string>{"fix(pipe)"}));

  // The robot's own log: it went to the kitchen and did the domain's skills there.
  const auto& log = run.world.log();
  for (const char* step : {"move(kitchen)", "inspect(pipe)", "find(leak)", "close(faucet)",
                           "plug(hole)", "open(faucet)", "grasp(broom)", "sweep(door)"})
    EXPECT_NE(std::find(log.begin(), log.end(), step), log.end()) << step;

  // The true world at the end.
  const auto& truth = run.world.facts();
  EXPECT_FALSE(has(truth, "puddle(door)"));
  EXPECT_TRUE(has(truth, "dry(door)"));
  EXPECT_FALSE(has(truth, "leaking(pipe)"));
  EXPECT_TRUE(has(truth, "plugged(hole)"));
  EXPECT_FALSE(has(truth, "stored(broom,closet)"));  // the robot holds the broom
  EXPECT_EQ(run.world.holding().size(), 1u);
  EXPECT_EQ(run.world.robot_at(), "door");

  // What the robot knows follows: the broom is no longer stored, the door is dry.
  const WorldState& st = run.dm.state();
  EXPECT_TRUE(has(st.retracted, "stored(broom,closet)"));
  EXPECT_TRUE(has(st.facts, "dry(door)"));
  EXPECT_FALSE(has(st.facts, "puddle(door)"));
  EXPECT_EQ(testing::emotions(run.sink).back(), "happy");
}

TEST(PuddleRun, ARainyDayMeansSweepingOnly) {
  testing::DomainRun run("puddle", "inference/domains/puddle/task.json", "puddle-rain.json");
  ASSERT_EQ(run.dm.run(200), DmStatus::kWaitingForInput) << run.dm.error();
  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(testing::actions(cycles[0].result.diagnosis), (std::vector<std::string>{"rain"}));
  EXPECT_EQ(testing::goals(cycles[0].result.decision), (std::vector<std::string>{"clean(door)"}));
  const auto& log = run.world.log();
  EXPECT_EQ(std::find(log.begin(), log.end(), "inspect(pipe)"), log.end());
  EXPECT_TRUE(has(run.world.facts(), "dry(door)"));
  EXPECT_EQ(run.dm.where().situation, "rest");
}

// The world refuses to sweep while the pipe still leaks: a domain skill whose preconditions do
// not hold in the true world fails, and the dialogue manager sees failed(other).
TEST(PuddleRun, ASkillWhosePreconditionsDoNotHoldFails) {
  const Domain d = testing::shipped_domain("puddle");
  sim::SimWorld world(d, testing::shipped_world("puddle.json", d));
  ASSERT_TRUE(world.move("closet").ok());
  ASSERT_TRUE(world.grasp("broom").ok());
  ASSERT_TRUE(world.move("door").ok());
  const SkillResult r = world.skill("sweep", {Term("door")});
  EXPECT_EQ(r.failure, FailureKind::kOther);
  EXPECT_NE(r.detail.find("preconditions"), std::string::npos) << r.detail;
  EXPECT_EQ(world.skill("fly", {}).failure, FailureKind::kOther);
}

}  // namespace
}  // namespace situate

namespace situate {
namespace {

std::string dump(const testing::DomainRun& run) {
  std::string out;
  for (const auto& e : run.sink.events()) {
    if (auto* s = std::get_if<SituationEvent>(&e))
      out += "situation " + s->task + "/" + s->situation + ": " + s->reason + "\n";
    if (auto* c = std::get_if<CycleEvent>(&e))
      out += "cycle " + std::to_string(c->number) + ": " + c->trigger + "\n";
    if (auto* r = std::get_if<RobotEvent>(&e))
      out += "  robot " + r->command + " " + to_string(r->failure) + "\n";
  }
  return out;
}

// A locked door on the way to the kitchen, a failure kind the puddle domain declares: the
// task's protocol for it is a dialogue model (ask_to_open) that asks, then tries again.
TEST(PuddleRun, ALockedDoorRunsItsDialogueModel) {
  testing::DomainRun run("puddle", "inference/domains/puddle/task.json", "puddle.json");
  run.world.inject("move", FailureKind("door_locked"), 1, "kitchen");
  ASSERT_EQ(run.dm.run(200), DmStatus::kWaitingForInput) << run.dm.error();
  EXPECT_EQ(run.dm.where().situation, "rest");
  EXPECT_NE(std::find(run.world.said().begin(), run.world.said().end(),
                      "The door is locked. Please open it."),
            run.world.said().end());
  std::vector<std::string> path = testing::situations(run.sink);
  EXPECT_NE(std::find(path.begin(), path.end(), "ask_to_open/ask"), path.end());
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), 1u) << dump(run);  // the protocol, not another cycle
}

}  // namespace
}  // namespace situate
