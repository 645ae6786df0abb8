// The hospital ward (inference/domains/ward) run live against the simulated world
// (robot/sim/worlds/ward.json): a nurse orders the insulin of room101, which the courier says he
// left at the station; in truth he swapped it with the antibiotics of room102. At the station
// the robot sees the antibiotics and no insulin, and the daily-life inference cycle finds the
// swap: the insulin was dropped in the wrong room, the antibiotics left at the station. The
// robot delivers both, knocking and scanning the label (the domain's own skills) before it puts
// anything down, and goes back to the station. Nothing of it is written in code: the domain,
// task and world are data.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

bool has(const std::vector<Term>& facts, const std::string& fact) {
  return std::find(facts.begin(), facts.end(), *parse_term(fact)) != facts.end();
}

std::vector<std::string> strings(std::initializer_list<const char*> l) {
  return {l.begin(), l.end()};
}

// The situations of one nurse's order served: the item taken to its room and handed over, the
// ward tidied, the robot back at the station.
std::vector<std::string> one_delivery() {
  return strings({"serve/wait", "serve/deliver", "deliver_item/locate", "deliver_item/go",
                  "deliver_item/look", "deliver_item/take", "deliver_item/carry",
                  "deliver_item/announce", "deliver_item/check", "deliver_item/hand",
                  "deliver_item/delivered", "serve/finish", "serve/hand_in", "serve/tidy",
                  "serve/back", "serve/wait"});
}

// What happened, for failure messages: situations, cycles with their plans, the robot's commands.
std::string trace(const testing::DomainRun& run) {
  std::string out;
  for (const auto& e : run.sink.events()) {
    if (auto* s = std::get_if<SituationEvent>(&e))
      out += "situation " + s->task + "/" + s->situation + ": " + s->reason + "\n";
    if (auto* c = std::get_if<CycleEvent>(&e)) {
      out += "cycle " + std::to_string(c->number) + ": " + c->trigger + "\n  plan:";
      for (const auto& step : c->result.planning.plan.steps) out += " " + step.label;
      out += "\n";
    }
    if (auto* r = std::get_if<RobotEvent>(&e))
      out += "  robot " + r->command + " " + to_string(r->failure) + " " + r->detail + "\n";
    if (auto* h = std::get_if<HelpEvent>(&e))
      out += "help " + h->request.question.str() + ": " + h->request.reason + "\n";
  }
  return out + "status " + to_string(run.dm.status()) + ": " + run.dm.where().reason + "\n";
}

struct WardRun : ::testing::Test {
  testing::DomainRun run{"ward", "inference/domains/ward/task.json", "ward.json"};
};

