// The paper's whole run, in process, against the simulated world (robot/sim/worlds/paper.json):
// the human assistant's report, a customer's soda, the failure at shelf1 and the paper's first
// cycle, the failure at shelf2 (cereal, no soda) and a second cycle, the soda found on shelf3
// and delivered, the soup rearranged to shelf2. Golden: situations, cycles, plans, emotions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <map>

#include "inference/task/dialogue_manager.hpp"
#include "robot/sim/world.hpp"
#include "schemas/task_io.hpp"
#include "tests/robot/run_support.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::ElementsAre;

TEST(PaperRun, TheWholeRunToCompletion) {
  testing::SimRun run("paper.json");
  run.paper_report_and_order("soda");
  ASSERT_EQ(run.dm.run(200), DmStatus::kWaitingForInput) << run.dm.error() << "\n" << run.dump();

  // Cycles: two, the first the paper's, the second from shelf2.
  const auto cycles = run.sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 2u) << run.dump();
  EXPECT_EQ(cycles[0].number, 1);
  EXPECT_EQ(cycles[0].situation, "look");
  EXPECT_EQ(
      testing::actions(cycles[0].result.diagnosis),
      (std::vector<std::string>{"move(shelf3)", "place(biscuits)", "move(shelf2)", "misplace(soda)",
                                "move(shelf1)", "place(beer)", "misplace(soup)"}));
  EXPECT_EQ(testing::goals(cycles[0].result.decision),
            (std::vector<std::string>{"rearrange(soup,shelf2)", "bring(soda,shelf2)"}));
  EXPECT_EQ(testing::labels(cycles[0].result.planning.plan),
            (std::vector<std::string>{"move(shelf1)", "search(soup)", "grasp(soup)", "move(shelf2)",
                                      "release(soup)", "search(soda)", "grasp(soda)",
                                      "move(customer)", "release(soda)"}));
  EXPECT_EQ(cycles[1].number, 2);
  EXPECT_EQ(cycles[1].result.diagnosis.best.placed.at("soda"), "shelf3");
  EXPECT_EQ(testing::goals(cycles[1].result.decision),
            (std::vector<std::string>{"bring(soda,shelf3)"}));
  EXPECT_EQ(testing::labels(cycles[1].result.planning.plan),
            (std::vector<std::string>{"move(shelf3)", "search(soda)", "grasp(soda)",
                                      "move(customer)", "release(soda)"}));

  // Situations, in order.
  EXPECT_EQ(testing::situations(run.sink),
            (std::vector<std::string>{
                "serve/wait", "serve/wait", "serve/wait", "serve/wait", "serve/wait", "serve/fetch",
                "fetch_item/locate", "fetch_item/go", "fetch_item/look", "fetch_item/take",
                "fetch_item/carry", "fetch_item/hand", "fetch_item/delivered", "serve/wait"}));

  // Emotions: surprise and sadness as the first cycle starts, happiness when the soup is where
  // the hypothesis put it, anger at the second cycle, happiness at the soda on shelf3 and at
  // the goal.
  EXPECT_EQ(testing::emotions(run.sink),
            (std::vector<std::string>{"surprise", "sad", "happy", "angry", "happy", "happy"}));

  // The true world at the end: the soda left with the customer, soup on shelf2 beside the cereal.
  EXPECT_EQ(run.world.handed_over(), (std::map<std::string, int>{{"soda", 1}}))
      << "handed to the customer";
  EXPECT_EQ(run.world.contents("shelf2"), (std::vector<std::string>{"cereal", "soup"}));
  EXPECT_EQ(run.world.contents("shelf1"), (std::vector<std::string>{"beer"}));
  EXPECT_TRUE(run.world.holding().empty());
  EXPECT_TRUE(run.dm.state().requests.empty());
  const auto orders = run.sink.all<OrderEvent>();
  ASSERT_EQ(orders.size(), 2u);
  EXPECT_EQ(orders[0].status, "in_progress");
  EXPECT_EQ(orders[1].status, "delivered");
  EXPECT_EQ(orders[1].order_id.str(), "order-1");
  EXPECT_TRUE(run.sink.all<HelpEvent>().empty());
  if (std::getenv("SITUATE_DUMP")) std::cerr << run.dump();
  const WhereReport w = run.dm.where();
  EXPECT_EQ(w.situation, "wait");
  EXPECT_EQ(w.mode, "input");
}

}  // namespace
}  // namespace situate
