// Runs where things go wrong: the item is nowhere (cycles end, fear, a help request, and
// either answer ends the task cleanly); injected grasp and move failures pick their recovery
// protocol; seeded outcomes never loop past a step budget. Also restocking with both arms.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>

#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

using testing::SimRun;

constexpr std::size_t kBudget = 400;  // steps; the paper's run takes about 40

sim::WorldSpec paper_world() {
  return testing::shipped_world("paper.json", testing::shipped_domain("supermarket"));
}

sim::WorldSpec soda_nowhere() {
  sim::WorldSpec w = paper_world();
  std::erase(w.contents["shelf3"], "soda");
  return w;
}

std::size_t count_robot(const RecordingSink& sink, const std::string& command,
                        const FailureKind& k) {
  std::size_t n = 0;
  for (const auto& r : sink.all<RobotEvent>())
    if (r.command == command && r.failure == k) ++n;
  return n;
}

// Runs until help is asked; checks the fear and the request.
HelpRequest expect_help(SimRun& run) {
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForHelp) << run.dump();
  const auto help = run.dm.pending_help();
  EXPECT_TRUE(help.has_value()) << run.dump();
  const auto emotions = testing::emotions(run.sink);
  EXPECT_FALSE(emotions.empty());
  if (!emotions.empty()) {
    EXPECT_EQ(emotions.back(), "fear") << run.dump();
  }
  EXPECT_EQ(run.dm.where().mode, "help");
  return help.value_or(HelpRequest{});
}

// With a task that does not expect lost(Item), an item the cycles find nowhere calls for help.
TaskStructure asks_for_help() {
  return testing::shipped_task_without("lost(Item)");
}

TEST(ItemNowhere, CyclesEndInFearAndAHelpRequest) {
  SimRun run(soda_nowhere(), asks_for_help());
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  EXPECT_EQ(help.question.str(), "where(soda)");
  EXPECT_EQ(help.situation, "look");
  EXPECT_THAT(help.reason, ::testing::HasSubstr("no hypothesis left"));
  // Three cycles: shelf1, shelf2, then shelf3 seen without soda and nowhere left for it.
  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 3u) << run.dump();
  EXPECT_EQ(cycles[2].result.diagnosis.best.lost, (std::vector<std::string>{"soda"}));
  const auto hs = run.sink.all<HelpEvent>();
  ASSERT_EQ(hs.size(), 1u);
  EXPECT_FALSE(hs[0].answered);
  // Stepping while waiting for help does nothing.
  const std::size_t steps = run.dm.steps();
  EXPECT_EQ(run.dm.run(10), DmStatus::kWaitingForHelp);
  EXPECT_EQ(run.dm.steps(), steps);
}

TEST(ItemNowhere, GiveUpEndsTheOrderCleanly) {
  SimRun run(soda_nowhere(), asks_for_help());
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  EXPECT_FALSE(run.dm.answer_help(help.id + 1, Term("give_up")).ok());  // not the pending one
  ASSERT_TRUE(run.dm.answer_help(help.id, Term("give_up")).ok());
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(run.dm.where().situation, "wait");
  const auto orders = run.sink.all<OrderEvent>();
  ASSERT_FALSE(orders.empty());
  EXPECT_EQ(orders.back().status, "failed");
  EXPECT_TRUE(run.dm.state().requests.empty());
  EXPECT_TRUE(run.sink.all<HelpEvent>().back().answered);
  // The robot can go on serving: shut it down.
  run.world.hear(Term("shutdown"));
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kFinished) << run.dump();
}

TEST(ItemNowhere, AFactAnswerIsFoldedIntoTheBeliefsAndTheTaskCompletes) {
  SimRun run(soda_nowhere(), asks_for_help());
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  run.world.put("soda", "shelf3");  // the human assistant brings one
  ASSERT_TRUE(run.dm.answer_help(help.id, parse_term("at(soda,shelf3)").value()).ok());
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
  EXPECT_EQ(run.sink.all<OrderEvent>().back().status, "delivered");
  EXPECT_EQ(testing::emotions(run.sink).back(), "happy");
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), 3u);  // no further cycle was needed
}

// The shipped task expects lost(Item) where it serves: the order ends with the reason, no help
// is asked, and the robot serves the next customer.
TEST(ItemNowhere, TheShippedTaskEndsTheOrderAndServesTheNext) {
  SimRun run(soda_nowhere());
  run.paper_report_and_order("soda");
  run.world.hear(Term("request", {Term("beer")}), "order-2");
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_TRUE(run.sink.all<HelpEvent>().empty()) << run.dump();
  std::vector<OrderEvent> ended;
  for (const auto& o : run.sink.all<OrderEvent>())
    if (o.status == "failed" || o.status == "delivered") ended.push_back(o);
  ASSERT_EQ(ended.size(), 2u) << run.dump();
  EXPECT_EQ(ended[0].order_id.str(), "order-1");
  EXPECT_EQ(ended[0].status, "failed");
  EXPECT_THAT(ended[0].reason, ::testing::HasSubstr("soda is nowhere it could be"));
  EXPECT_EQ(ended[1].order_id.str(), "order-2");
  EXPECT_EQ(ended[1].status, "delivered");
  EXPECT_THAT(run.world.said(), ::testing::Contains("Sorry, we are out of soda."));
  EXPECT_TRUE(run.dm.state().requests.empty());
  EXPECT_EQ(run.dm.where().cycle, 0) << "the loss of ground is over";
}

