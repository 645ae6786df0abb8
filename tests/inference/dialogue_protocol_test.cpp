// Recovery protocols as dialogue models (a task of the task file run for a failure's kind) and
// each inference on demand in a situation (diagnose, decide, plan), against a scripted robot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <deque>

#include "inference/task/dialogue_manager.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/json_io.hpp"
#include "schemas/task_io.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// Moves fail with navigation_failed `blocked` times, then succeed; searches see what is asked.
class BlockedRobot : public RobotPort {
 public:
  int blocked = 0;
  std::vector<std::string> said, log;
  RobotResult move(const std::string& to) override {
    log.push_back("move(" + to + ")");
    if (blocked > 0) {
      --blocked;
      return {FailureKind::kNavigationFailed, "the corridor is blocked", ""};
    }
    return {};
  }
  SearchResult search(const std::string& item) override {
    log.push_back("search(" + item + ")");
    SearchResult r;
    r.seen = {item};
    return r;
  }
  RobotResult grasp(const std::string& item) override {
    log.push_back("grasp(" + item + ")");
    return {FailureKind::kNone, "", "right"};
  }
  RobotResult release(const std::string& item) override {
    log.push_back("release(" + item + ")");
    return {};
  }
  RobotResult say(const std::string& text) override {
    said.push_back(text);
    return {};
  }
  RobotResult face(Emotion, double) override { return {}; }
  ListenResult listen() override { return {}; }
};

TaskStructure parse(const json& j) {
  auto t = parse_task_structure(j, "test.json");
  if (!t) throw std::runtime_error(t.error().str());
  return std::move(t).value();
}

// go to shelf1; a navigation failure runs the dialogue model ask_way, which asks for the way
// and ends with retry, or, once told the way is closed, with closed.
json protocol_task(int retries) {
  return json::parse(R"json({
  "name": "protocol", "main": "main",
  "recovery": [ { "on": "navigation_failed", "task": "ask_way", "retries": )json" +
                     std::to_string(retries) + R"json( } ],
  "tasks": [
    { "id": "main", "initial": "go",
      "situations": [
        { "id": "go", "kind": "action", "do": "move(shelf1)",
          "arcs": [ { "expect": "arrived(shelf1)", "next": "there" },
                    { "expect": "closed", "next": "elsewhere" } ] },
        { "id": "there", "kind": "final", "result": "there" },
        { "id": "elsewhere", "kind": "final", "result": "elsewhere" } ] },
    { "id": "ask_way", "in": ["Command"], "initial": "ask",
      "situations": [
        { "id": "ask", "kind": "speech", "do": "say(please_clear_the_way_for(Command))",
          "arcs": [ { "expect": "said", "next": "again" } ] },
        { "id": "again", "kind": "final", "result": "retry" } ] } ] })json");
}

TEST(RecoveryProtocolTask, TheDialogueModelRunsThenTheCommandAgain) {
  const Domain domain = testing::shipped_domain("supermarket");
  const TaskStructure t = parse(protocol_task(2));
  BlockedRobot robot;
  robot.blocked = 2;
  RecordingSink sink;
  DialogueManager dm(domain, t, robot, sink, WorldState{});
  ASSERT_EQ(dm.run(50), DmStatus::kFinished) << dm.error();
  EXPECT_THAT(dm.where().reason, HasSubstr("there"));
  EXPECT_EQ(robot.log, (std::vector<std::string>{"move(shelf1)", "move(shelf1)", "move(shelf1)"}));
  EXPECT_EQ(robot.said, (std::vector<std::string>{"Please clear the way for move shelf 1.",
                                                  "Please clear the way for move shelf 1."}));
  std::vector<std::string> path;
  for (const auto& s : sink.all<SituationEvent>()) path.push_back(s.task + "/" + s.situation);
  EXPECT_EQ(path, (std::vector<std::string>{"main/go", "ask_way/ask", "ask_way/again",
                                            "ask_way/ask", "ask_way/again", "main/there"}));
  EXPECT_TRUE(sink.all<CycleEvent>().empty());
}

TEST(RecoveryProtocolTask, PastItsRetriesTheFailureGoesOn) {
  const Domain domain = testing::shipped_domain("supermarket");
  json j = protocol_task(1);
  // The model now ends with what it found out: the way is closed, an event the situation expects.
  j["tasks"][1]["situations"][1]["result"] = "closed";
  const TaskStructure t = parse(j);
  BlockedRobot robot;
  robot.blocked = 5;
  RecordingSink sink;
  DialogueManager dm(domain, t, robot, sink, WorldState{});
  ASSERT_EQ(dm.run(50), DmStatus::kFinished) << dm.error();
  EXPECT_THAT(dm.where().reason, HasSubstr("elsewhere"));
  EXPECT_EQ(robot.log.size(), 1u);  // no retry: the model's result is the event
}