TEST_F(WardRun, TheSwappedParcelsAreFoundAndBothDelivered) {
  run.world.hear(Term("request", {Term("insulin")}), "order-1");
  ASSERT_EQ(run.dm.run(300), DmStatus::kWaitingForInput) << run.dm.error() << "\n" << trace(run);
  EXPECT_EQ(run.dm.where().task, "serve");
  EXPECT_EQ(run.dm.where().situation, "wait");

  // One cycle, at the station where the insulin was not.
  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 1u) << trace(run);
  EXPECT_EQ(cycles[0].task, "deliver_item");
  EXPECT_EQ(cycles[0].situation, "look");
  EXPECT_EQ(testing::actions(cycles[0].result.diagnosis),
            strings({"enter(room102)", "misdrop(insulin)", "enter(room103)", "drop(ointment)",
                     "enter(station)", "leave(antibiotics)", "drop(gauze)"}));
  EXPECT_EQ(cycles[0].result.diagnosis.best.placed.at("insulin"), "room102");
  EXPECT_EQ(testing::goals(cycles[0].result.decision),
            strings({"deliver(antibiotics,room102)", "deliver(insulin,room101)"}));
  EXPECT_DOUBLE_EQ(cycles[0].result.decision.score, 14.0);
  EXPECT_EQ(
      testing::labels(cycles[0].result.planning.plan),
      strings({"go(station)", "look_for(antibiotics)", "pick(antibiotics)", "go(room102)",
               "knock(room102)", "scan(antibiotics)", "put(antibiotics)", "look_for(insulin)",
               "pick(insulin)", "go(room101)", "knock(room101)", "scan(insulin)", "put(insulin)"}));

  // The plan runs up to the insulin seen in room102; there the task takes over again (take,
  // carry, announce, check, hand), then plans on demand for what it still holds and what is
  // still astray (nothing), and goes back to the station.
  EXPECT_EQ(testing::situations(run.sink), one_delivery());
  EXPECT_EQ(testing::emotions(run.sink), strings({"surprise", "sad", "happy", "happy"}));
  const auto orders = run.sink.all<OrderEvent>();
  ASSERT_EQ(orders.size(), 2u);
  EXPECT_EQ(orders[0].status, "in_progress");
  EXPECT_EQ(orders[1].status, "delivered");
  EXPECT_EQ(orders[1].order_id.str(), "order-1");

  // What the robot did, in the simulator's own log: every put after a knock and a scan there.
  const auto& log = run.world.log();
  EXPECT_EQ(log,
            strings({"move(station)", "search(insulin)", "move(station)", "search(antibiotics)",
                     "grasp(antibiotics)", "move(room102)", "knock(room102)", "scan(antibiotics)",
                     "release(antibiotics)", "search(insulin)", "grasp(insulin)", "move(room101)",
                     "knock(room101)", "scan(insulin)", "release(insulin)", "move(station)"}));

  // The true world at the end: everything where it is for.
  EXPECT_EQ(run.world.contents("room101"), strings({"insulin"}));
  EXPECT_EQ(run.world.contents("room102"), strings({"antibiotics"}));
  EXPECT_EQ(run.world.contents("room103"), strings({"ointment"}));
  EXPECT_EQ(run.world.contents("station"), strings({"gauze"}));
  EXPECT_TRUE(run.world.holding().empty());
  EXPECT_EQ(run.world.robot_at(), "station");
  const auto& truth = run.world.facts();
  for (const char* f :
       {"announced(room101)", "checked(insulin,room101)", "delivered(insulin,room101)",
        "announced(room102)", "checked(antibiotics,room102)", "delivered(antibiotics,room102)"})
    EXPECT_TRUE(has(truth, f)) << f;
  EXPECT_FALSE(has(truth, "announced(room103)"));

  // What the robot believes follows the truth.
  const WorldState& st = run.dm.state();
  EXPECT_TRUE(st.requests.empty());
  for (const auto& [item, at] :
       std::vector<std::pair<std::string, std::string>>{{"insulin", "room101"},
                                                        {"antibiotics", "room102"},
                                                        {"gauze", "station"},
                                                        {"ointment", "room103"}}) {
    const auto b =
        std::find_if(st.beliefs.begin(), st.beliefs.end(),
                     [&, &wanted = item](const Placement& p) { return p.item == wanted; });
    ASSERT_NE(b, st.beliefs.end()) << item;
    EXPECT_EQ(b->location, at) << item;
  }
  EXPECT_TRUE(has(st.facts, "checked(insulin,room101)"));
  EXPECT_TRUE(has(st.facts, "delivered(antibiotics,room102)"));
}

// Where the courier told the truth no cycle is needed for the order: the ointment is in room103
// as he said, and the robot finds it already there. Then it plans on demand to deliver what the
// courier says he left at the station (the insulin); the insulin is not there, no expectation
// of the plan situation is met, and the daily-life inference cycle finds the swap from what
// the robot has seen (room103, the station): both parcels go where they are for.
TEST_F(WardRun, AfterAnOrderTheRobotDeliversWhatWasLeftAtTheStation) {
  run.world.hear(Term("request", {Term("ointment")}), "order-2");
  ASSERT_EQ(run.dm.run(300), DmStatus::kWaitingForInput) << run.dm.error() << "\n" << trace(run);
  const auto orders = run.sink.all<OrderEvent>();
  ASSERT_EQ(orders.size(), 2u);
  EXPECT_EQ(orders[1].status, "delivered");
  EXPECT_EQ(run.dm.where().situation, "wait");

  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 1u) << trace(run);
  EXPECT_EQ(cycles[0].task, "serve");
  EXPECT_EQ(cycles[0].situation, "tidy");
  EXPECT_EQ(cycles[0].result.decision.candidates.size(), 2u);
  EXPECT_EQ(testing::actions(cycles[0].result.diagnosis),
            strings({"enter(room102)", "misdrop(insulin)", "enter(room103)", "drop(ointment)",
                     "enter(station)", "leave(antibiotics)", "drop(gauze)"}));
  EXPECT_EQ(testing::goals(cycles[0].result.decision),
            strings({"deliver(antibiotics,room102)", "deliver(insulin,room101)"}));
  EXPECT_DOUBLE_EQ(cycles[0].result.decision.score, 8.0);  // nothing asked for: both astray

  const auto& log = run.world.log();
  EXPECT_EQ(std::vector<std::string>(log.begin(), log.begin() + 4),
            strings({"move(room103)", "search(ointment)", "move(station)", "search(insulin)"}));
  EXPECT_EQ(run.world.contents("room101"), strings({"insulin"}));
  EXPECT_EQ(run.world.contents("room102"), strings({"antibiotics"}));
  EXPECT_EQ(run.world.contents("room103"), strings({"ointment"}));
  EXPECT_EQ(run.world.contents("station"), strings({"gauze"}));
  EXPECT_EQ(run.world.robot_at(), "station");
  EXPECT_TRUE(has(run.world.facts(), "delivered(insulin,room101)"));
  EXPECT_FALSE(has(run.world.facts(), "delivered(ointment,room103)"));  // it was only looked at
}