// An item handed over at the customer point has left the store: a second order for the only
// soda finds it believed nowhere and ends at once; the robot never fetches from the customer.
TEST(HandOver, WhatACustomerTookIsNeverFetchedAgain) {
  SimRun run("paper.json");
  run.paper_report_and_order("soda");
  ASSERT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  const std::size_t commands = run.world.log().size();
  run.world.hear(Term("request", {Term("soda")}), "order-2");
  ASSERT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  const auto orders = run.sink.all<OrderEvent>();
  ASSERT_FALSE(orders.empty());
  EXPECT_EQ(orders.back().order_id.str(), "order-2");
  EXPECT_EQ(orders.back().status, "failed");
  const std::vector<std::string> after(
      run.world.log().begin() + static_cast<std::ptrdiff_t>(commands), run.world.log().end());
  EXPECT_THAT(after, ::testing::Not(::testing::Contains(::testing::StartsWith("search"))))
      << run.dump();
  EXPECT_THAT(after, ::testing::Not(::testing::Contains(::testing::StartsWith("grasp"))))
      << run.dump();
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}));
  EXPECT_EQ(run.dm.state().handed_over, (std::vector<std::string>{"soda"}));
  for (const auto& b : run.dm.state().beliefs) EXPECT_NE(b.item, "soda") << b.location;
}

TEST(InjectedFailures, AGraspFailureIsRetriedByItsProtocol) {
  SimRun run("paper.json");
  run.world.inject("grasp", FailureKind::kNotGrasped, 1, "soda");
  run.paper_report_and_order("soda");
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(count_robot(run.sink, "grasp(soda)", FailureKind::kNotGrasped), 1u);
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), 2u) << "the protocol, not a cycle, handled it";
  EXPECT_THAT(run.world.said(), ::testing::Contains("Let me try again."));
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
}

TEST(InjectedFailures, AMoveFailureIsRetriedByItsProtocol) {
  SimRun run("paper.json");
  run.world.inject("move", FailureKind::kNavigationFailed, 2, "shelf1");
  run.paper_report_and_order("soda");
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(count_robot(run.sink, "move(shelf1)", FailureKind::kNavigationFailed), 2u);
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), 2u);
  EXPECT_THAT(run.world.said(), ::testing::Contains("Let me try that way again."));
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
}

TEST(InjectedFailures, APersistentGraspFailureEndsInHelpWithinTheBound) {
  SimRun run("paper.json");
  run.world.inject("grasp", FailureKind::kNotGrasped, 1000, "soda");
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  EXPECT_EQ(help.question.str(), "where(soda)");
  // The cycles of this loss of ground are bounded by the task's max_cycles.
  int last = 0;
  for (const auto& c : run.sink.all<CycleEvent>()) last = c.number;
  EXPECT_LE(last, run.task.max_cycles);
  ASSERT_TRUE(run.dm.answer_help(help.id, Term("give_up")).ok());
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(run.sink.all<OrderEvent>().back().status, "failed");
}

TEST(InjectedFailures, APersistentMoveFailureEndsInHelpWithinTheBound) {
  SimRun run("paper.json");
  run.world.inject("move", FailureKind::kNavigationFailed, 1000, "shelf1");
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  ASSERT_TRUE(run.dm.answer_help(help.id, Term("give_up")).ok());
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
}

TEST(InjectedFailures, AnEmptySceneIsLookedAtAgain) {
  SimRun run("paper.json");
  run.world.inject("search", FailureKind::kNothingSeen, 1, "soda");
  run.paper_report_and_order("soda");
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(count_robot(run.sink, "search(soda)", FailureKind::kNothingSeen), 1u);
  EXPECT_THAT(run.world.said(), ::testing::Contains("Let me look again."));
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
}

// The robot's body gone (DdsRobot: no heartbeat) mid-plan: no inference cycle can explain
// that, so fear and a help request at once; once a person has looked and answers, the
// situation is performed again from where the robot says it is.
TEST(RobotLost, MidPlanAsksForHelpAtOnceAndResumesOnTheAnswer) {
  SimRun run("paper.json");
  run.world.inject("move", FailureKind::kRobotLost, 1, "shelf2");  // cycle 1's plan goes there
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  EXPECT_THAT(help.reason, ::testing::HasSubstr("the robot is lost"));
  EXPECT_EQ(help.question.str(), "check(robot)");
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), 1u) << "no cycle for a lost robot" << run.dump();
  EXPECT_EQ(count_robot(run.sink, "move(shelf2)", FailureKind::kRobotLost), 1u);
  ASSERT_TRUE(run.dm.answer_help(help.id, Term("resume")).ok());
  EXPECT_THAT(run.dm.where().reason, ::testing::HasSubstr("the plan goes on at step 4 of 9"));
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(run.sink.all<OrderEvent>().back().status, "delivered") << run.dump();
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
}

