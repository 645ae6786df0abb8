// The dialogue manager on small task structures against a scripted robot: embedded sub-tasks
// with arguments in and out, where it is and why, unexpected input, the step budget.
#include "inference/task/dialogue_manager.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <deque>

#include "schemas/task_io.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using nlohmann::json;

// Every command succeeds; listen() hands out what was queued.
class ScriptedRobot : public RobotPort {
 public:
  std::deque<Term> heard;
  std::vector<std::string> said;
  RobotResult move(const std::string&) override { return {}; }
  SearchResult search(const std::string& item) override {
    SearchResult r;
    r.seen = {item};
    return r;
  }
  RobotResult grasp(const std::string&) override { return {FailureKind::kNone, "", "right"}; }
  RobotResult release(const std::string&) override { return {}; }
  RobotResult say(const std::string& text) override {
    said.push_back(text);
    return {};
  }
  RobotResult face(Emotion, double) override { return {}; }
  ListenResult listen() override {
    if (heard.empty()) return {};
    ListenResult r{true, {heard.front(), ""}};
    heard.pop_front();
    return r;
  }
};

TaskStructure parse(const json& j) {
  auto t = parse_task_structure(j, "test.json");
  if (!t) throw std::runtime_error(t.error().str());
  return std::move(t).value();
}

// main: listen for ask(X), embed echo(X) -> Y, end with got(Y).
const json kEcho = json::parse(R"json({
  "name": "echo", "main": "main",
  "tasks": [
    { "id": "main", "locals": ["X", "Y"], "initial": "listen",
      "situations": [
        { "id": "listen", "kind": "listening",
          "arcs": [ { "expect": "ask(A)", "do": ["set(X,A)"], "next": "call" } ] },
        { "id": "call", "kind": "embedded", "task": "echo", "in": ["X"], "out": ["Y"],
          "arcs": [ { "expect": "echoed", "next": "end", "emotion": "happy", "intensity": 0.9 } ] },
        { "id": "end", "kind": "final", "result": "got(Y)" } ] },
    { "id": "echo", "in": ["A"], "out": ["B"], "initial": "speak",
      "situations": [
        { "id": "speak", "kind": "speech", "do": "say(A)",
          "arcs": [ { "expect": "said", "do": ["set(B,reply(A))"], "next": "done" } ] },
        { "id": "done", "kind": "final", "result": "echoed" } ] } ] })json");

class DialogueManagerTest : public ::testing::Test {
 protected:
  Domain domain_ = testing::shipped_domain("supermarket");
  ScriptedRobot robot_;
  RecordingSink sink_;
};

TEST_F(DialogueManagerTest, EmbeddedTasksTakeArgumentsInAndOut) {
  const TaskStructure t = parse(kEcho);
  DialogueManager dm(domain_, t, robot_, sink_, WorldState{});
  EXPECT_EQ(dm.run(20), DmStatus::kWaitingForInput);
  EXPECT_EQ(dm.where().mode, "input");
  robot_.heard.push_back(parse_term("ask(hello)").value());
  EXPECT_EQ(dm.run(20), DmStatus::kFinished) << dm.error();
  EXPECT_EQ(robot_.said, (std::vector<std::string>{"Hello."}));  // say(hello), as a sentence
  std::vector<std::string> path;
  for (const auto& s : sink_.all<SituationEvent>())
    path.push_back(s.task + "/" + s.situation + "@" + std::to_string(s.depth));
  EXPECT_EQ(path, (std::vector<std::string>{"main/listen@0", "main/call@0", "echo/speak@1",
                                            "echo/done@1", "main/end@0"}));
  EXPECT_THAT(dm.where().reason, ::testing::HasSubstr("got(reply(hello))"));  // Y came out of echo
  EXPECT_EQ(dm.where().mode, "finished");
  const auto emotions = sink_.all<EmotionChange>();
  ASSERT_EQ(emotions.size(), 1u);
  EXPECT_EQ(emotions[0].to, Emotion::kHappy);
  EXPECT_THAT(emotions[0].reason, ::testing::HasSubstr("echoed"));
}

TEST_F(DialogueManagerTest, ItSaysWhereItIsAndWhy) {
  const TaskStructure t = parse(kEcho);
  DialogueManager dm(domain_, t, robot_, sink_, WorldState{});
  robot_.heard.push_back(parse_term("ask(hi)").value());
  dm.step();  // listen: the arc to call
  WhereReport w = dm.where();
  EXPECT_EQ(w.situation, "call");
  EXPECT_EQ(w.stack, (std::vector<std::string>{"main"}));
  EXPECT_THAT(w.reason, ::testing::HasSubstr("ask(A) met by ask(hi)"));
  dm.step();  // embed echo
  w = dm.where();
  EXPECT_EQ(w.task, "echo");
  EXPECT_EQ(w.situation, "speak");
  EXPECT_EQ(w.stack, (std::vector<std::string>{"main", "echo"}));
  EXPECT_EQ(w.mode, "task");
  EXPECT_EQ(w.cycle, 0);
}

