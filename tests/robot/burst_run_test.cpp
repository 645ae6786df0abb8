// A burst of orders on the default server's setup (the paper's supermarket and world, one unit
// of each item), in process: whatever cycle the run reaches, what it decides has a plan
// (issue 18, item 6: after 63 deliveries a cycle decided bring(cereal,shelf2) while the
// planner proved search(cereal) impossible, and the robot asked for help).
#include <gtest/gtest.h>

#include <random>

#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

TEST(BurstRun, EveryCycleDecidesWhatItCanPlan) {
  testing::DomainRun run("supermarket", "inference/domains/supermarket/task.json", "paper.json");
  const std::vector<std::string> items{"soda", "beer", "soup", "cereal", "biscuits"};
  std::mt19937 rng(1);  // the sequence the standard fixes for mt19937: the same orders everywhere
  const int orders = 80;
  for (int i = 0; i < orders; ++i)
    run.world.hear(Term("request", {Term(items[rng() % items.size()])}),
                   "order-" + std::to_string(i));
  EXPECT_EQ(run.dm.run(100000), DmStatus::kWaitingForInput) << run.dm.where().reason;

  const auto cycles = run.sink.all<CycleEvent>();
  EXPECT_FALSE(cycles.empty());
  for (const auto& c : cycles) {
    std::string decided;
    for (const auto& g : c.result.decision.chosen) decided += g.action.str() + " ";
    if (!c.result.decision.chosen.empty()) {
      EXPECT_TRUE(c.result.planning.found)
          << "cycle " << c.number << " (" << c.trigger << ") decided " << decided
          << "but: " << c.result.planning.problem;
    }
  }
  EXPECT_TRUE(run.sink.all<HelpEvent>().empty())
      << run.sink.all<HelpEvent>().front().request.reason;
  int ended = 0;
  for (const auto& o : run.sink.all<OrderEvent>())
    ended += o.status == "delivered" || o.status == "failed";
  EXPECT_EQ(ended, orders);
}

}  // namespace
}  // namespace situate