TEST(RobotLost, GivingUpFailsTheOrderAndTheRobotServesOn) {
  SimRun run("paper.json");
  run.world.inject("search", FailureKind::kRobotLost, 1, "soda");
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  ASSERT_TRUE(run.dm.answer_help(help.id, Term("give_up")).ok());
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(run.sink.all<OrderEvent>().back().status, "failed");
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), 0u) << run.dump();
}

// The operator cancels a cycle (the server's POST /api/v1/cycles/cancel sets the flag), or
// its budget runs out: the cycle stops where it was and the robot asks for help.
TEST(CycleStopped, ACancelledCycleEndsInAHelpRequest) {
  std::atomic<bool> cancel{true};
  DialogueOptions o;
  o.cycle.stop.cancel = &cancel;
  SimRun run(paper_world(), o);
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  EXPECT_THAT(help.reason, ::testing::HasSubstr("the inference cycle was cancelled"));
  ASSERT_EQ(run.sink.all<CycleEvent>().size(), 1u);
  EXPECT_EQ(run.sink.all<CycleEvent>()[0].result.stopped, StopReason::kCancelled);
  cancel = false;  // a person answers where the soda is; the task goes on
  ASSERT_TRUE(run.dm.answer_help(help.id, parse_term("at(soda,shelf3)").value()).ok());
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(run.sink.all<OrderEvent>().back().status, "delivered") << run.dump();
}

TEST(CycleStopped, ACycleOverItsBudgetEndsInAHelpRequest) {
  DialogueOptions o;
  o.cycle_budget = std::chrono::nanoseconds(0);
  SimRun run(paper_world(), o);
  run.paper_report_and_order("soda");
  const HelpRequest help = expect_help(run);
  EXPECT_THAT(help.reason, ::testing::HasSubstr("deadline"));
}

// An emergency or obstacle stop from the robot's reactive layer is not a fault of the world:
// no protocol, no cycle; the same command is performed again at the next step.
TEST(ReactiveStop, AStoppedCommandIsPerformedAgain) {
  SimRun run("paper.json");
  run.world.inject("move", FailureKind::kStopped, 2, "shelf1");
  run.paper_report_and_order("soda");
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(count_robot(run.sink, "move(shelf1)", FailureKind::kStopped), 2u);
  EXPECT_EQ(run.sink.all<CycleEvent>().size(), 2u) << "the paper's two cycles, no more";
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
}

// Seeded move and grasp outcomes with the domain's probabilities: every run either delivers
// or asks for help within the budget, and a give-up always ends it.
TEST(SeededOutcomes, NoRunLoopsForever) {
  int delivered = 0, helped = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    sim::WorldSpec w = paper_world();
    w.seeded_outcomes = true;
    w.seed = seed;
    SimRun run(std::move(w));
    run.paper_report_and_order("soda");
    DmStatus s = run.dm.run(kBudget);
    for (int answers = 0; s == DmStatus::kWaitingForHelp && answers < 3; ++answers) {
      ++helped;
      ASSERT_TRUE(run.dm.answer_help(run.dm.pending_help()->id, Term("give_up")).ok());
      s = run.dm.run(kBudget);
    }
    ASSERT_EQ(s, DmStatus::kWaitingForInput) << "seed " << seed << "\n" << run.dump();
    const auto orders = run.sink.all<OrderEvent>();
    ASSERT_FALSE(orders.empty());
    if (orders.back().status == "delivered") ++delivered;
  }
  EXPECT_GT(delivered, 0);
  RecordProperty("delivered", delivered);
  RecordProperty("helped", helped);
}

TEST(Restock, TheWarehouseIsCarriedToTheShelvesWithBothArms) {
  sim::WorldSpec w = paper_world();
  w.contents["warehouse"] = {"beer", "cereal"};
  w.contents["shelf2"] = {};
  std::erase(w.contents["shelf1"], "beer");
  SimRun run(std::move(w));
  run.world.hear(Term("restock"));
  EXPECT_EQ(run.dm.run(kBudget), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(run.world.contents("warehouse"), std::vector<std::string>{});
  EXPECT_THAT(run.world.contents("shelf1"), ::testing::Contains("beer"));
  EXPECT_THAT(run.world.contents("shelf2"), ::testing::Contains("cereal"));
  // Both arms: the two grasps come before the first release.
  const auto& log = run.world.log();
  const auto first_release = std::find_if(
      log.begin(), log.end(), [](const std::string& c) { return c.rfind("release", 0) == 0; });
  EXPECT_EQ(std::count_if(log.begin(), first_release,
                          [](const std::string& c) { return c.rfind("grasp", 0) == 0; }),
            2)
      << run.dump();
  EXPECT_EQ(run.world.robot_at(), "customer");
  EXPECT_TRUE(run.sink.all<CycleEvent>().empty());
}

}  // namespace
}  // namespace situate