// What people asked through the inbox is heard before what the robot heard, and the order it
// starts keeps its typed id.
class QueuedInbox : public Inbox {
 public:
  std::deque<InputEvent> asked;
  std::optional<InputEvent> next() override {
    if (asked.empty()) return std::nullopt;
    InputEvent e = std::move(asked.front());
    asked.pop_front();
    return e;
  }
};

TEST_F(DialogueManagerTest, TheInboxIsHeardBeforeTheRobot) {
  const TaskStructure t = parse(kEcho);
  QueuedInbox inbox;
  DialogueOptions options;
  options.inbox = &inbox;
  DialogueManager dm(domain_, t, robot_, sink_, WorldState{}, options);
  robot_.heard.push_back(parse_term("ask(robot)").value());
  inbox.asked.push_back({parse_term("ask(kiosk)").value(), OrderId::stored(7)});
  dm.step();
  EXPECT_THAT(dm.where().reason, ::testing::HasSubstr("met by ask(kiosk)"));
  EXPECT_EQ(dm.current_order().order_id.number(), std::optional<std::int64_t>(7));
  EXPECT_EQ(robot_.heard.size(), 1u);  // the robot's own input waits for the next listening
  EXPECT_TRUE(inbox.asked.empty());
}

// A label a robot gave an order is never taken for the store's number.
TEST(OrderIdTest, LabelsAndStoredNumbersStayApart) {
  EXPECT_TRUE(OrderId().empty());
  EXPECT_TRUE(OrderId("").empty());
  EXPECT_EQ(OrderId("12").number(), std::nullopt);
  EXPECT_EQ(OrderId::stored(12).number(), std::optional<std::int64_t>(12));
  EXPECT_EQ(OrderId::stored(12).str(), "12");
  EXPECT_EQ(OrderId("order-1").str(), "order-1");
  EXPECT_NE(OrderId("12"), OrderId::stored(12));
}

TEST_F(DialogueManagerTest, UnexpectedInputSurprisesButKeepsListening) {
  const TaskStructure t = parse(kEcho);
  DialogueManager dm(domain_, t, robot_, sink_, WorldState{});
  robot_.heard.push_back(Term("hello"));
  EXPECT_EQ(dm.run(20), DmStatus::kWaitingForInput);
  EXPECT_EQ(dm.where().situation, "listen");
  ASSERT_EQ(sink_.all<EmotionChange>().size(), 1u);
  EXPECT_EQ(sink_.all<EmotionChange>()[0].to, Emotion::kSurprise);
  EXPECT_TRUE(sink_.all<CycleEvent>().empty());
  EXPECT_THAT(robot_.said, ::testing::Contains(::testing::HasSubstr("did not understand")));
}

TEST_F(DialogueManagerTest, TheStepBudgetStopsATaskThatNeverEnds) {
  json j = kEcho;
  // echo's speak says again and again; its final is reachable only on another event.
  j["tasks"][1]["situations"][0]["arcs"] = json::array(
      {json{{"expect", "said"}, {"next", "speak"}}, json{{"expect", "stop"}, {"next", "done"}}});
  const TaskStructure t = parse(j);
  DialogueManager dm(domain_, t, robot_, sink_, WorldState{});
  robot_.heard.push_back(parse_term("ask(again)").value());
  EXPECT_EQ(dm.run(50), DmStatus::kRunning);
  EXPECT_EQ(dm.steps(), 50u);
  EXPECT_EQ(dm.where().situation, "speak");
}

TEST_F(DialogueManagerTest, HelpAnswersAreChecked) {
  const TaskStructure t = parse(kEcho);
  DialogueManager dm(domain_, t, robot_, sink_, WorldState{});
  EXPECT_FALSE(dm.answer_help(1, Term("give_up")).ok());  // nothing pending
  EXPECT_FALSE(dm.pending_help().has_value());
}

TEST(TaskStructureCheck, ProgrammaticStructuresAreCheckedToo) {
  TaskStructure t;
  t.main = "main";
  TaskDef m;
  m.id = "main";
  m.initial = "a";
  Situation a;
  a.id = "a";
  a.kind = SituationKind::kSpeech;
  a.command = parse_term("say(X)").value();
  Arc arc;
  arc.expectation.pattern = Term("said");
  arc.next = "end";
  a.arcs.push_back(arc);
  Situation end;
  end.id = "end";
  end.kind = SituationKind::kFinal;
  m.situations = {a, end};
  t.tasks = {m};
  const auto e = check_task_structure(t, "built");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->pointer, "/tasks/0/situations/0/do");
  EXPECT_THAT(e->message, ::testing::HasSubstr("unbound variable 'X'"));
  t.tasks[0].locals = {"X"};
  EXPECT_FALSE(check_task_structure(t, "built").has_value());
}

}  // namespace
}  // namespace situate
