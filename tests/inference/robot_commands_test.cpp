// The robot's commands on their own, against a scripted robot: what each gives the task (its
// event or its failure's kind, event and detail), the robot event reported, and what the
// beliefs make of it; the robot's own report of where it is.
#include "inference/task/robot_commands.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::HasSubstr;

// Each command answers as set; every call is recorded.
class ScriptedRobot : public RobotPort {
 public:
  RobotResult moved, grasped, released;
  SearchResult searched;
  std::optional<RobotWhereabouts> report;
  std::vector<std::string> calls;
  RobotResult move(const std::string& l) override { return call("move " + l, moved); }
  SearchResult search(const std::string& i) override {
    calls.push_back("search " + i);
    return searched;
  }
  RobotResult grasp(const std::string& i) override { return call("grasp " + i, grasped); }
  RobotResult release(const std::string& i) override { return call("release " + i, released); }
  RobotResult say(const std::string& text) override { return call("say " + text, {}); }
  RobotResult face(Emotion, double) override { return call("face", {}); }
  ListenResult listen() override { return {}; }
  std::optional<RobotWhereabouts> whereabouts() override { return report; }

 private:
  RobotResult call(std::string what, RobotResult r) {
    calls.push_back(std::move(what));
    return r;
  }
};

class RobotCommandsTest : public ::testing::Test {
 protected:
  Domain domain_ = testing::shipped_domain("supermarket");
  Beliefs beliefs_{domain_, testing::shipped_state("supermarket", "paper-state.json", domain_)};
  ScriptedRobot robot_;
  RecordingSink sink_;
  RobotCommands commands_{domain_, robot_, beliefs_, sink_};

  CommandOutcome primitive(const std::string& command) {
    const Term t = parse_term(command).value();
    return commands_.run_primitive(*domain_.primitive(t.functor), t);
  }
};

TEST_F(RobotCommandsTest, AMoveMovesTheBeliefsToo) {
  const CommandOutcome o = primitive("move(shelf2)");
  ASSERT_TRUE(o.ok()) << o.detail;
  EXPECT_EQ(o.event, parse_term("arrived(shelf2)").value());
  EXPECT_EQ(beliefs_.state().robot_at, "shelf2");
  EXPECT_EQ(robot_.calls, (std::vector<std::string>{"move shelf2"}));
  const auto events = sink_.all<RobotEvent>();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].command, "move(shelf2)");
  EXPECT_EQ(events[0].failure, FailureKind::kNone);
}

TEST_F(RobotCommandsTest, AFailureHasAKindAnEventAndADetail) {
  robot_.moved = {FailureKind::kNavigationFailed, "blocked", ""};
  const CommandOutcome o = primitive("move(shelf2)");
  EXPECT_EQ(o.failure, FailureKind::kNavigationFailed);
  EXPECT_EQ(o.event, failed_event(FailureKind::kNavigationFailed));
  EXPECT_EQ(o.detail, "move(shelf2) failed: blocked");
  EXPECT_EQ(beliefs_.state().robot_at, "shelf1");  // it stayed where it was
  EXPECT_EQ(sink_.all<RobotEvent>().at(0).failure, FailureKind::kNavigationFailed);
  // A location the domain does not have is no command the robot gets.
  const CommandOutcome nowhere =
      commands_.run_skill(Term("navigate", {Term("moon")}), Term("move", {Term("moon")}));
  EXPECT_EQ(nowhere.failure, FailureKind::kOther);
  EXPECT_EQ(robot_.calls.size(), 1u);
}

TEST_F(RobotCommandsTest, ASearchIsSeenAndNotFindingItIsAFailure) {
  robot_.searched.seen = {"soup", "beer"};
  const CommandOutcome o = primitive("search(soda)");
  EXPECT_EQ(o.failure, FailureKind::kNotFound);
  EXPECT_EQ(o.detail, "search(soda) failed: soda is not seen at shelf1");
  ASSERT_EQ(beliefs_.state().observations.size(), 2u);  // the paper's, and this one
  EXPECT_EQ(beliefs_.state().observations.back().seen.size(), 2u);
  robot_.searched.seen = {"soda", "beer"};
  EXPECT_TRUE(primitive("search(soda)").ok());
  EXPECT_EQ(robot_.calls.back(), "search soda");
}

TEST_F(RobotCommandsTest, GraspAndReleaseFollowTheArms) {
  robot_.grasped = {FailureKind::kNone, "", "left"};
  ASSERT_TRUE(primitive("grasp(beer)").ok());
  EXPECT_EQ(beliefs_.state().holding.at("left"), "beer");
  ASSERT_TRUE(primitive("move(customer)").ok());
  ASSERT_TRUE(primitive("release(beer,customer)").ok());
  EXPECT_TRUE(beliefs_.state().holding.empty());
  EXPECT_EQ(beliefs_.state().handed_over, (std::vector<std::string>{"beer"}));
  robot_.grasped = {FailureKind::kNotGrasped, "", ""};
  const CommandOutcome o = primitive("grasp(soup)");
  EXPECT_EQ(o.failure, FailureKind::kNotGrasped);
  EXPECT_EQ(o.detail, "grasp(soup) failed: " + to_string(FailureKind::kNotGrasped));
  EXPECT_TRUE(beliefs_.state().holding.empty());
}

TEST_F(RobotCommandsTest, SpeechSaysUnitsAsTheirProducts) {
  EXPECT_EQ(spoken(domain_, parse_term("i_will_bring_you(soda.2)").value()),
            "i will bring you soda");
  // A say(T) skill says T's sentence, from the domain's phrases.
  ASSERT_TRUE(commands_
                  .run_skill(parse_term("say(i_will_bring_you(soda.2))").value(),
                             parse_term("say(i_will_bring_you(soda.2))").value())
                  .ok());
  EXPECT_EQ(robot_.calls.back(), "say I will bring you the soda.");
  robot_.calls.clear();
  commands_.say(Term("say", {Term("hello")}), "hello there");
  EXPECT_EQ(robot_.calls, (std::vector<std::string>{"say hello there"}));
  EXPECT_EQ(sink_.all<RobotEvent>().back().command, "say(hello)");
}

TEST_F(RobotCommandsTest, AnUnbiddenPlaceOrGripIsNoticed) {
  EXPECT_FALSE(commands_.notice_unbidden());  // no report
  robot_.report = RobotWhereabouts{"shelf1", {}};
  EXPECT_FALSE(commands_.notice_unbidden());  // as believed
  robot_.report = RobotWhereabouts{"shelf3", {}};
  EXPECT_TRUE(commands_.notice_unbidden());
  EXPECT_EQ(beliefs_.state().robot_at, "shelf3");
  const auto events = sink_.all<RobotEvent>();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].command, "unbidden");
  EXPECT_THAT(events[0].detail, HasSubstr("at shelf3 (believed at shelf1)"));
  robot_.report = RobotWhereabouts{"shelf2", {{"right", "soup"}}};
  commands_.take_whereabouts();  // taken whole, not reported
  EXPECT_EQ(beliefs_.state().robot_at, "shelf2");
  EXPECT_EQ(beliefs_.state().holding.at("right"), "soup");
  EXPECT_EQ(sink_.all<RobotEvent>().size(), 1u);
}

}  // namespace
}  // namespace situate
