// The plan runner on its own, against a scripted robot: steps in order, a cycle plan's events
// kept and a task plan's not, a failed step, a step that is no primitive, put aside and taken up.
#include "inference/task/plan_runner.hpp"

#include <gtest/gtest.h>

#include "tests/support/paths.hpp"

namespace situate {
namespace {

// Moves fail when told to; everything else succeeds.
class ScriptedRobot : public RobotPort {
 public:
  bool moves_fail = false;
  std::vector<std::string> calls;
  RobotResult move(const std::string& l) override {
    calls.push_back("move " + l);
    if (moves_fail) return {FailureKind::kNavigationFailed, "blocked", ""};
    return {};
  }
  SearchResult search(const std::string& i) override {
    calls.push_back("search " + i);
    SearchResult r;
    r.seen = {i};
    return r;
  }
  RobotResult grasp(const std::string& i) override {
    calls.push_back("grasp " + i);
    return {FailureKind::kNone, "", "right"};
  }
  RobotResult release(const std::string& i) override {
    calls.push_back("release " + i);
    return {};
  }
  RobotResult say(const std::string&) override { return {}; }
  RobotResult face(Emotion, double) override { return {}; }
  ListenResult listen() override { return {}; }
};

PlanStep step(const std::string& action, const std::string& label) {
  return PlanStep{parse_term(action).value(), label};
}

class PlanRunnerTest : public ::testing::Test {
 protected:
  Domain domain_ = testing::shipped_domain("supermarket");
  Beliefs beliefs_{domain_, testing::shipped_state("supermarket", "paper-state.json", domain_)};
  ScriptedRobot robot_;
  RecordingSink sink_;
  RobotCommands commands_{domain_, robot_, beliefs_, sink_};
  std::vector<PlanStep> fetch_ = {step("move(shelf2)", "move(shelf2)"),
                                  step("search(soup)", "search(soup)"),
                                  step("grasp(soup)", "grasp(soup)")};

  // Performs every step left, advancing on success; the commands performed.
  std::vector<std::string> run_all(PlanRunner& p) {
    std::vector<std::string> done;
    while (!p.done()) {
      auto s = p.perform(domain_, commands_);
      EXPECT_TRUE(s) << s.error().str();
      if (!s || !s->outcome.ok()) break;
      done.push_back(s->command.str());
      p.advance(s->outcome.event);
    }
    return done;
  }
};

TEST_F(PlanRunnerTest, ACyclePlanKeepsWhatItsStepsGave) {
  PlanRunner p;
  p.start(fetch_);
  EXPECT_FALSE(p.for_task());
  EXPECT_EQ(run_all(p), (std::vector<std::string>{"move(shelf2)", "search(soup)", "grasp(soup)"}));
  EXPECT_EQ(robot_.calls, (std::vector<std::string>{"move shelf2", "search soup", "grasp soup"}));
  EXPECT_EQ(p.next_index(), 3u);
  const std::vector<Term> events = p.take_events();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].str(), "arrived(shelf2)");
  EXPECT_EQ(events[2].str(), "grasped(soup)");
  EXPECT_TRUE(p.take_events().empty());
  p.end();
  EXPECT_EQ(p.size(), 0u);
  EXPECT_EQ(p.next_index(), 3u);  // how far it got stays shown
}

TEST_F(PlanRunnerTest, ATaskPlanProducesItsAchievementAndNoEvents) {
  PlanRunner p;
  p.start_for_task(fetch_, Term("achieved", {Term("goals")}));
  EXPECT_TRUE(p.for_task());
  run_all(p);
  EXPECT_TRUE(p.take_events().empty());
  EXPECT_EQ(p.achieved().str(), "achieved(goals)");
  p.end();
  EXPECT_FALSE(p.for_task());
}

TEST_F(PlanRunnerTest, AFailedStepIsNotPassed) {
  robot_.moves_fail = true;
  PlanRunner p;
  p.start(fetch_);
  auto s = p.perform(domain_, commands_);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->outcome.failure, FailureKind::kNavigationFailed);
  EXPECT_EQ(s->primitive->name, "move");
  EXPECT_EQ(p.next_index(), 0u);
  robot_.moves_fail = false;
  EXPECT_EQ(run_all(p).size(), 3u);  // the same step again, then the rest
}

TEST_F(PlanRunnerTest, AStepThatIsNoPrimitiveIsAnError) {
  PlanRunner p;
  p.start({step("fly(shelf2)", "fly(shelf2)")});
  auto s = p.perform(domain_, commands_);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "the plan step 'fly(shelf2)' is no primitive of domain supermarket");
  p.start({step("move(shelf2)", "move(")});
  EXPECT_FALSE(p.perform(domain_, commands_));
  EXPECT_TRUE(robot_.calls.empty());
}

TEST_F(PlanRunnerTest, APlanPutAsideIsTakenUpWhereItWas) {
  PlanRunner p;
  p.start(fetch_);
  auto s = p.perform(domain_, commands_);
  p.advance(s->outcome.event);
  const PlanRunner::Saved saved = p.save();
  p.clear();
  EXPECT_TRUE(p.done());
  EXPECT_EQ(p.next_index(), 0u);
  p.restore(saved);
  EXPECT_EQ(p.next_index(), 1u);
  EXPECT_EQ(run_all(p), (std::vector<std::string>{"search(soup)", "grasp(soup)"}));
  EXPECT_EQ(p.take_events().size(), 3u);  // the events done before stay kept
}

}  // namespace
}  // namespace situate
