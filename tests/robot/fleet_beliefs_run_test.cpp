// Two robots' dialogue managers in one simulated world with one belief board
// (inference/task/belief_board.hpp), stepped as their workers step them: each publishes what a
// step changed and adopts the other's before its next. The assistant reported both packets of
// biscuits on shelf1; they are on shelf3, their own shelf. The first robot looks at shelf1,
// finds none, and its cycle finds them at shelf3. The second robot, ordered biscuits
// afterwards, goes to shelf3 at once:
// it does not search where the first has already looked. Without the board it looks at
// shelf1 first, as the first robot did.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "inference/task/belief_board.hpp"
#include "robot/sim/truth.hpp"
#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

struct FleetRobot {
  FleetRobot(const Domain& d, const TaskStructure& t, const sim::WorldSpec& spec,
             std::shared_ptr<sim::TruthHost> truth, const std::string& robot,
             const WorldState& start)
      : name(robot), world(d, spec, std::move(truth), robot), dm(d, t, world, sink, start) {}
  // One step as a worker takes it: adopt what is newer, step, publish what changed.
  DmStatus step(BeliefBoard* board) {
    if (board && board->version() != seen) {
      dm.adopt(board->shared(), board->reserved_for(name));
      seen = board->version();
    }
    const SharedBeliefs before = shared_part(dm.state());
    const DmStatus s = dm.step();
    if (board) {
      std::vector<std::string> claims = dm.state().requests;
      for (const auto& [arm, unit] : dm.state().holding) claims.push_back(unit);
      const bool current = board->version() == seen;
      board->publish(name, belief_change(before, shared_part(dm.state())), claims);
      if (current) seen = board->version();
    }
    return s;
  }
  DmStatus run(BeliefBoard* board) {
    DmStatus s = DmStatus::kRunning;
    for (int i = 0; i < 2000 && s == DmStatus::kRunning; ++i) s = step(board);
    return s;
  }
  bool visited(const std::string& place) const {
    const auto& log = world.log();
    return std::find(log.begin(), log.end(), "move(" + place + ")") != log.end();
  }
  std::string name;
  sim::SimWorld world;
  RecordingSink sink;
  DialogueManager dm;
  std::uint64_t seen = 0;
};

class FleetBeliefsRun : public ::testing::TestWithParam<bool> {};

TEST_P(FleetBeliefsRun, TheSecondRobotDoesNotSearchWhereTheFirstLooked) {
  const bool shared = GetParam();
  const Domain d = testing::shipped_domain("supermarket");
  const TaskStructure t = testing::shipped_task();
  sim::WorldSpec spec;
  spec.contents = {{"shelf1", {"beer"}}, {"shelf3", {"biscuits", "biscuits"}}};
  spec.report = {{"biscuits", "shelf1"}, {"biscuits.2", "shelf1"}, {"beer", "shelf1"}};
  WorldState start;
  start.report = spec.report;
  auto truth = std::make_shared<sim::LocalTruth>(sim::initial_truth(d, spec));
  FleetRobot a(d, t, spec, truth, "a", start), b(d, t, spec, truth, "b", start);
  std::unique_ptr<BeliefBoard> board;
  if (shared) board = std::make_unique<BeliefBoard>(shared_part(a.dm.state()));

  a.world.hear(Term("request", {Term("biscuits")}), "order-1");
  ASSERT_EQ(a.run(board.get()), DmStatus::kWaitingForInput) << testing::dump(a.sink, a.dm);
  ASSERT_TRUE(a.visited("shelf1"));  // the report sent it there first
  b.world.hear(Term("request", {Term("biscuits")}), "order-2");
  ASSERT_EQ(b.run(board.get()), DmStatus::kWaitingForInput) << testing::dump(b.sink, b.dm);

  const auto delivered = [](const RecordingSink& s) {
    for (const auto& o : s.all<OrderEvent>())
      if (o.status == "delivered") return true;
    return false;
  };
  EXPECT_TRUE(delivered(a.sink)) << testing::dump(a.sink, a.dm);
  EXPECT_TRUE(delivered(b.sink)) << testing::dump(b.sink, b.dm);
  EXPECT_TRUE(b.visited("shelf3"));
  EXPECT_EQ(b.visited("shelf1"), !shared) << testing::dump(b.sink, b.dm);
  EXPECT_EQ(b.world.truth().handed_over.at("biscuits"), 2);
}

INSTANTIATE_TEST_SUITE_P(SharedOrNot, FleetBeliefsRun, ::testing::Bool(),
                         [](const auto& p) { return p.param ? "Shared" : "Apart"; });

}  // namespace
}  // namespace situate