TEST(RecoveryProtocolTask, AProtocolNamesATaskOfTheFile) {
  json j = protocol_task(1);
  j["recovery"][0]["task"] = "nowhere";
  auto t = parse_task_structure(j, "test.json");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().pointer, "/recovery/0/task");
  j = protocol_task(1);
  j["recovery"][0]["do"] = json::array({"say(hello)"});
  t = parse_task_structure(j, "test.json");
  ASSERT_FALSE(t);
  EXPECT_THAT(t.error().message, HasSubstr("not both"));
}

// diagnose, decide and plan one after the other in situations of the task: each result is the
// event, bound by the expectation to the task's variables.
TEST(InferenceOnDemand, DiagnoseDecideAndPlanInSituations) {
  const Domain domain = testing::shipped_domain("supermarket");
  const TaskStructure t = parse(json::parse(R"json({
  "name": "on-demand", "main": "main",
  "tasks": [
    { "id": "main", "locals": ["D", "G", "A"], "initial": "why",
      "situations": [
        { "id": "why", "kind": "inference", "do": "diagnose",
          "arcs": [ { "expect": "diagnosed(E)", "do": ["set(D,E)"], "next": "what" } ] },
        { "id": "what", "kind": "inference", "do": "decide",
          "arcs": [ { "expect": "decided(Gs)", "do": ["set(G,Gs)"], "next": "how" } ] },
        { "id": "how", "kind": "inference", "do": "plan",
          "arcs": [ { "expect": "achieved(Done)", "do": ["set(A,Done)"], "next": "end" } ] },
        { "id": "end", "kind": "final", "result": "result(D,G,A)" } ] } ] })json"));
  BlockedRobot robot;
  RecordingSink sink;
  WorldState state = testing::shipped_state("supermarket", "paper-state.json", domain);
  // What the robot believes once it has looked at shelf1 (as its own search would leave it).
  state.beliefs = {{"beer", "shelf1"}, {"soup", "shelf1"}, {"biscuits", "shelf3"}};
  DialogueManager dm(domain, t, robot, sink, state);
  ASSERT_EQ(dm.run(60), DmStatus::kFinished) << dm.error();
  const std::string reason = dm.where().reason;
  EXPECT_THAT(
      reason,
      HasSubstr("explanation(move(shelf3),place(biscuits),move(shelf2),misplace(soda),move(shelf1),"
                "place(beer),misplace(soup))"));
  EXPECT_THAT(reason, HasSubstr("goals(rearrange(soup,shelf2),bring(soda,shelf2))"));
  EXPECT_EQ(robot.log,
            (std::vector<std::string>{"move(shelf1)", "search(soup)", "grasp(soup)", "move(shelf2)",
                                      "release(soup)", "search(soda)", "grasp(soda)",
                                      "move(customer)", "release(soda)"}));
  EXPECT_EQ(dm.total_cycles(), 1);  // the diagnosis; decide and plan are no cycles of their own
}

}  // namespace
}  // namespace situate

namespace situate {
namespace {

// A primitive says what a kind of failure means for it: the event the task then sees.
TEST(FailureEvents, APrimitivesFailureMeansWhatTheDomainSays) {
  auto j = read_json_file(testing::source_path("inference/domains/supermarket/domain.json"));
  ASSERT_TRUE(j);
  (*j)["planning"]["primitives"][1]["on_failure"] = {{"not_found", "missing(I,L)"}};
  auto domain = parse_domain(*j, "domain.json");
  ASSERT_TRUE(domain) << domain.error().str();
  const TaskStructure t = parse(json::parse(R"json({
  "name": "look", "main": "main",
  "tasks": [
    { "id": "main", "initial": "look",
      "situations": [
        { "id": "look", "kind": "perception", "do": "search(soda)",
          "arcs": [ { "expect": "seen(soda,_)", "next": "found" },
                    { "expect": "missing(soda,Where)", "do": ["say(not_at(Where))"], "next": "gone" } ] },
        { "id": "found", "kind": "final", "result": "found" },
        { "id": "gone", "kind": "final", "result": "gone" } ] } ] })json"));
  class Blind : public BlockedRobot {
    SearchResult search(const std::string&) override {
      SearchResult r;
      r.seen = {"beer"};
      r.failure = FailureKind::kNotFound;
      return r;
    }
  } robot;
  RecordingSink sink;
  WorldState state;
  state.robot_at = "shelf1";
  DialogueManager dm(*domain, t, robot, sink, state);
  ASSERT_EQ(dm.run(20), DmStatus::kFinished) << dm.error();
  EXPECT_THAT(dm.where().reason, HasSubstr("gone"));
  EXPECT_EQ(robot.said, (std::vector<std::string>{"Not at shelf 1."}));
  EXPECT_TRUE(sink.all<CycleEvent>().empty());

  (*j)["planning"]["primitives"][1]["on_failure"] = {{"fell_over", "missing(I,L)"}};
  auto bad = parse_domain(*j, "domain.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().pointer, "/planning/primitives/1/on_failure/fell_over");
}

}  // namespace
}  // namespace situate
