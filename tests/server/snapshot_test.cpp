// The snapshot on its own: from a dialogue manager on the paper's world (the supermarket task,
// the report as its beliefs) and a robot's truth to the JSON the API reads, and what the order
// queue takes of it (stock, places, the order served by its stored number only).
#include "server/snapshot.hpp"

#include <gtest/gtest.h>

#include <deque>

#include "robot/sim/world.hpp"
#include "server/setup.hpp"
#include "tests/support/paths.hpp"

namespace situate::server {
namespace {

using nlohmann::json;

class OneInput final : public Inbox {
 public:
  explicit OneInput(InputEvent e) { asked_.push_back(std::move(e)); }
  std::optional<InputEvent> next() override {
    if (asked_.empty()) return std::nullopt;
    InputEvent e = std::move(asked_.front());
    asked_.pop_front();
    return e;
  }

 private:
  std::deque<InputEvent> asked_;
};

class SnapshotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = load_setup(situate::testing::source_path("inference/domains/supermarket/domain.json"),
                        situate::testing::source_path("inference/domains/supermarket/task.json"),
                        situate::testing::source_path("robot/sim/worlds/paper.json"));
    ASSERT_TRUE(s) << s.error().str();
    setup_ = std::make_unique<server::Setup>(std::move(s).value());
    static_facts_ = setup_->domain.static_facts();
    world_ = std::make_unique<sim::SimWorld>(setup_->domain, setup_->world);
  }

  // A dialogue manager that has heard `order` (from its inbox) and taken it up.
  std::unique_ptr<DialogueManager> serving(InputEvent order) {
    inbox_ = std::make_unique<OneInput>(std::move(order));
    WorldState initial;
    initial.report = setup_->world.report;
    DialogueOptions options;
    options.inbox = inbox_.get();
    auto dm = std::make_unique<DialogueManager>(setup_->domain, setup_->task, *world_, sink_,
                                                std::move(initial), options);
    for (int i = 0; i < 5 && dm->current_order().order_id.empty(); ++i) dm->step();
    return dm;
  }

  std::unique_ptr<server::Setup> setup_;
  FactBase static_facts_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<OneInput> inbox_;
  RecordingSink sink_;
};

TEST_F(SnapshotTest, WithoutADialogueManagerItIsStopped) {
  RobotView view;
  view.emergency_stop = true;
  const Snapshot s = take_snapshot(setup_->domain, static_facts_, nullptr, view, {});
  EXPECT_EQ(s.status, "stopped");
  EXPECT_EQ(s.state, json({{"emergency_stop", true}}));
  EXPECT_EQ(s.world, json::object());
  EXPECT_FALSE(s.serving);
}

TEST_F(SnapshotTest, TheStateTheWorldAndTheOrderServed) {
  const auto dm = serving({Term("request", {Term("soda")}), OrderId::stored(5)});
  ASSERT_EQ(dm->current_order().order_id.number(), std::optional<std::int64_t>(5));
  RobotTruth truth;
  truth.contents = json{{"shelf3", {"soda", "biscuits"}}};
  truth.facts = std::vector<Term>{*static_facts_.facts().begin(), Term("puddle", {Term("door")})};
  truth.handed_over = json{{"soda", 0}};
  const RobotView view{"sim", "", "", "paper", false, false, "golem"};
  const Snapshot s = take_snapshot(setup_->domain, static_facts_, dm.get(), view, truth);

  EXPECT_EQ(s.status, to_string(dm->status()));
  EXPECT_EQ(s.state["status"], s.status);
  EXPECT_EQ(s.state["situation"], s.where);
  EXPECT_EQ(s.where["task"], dm->where().task);
  EXPECT_EQ(s.state["robot"]["kind"], "sim");
  EXPECT_EQ(s.state["robot"]["link"], "in_process");  // never seen over a link
  EXPECT_EQ(s.state["robot"]["at"], "customer");
  EXPECT_EQ(s.state["world"], "paper");
  EXPECT_TRUE(s.state["help"].is_null());
  EXPECT_EQ(s.state["emergency_stop"], false);
  EXPECT_EQ(s.state["steps"], dm->steps());
  // No beliefs of its own yet: the report.
  EXPECT_EQ(s.state["beliefs"], s.state["report"]);

  EXPECT_EQ(s.world["believed"], s.state["beliefs"]);
  EXPECT_EQ(s.world["true"], *truth.contents);
  EXPECT_EQ(s.world["true_facts"], json::array({"puddle(door)"}));  // not the static ones
  EXPECT_EQ(s.world["handed_over"], *truth.handed_over);
  EXPECT_EQ(s.world["robot_at"], "customer");
  EXPECT_EQ(s.world["world"], "paper");

  ASSERT_TRUE(s.serving);
  EXPECT_EQ(s.serving->id, 5);
  EXPECT_EQ(s.serving->item, "soda");
  EXPECT_EQ(s.units.at("soda"), 1);
  EXPECT_EQ(s.places.at("soda"), "shelf1");  // where the report says, not where it is
}

TEST_F(SnapshotTest, ARealRobotTellsNoTruthAndALabelIsNoStoredOrder) {
  // A robot that heard an order by itself, with its own label "5": not the store's order 5.
  const auto dm = serving({Term("request", {Term("soda")}), OrderId("5")});
  ASSERT_FALSE(dm->current_order().order_id.empty());
  const RobotView view{"dds", "lost", "obstacle", "paper", true, true, "b"};
  const Snapshot s = take_snapshot(setup_->domain, static_facts_, dm.get(), view, {});
  EXPECT_FALSE(s.serving);
  EXPECT_EQ(s.status, "error");  // broken
  EXPECT_EQ(s.state["robot"]["link"], "lost");
  EXPECT_EQ(s.state["robot"]["reactive"], "obstacle");
  EXPECT_EQ(s.state["emergency_stop"], true);
  EXPECT_TRUE(s.world["true"].is_null());
  EXPECT_FALSE(s.world.contains("true_facts"));
  EXPECT_FALSE(s.world.contains("handed_over"));
}

}  // namespace
}  // namespace situate::server