// The patient of room103 has gone home (ward-discharged.json): the cycle also takes the
// ointment back to the station. The plan is cut short where the task takes over again (the
// insulin seen in room102) while the robot holds the ointment; after the delivery the robot
// plans on demand for what it still holds and hands the ointment in at the station.
TEST(WardDischarged, WhatIsForAPatientWhoHasLeftGoesBackToTheStation) {
  testing::DomainRun run("ward", "inference/domains/ward/task.json", "ward-discharged.json");
  run.world.hear(Term("request", {Term("insulin")}), "order-3");
  ASSERT_EQ(run.dm.run(300), DmStatus::kWaitingForInput) << run.dm.error() << "\n" << trace(run);
  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 1u) << trace(run);
  EXPECT_EQ(testing::goals(cycles[0].result.decision),
            strings({"deliver(antibiotics,room102)", "return_to_station(ointment)",
                     "deliver(insulin,room101)"}));
  EXPECT_EQ(testing::situations(run.sink), one_delivery());
  EXPECT_EQ(run.world.contents("room101"), strings({"insulin"}));
  EXPECT_EQ(run.world.contents("room102"), strings({"antibiotics"}));
  EXPECT_EQ(run.world.contents("room103"), strings({}));
  EXPECT_EQ(run.world.contents("station"), strings({"gauze", "ointment"}));
  EXPECT_TRUE(run.world.holding().empty());
  EXPECT_TRUE(has(run.world.facts(), "delivered(ointment,station)"));
  EXPECT_FALSE(has(run.world.facts(), "announced(room103)"));  // nobody to knock for
  EXPECT_EQ(run.sink.all<OrderEvent>().back().status, "delivered");
}

// A scan that fails (the wristband cannot be read) is no expectation met: the second cycle
// finds the robot holding the insulin in room101, at a door it has knocked at, and finishes the
// delivery it had started without knocking again (hand_over). The plan's scan is the lost
// situation's command, so the task takes over again there.
TEST_F(WardRun, AFailedScanIsTakenUpByTheCycle) {
  run.world.inject("scan", FailureKind::kOther, 1, "insulin");
  run.world.hear(Term("request", {Term("insulin")}), "order-4");
  ASSERT_EQ(run.dm.run(300), DmStatus::kWaitingForInput) << run.dm.error() << "\n" << trace(run);
  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 2u) << trace(run);
  EXPECT_EQ(cycles[1].situation, "check");
  EXPECT_EQ(testing::goals(cycles[1].result.decision),
            strings({"hand_over(insulin,room101)"}));  // knocked already
  EXPECT_EQ(testing::labels(cycles[1].result.planning.plan),
            strings({"go(room101)", "scan(insulin)", "put(insulin)"}));
  EXPECT_EQ(run.world.contents("room101"), strings({"insulin"}));
  EXPECT_EQ(run.world.contents("room102"), strings({"antibiotics"}));
  EXPECT_TRUE(has(run.world.facts(), "checked(insulin,room101)"));
  EXPECT_EQ(run.sink.all<OrderEvent>().back().status, "delivered");
  EXPECT_EQ(testing::emotions(run.sink).back(), "happy");
}

// The label scan is a domain skill whose preconditions the simulator checks in its true world:
// an item is scanned only in the room it is for, after a knock there.
TEST(WardSkills, AScanOutsideTheItemsRoomFails) {
  const Domain d = testing::shipped_domain("ward");
  sim::SimWorld world(d, testing::shipped_world("ward.json", d));
  ASSERT_TRUE(world.move("room102").ok());
  ASSERT_TRUE(world.grasp("insulin").ok());
  EXPECT_EQ(world.skill("scan", {Term("insulin")}).failure,
            FailureKind::kOther);  // not announced, wrong room
  ASSERT_TRUE(world.skill("knock", {Term("room102")}).ok());
  const SkillResult wrong_room = world.skill("scan", {Term("insulin")});
  EXPECT_EQ(wrong_room.failure, FailureKind::kOther);
  EXPECT_NE(wrong_room.detail.find("preconditions"), std::string::npos) << wrong_room.detail;
  ASSERT_TRUE(world.move("room101").ok());
  ASSERT_TRUE(world.skill("knock", {Term("room101")}).ok());
  const SkillResult right_room = world.skill("scan", {Term("insulin")});
  ASSERT_TRUE(right_room.ok()) << right_room.detail;
  EXPECT_EQ(right_room.observed, (std::vector<Term>{*parse_term("checked(insulin,room101)")}));
  ASSERT_TRUE(world.move("station").ok());
  EXPECT_EQ(world.skill("knock", {Term("station")}).failure,
            FailureKind::kOther);  // the station has no door
}

}  // namespace
}  // namespace situate
