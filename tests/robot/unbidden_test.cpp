// A place or a grip the robot reports that no command gave (issue 17, item 1): the robot moved
// by hand, or given an item, between the dialogue manager's steps. The beliefs follow, a robot
// event "unbidden" says what was noticed, and the task goes on from there; a run where nothing
// happens behind the dialogue manager's back notices nothing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "inference/unit.hpp"
#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

std::vector<RobotEvent> unbidden(const RecordingSink& sink) {
  std::vector<RobotEvent> out;
  for (const auto& e : sink.all<RobotEvent>())
    if (e.command == "unbidden") out.push_back(e);
  return out;
}

std::string order_status(const RecordingSink& sink, const std::string& id) {
  std::string status;
  for (const auto& o : sink.all<OrderEvent>())
    if (o.order_id.str() == id) status = o.status;
  return status;
}

TEST(Unbidden, TheWholePaperRunNoticesNothing) {
  testing::SimRun run("paper.json");
  run.paper_report_and_order("soda");
  ASSERT_EQ(run.dm.run(200), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(order_status(run.sink, "order-1"), "delivered");
  EXPECT_TRUE(unbidden(run.sink).empty()) << run.dump();
}

TEST(Unbidden, ARobotPushedToAnotherPlaceIsBelievedThereAndServesFromThere) {
  testing::SimRun run("paper.json");
  ASSERT_EQ(run.dm.state().robot_at, "customer");
  run.world.arrive("warehouse");  // pushed there by hand, no command
  EXPECT_TRUE(run.dm.notice_robot());
  EXPECT_EQ(run.dm.state().robot_at, "warehouse");
  const auto noticed = unbidden(run.sink);
  ASSERT_EQ(noticed.size(), 1u);
  EXPECT_NE(noticed[0].detail.find("at warehouse (believed at customer)"), std::string::npos)
      << noticed[0].detail;
  EXPECT_FALSE(run.dm.notice_robot());  // told once

  // The task goes on from where the robot really is.
  run.paper_report_and_order("soda");
  ASSERT_EQ(run.dm.run(200), DmStatus::kWaitingForInput) << run.dump();
  EXPECT_EQ(order_status(run.sink, "order-1"), "delivered") << run.dump();
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}));
  EXPECT_EQ(unbidden(run.sink).size(), 1u) << run.dump();
  ASSERT_FALSE(run.world.log().empty());
  EXPECT_EQ(run.world.log().front(), "move(shelf1)");  // from the warehouse, not the customer
}

TEST(Unbidden, AnItemPutInTheRobotsHandIsHeldAndLeftWhereItWas) {
  testing::SimRun run("paper.json");
  // Someone walks the robot to shelf3 and puts the soda in its hand, between two steps.
  run.world.arrive("shelf3");
  ASSERT_TRUE(run.world.grasp("soda").ok());
  run.dm.step();  // the first step notices it before it listens
  EXPECT_EQ(run.dm.state().robot_at, "shelf3");
  ASSERT_EQ(run.dm.state().holding.size(), 1u);
  EXPECT_EQ(product_of(run.dm.state().holding.begin()->second), "soda");
  const auto noticed = unbidden(run.sink);
  ASSERT_EQ(noticed.size(), 1u);
  EXPECT_NE(noticed[0].detail.find("holding soda in "), std::string::npos) << noticed[0].detail;
  EXPECT_NE(noticed[0].detail.find("(believed nothing)"), std::string::npos) << noticed[0].detail;
  for (const auto& p : run.dm.state().beliefs)
    EXPECT_NE(p.item, run.dm.state().holding.begin()->second) << "a held unit is at no place";

  // Taken out of its hand again: the grip follows.
  ASSERT_TRUE(run.world.release("soda").ok());
  EXPECT_TRUE(run.dm.notice_robot());
  EXPECT_TRUE(run.dm.state().holding.empty());
  EXPECT_EQ(unbidden(run.sink).size(), 2u);
}

}  // namespace
}  // namespace situate
