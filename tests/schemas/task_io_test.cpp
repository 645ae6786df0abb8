// Task-structure files: the shipped supermarket task loads, and malformed structures are
// refused with the file and the JSON pointer of the fault. Each bad input is the shipped
// file (or a small task) with one thing broken.
#include "schemas/task_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "schemas/json_io.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string kTask = testing::source_path("inference/domains/supermarket/task.json");

json shipped() {
  auto j = read_json_file(kTask);
  if (!j) ADD_FAILURE() << j.error().str();
  return j ? *j : json::object();
}

// The index of a task / situation by id in the shipped file, so the tests say what they break.
std::size_t task_index(const json& j, const std::string& id) {
  for (std::size_t i = 0; i < j["tasks"].size(); ++i)
    if (j["tasks"][i]["id"] == id) return i;
  ADD_FAILURE() << "no task " << id;
  return 0;
}
std::size_t situation_index(const json& j, std::size_t t, const std::string& id) {
  const json& list = j["tasks"][t]["situations"];
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i]["id"] == id) return i;
  ADD_FAILURE() << "no situation " << id;
  return 0;
}

void expect_fault(const json& j, const std::string& pointer, const std::string& words) {
  const auto t = parse_task_structure(j, "task.json");
  ASSERT_FALSE(t.ok()) << "expected a fault at " << pointer;
  EXPECT_EQ(t.error().source, "task.json");
  EXPECT_EQ(t.error().pointer, pointer) << t.error().str();
  EXPECT_THAT(t.error().message, HasSubstr(words)) << t.error().str();
}

TEST(TaskIo, ShippedSupermarketTaskLoads) {
  const auto t = load_task_file(kTask);
  ASSERT_TRUE(t.ok()) << t.error().str();
  EXPECT_EQ(t->main, "serve");
  EXPECT_EQ(t->max_cycles, 4);
  const TaskDef* fetch = t->task("fetch_item");
  ASSERT_NE(fetch, nullptr);
  EXPECT_EQ(fetch->in, (std::vector<std::string>{"Item"}));
  const Situation* look = fetch->situation("look");
  ASSERT_NE(look, nullptr);
  EXPECT_EQ(look->kind, SituationKind::kPerception);
  EXPECT_EQ(look->command->str(), "search(Item)");
  EXPECT_EQ(look->arcs.at(0).expectation.pattern.str(), "seen(Item,_)");
  const Situation* hand = fetch->situation("hand");
  ASSERT_TRUE(hand->arcs.at(0).expectation.emotive.has_value());
  EXPECT_EQ(hand->arcs[0].expectation.emotive->emotion, Emotion::kHappy);
  // Every failure kind the issue names has its protocol.
  for (const FailureKind& k : {FailureKind::kNotFound, FailureKind::kNotGrasped,
                               FailureKind::kNavigationFailed, FailureKind::kNothingSeen})
    EXPECT_NE(t->protocol(k), nullptr) << to_string(k);
  EXPECT_EQ(t->protocol(FailureKind::kNotGrasped)->retries, 2);
  // Restocking embeds its own sub-task, and serve embeds fetch_item with one argument.
  EXPECT_EQ(t->task("serve")->situation("fetch")->in.at(0).str(), "Item");
  EXPECT_NE(t->task("restock_shelves"), nullptr);
}

TEST(TaskIo, ArcToAnUnknownSituationIsRefused) {
  json j = shipped();
  const auto t = task_index(j, "fetch_item");
  const auto s = situation_index(j, t, "go");
  j["tasks"][t]["situations"][s]["arcs"][0]["next"] = "nowhere";
  expect_fault(j,
               "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/arcs/0/next",
               "unknown situation 'nowhere'");
}

TEST(TaskIo, UnknownInitialSituationIsRefused) {
  json j = shipped();
  const auto t = task_index(j, "fetch_item");
  j["tasks"][t]["initial"] = "lookup";
  expect_fault(j, "/tasks/" + std::to_string(t) + "/initial", "unknown situation 'lookup'");
}

TEST(TaskIo, UnreachableFinalSituationIsRefused) {
  json j = shipped();
  const auto t = task_index(j, "fetch_item");
  // The only way to the final `unknown` is the second arc of `locate`: take it away.
  const auto s = situation_index(j, t, "locate");
  j["tasks"][t]["situations"][s]["arcs"].erase(1);
  const auto f = situation_index(j, t, "unknown");
  expect_fault(j, "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(f),
               "unreachable final situation 'unknown'");
}

TEST(TaskIo, UnboundVariableInAnArcsActionsIsRefused) {
  json j = shipped();
  const auto t = task_index(j, "serve");
  const auto s = situation_index(j, t, "wait");
  // `Shelf` is bound by nothing in serve's wait arc (request(I)).
  j["tasks"][t]["situations"][s]["arcs"][0]["do"].push_back("say(going_to(Shelf))");
  expect_fault(j,
               "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/arcs/0/do/3",
               "unbound variable 'Shelf'");
}

TEST(TaskIo, UnboundVariableInACommandIsRefused) {
  json j = shipped();
  const auto t = task_index(j, "fetch_item");
  const auto s = situation_index(j, t, "carry");
  j["tasks"][t]["situations"][s]["do"] = "move(Destination)";
  expect_fault(j, "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/do",
               "unbound variable 'Destination'");
}

TEST(TaskIo, SituationWithoutArcsIsAnArcToNowhere) {
  json j = shipped();
  const auto t = task_index(j, "fetch_item");
  const auto s = situation_index(j, t, "take");
  j["tasks"][t]["situations"][s]["arcs"] = json::array();
  expect_fault(j, "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/arcs",
               "arc to nowhere");
}

TEST(TaskIo, ArcWithoutNextIsRefusedByTheSchema) {
  json j = shipped();
  const auto t = task_index(j, "fetch_item");
  const auto s = situation_index(j, t, "take");
  j["tasks"][t]["situations"][s]["arcs"][0].erase("next");
  const auto r = parse_task_structure(j, "task.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().pointer,
              HasSubstr("/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s)));
}

TEST(TaskIo, UnknownKindIsRefusedByTheSchema) {
  json j = shipped();
  j["tasks"][0]["situations"][0]["kind"] = "dance";
  const auto r = parse_task_structure(j, "task.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().pointer, "/tasks/0/situations/0/kind") << r.error().str();
}

TEST(TaskIo, UnreadableTermNamesItsPointer) {
  json j = shipped();
  const auto t = task_index(j, "fetch_item");
  const auto s = situation_index(j, t, "look");
  j["tasks"][t]["situations"][s]["arcs"][0]["expect"] = "seen(Item,";
  expect_fault(
      j, "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/arcs/0/expect",
      "cannot read the term");
}

TEST(TaskIo, UnknownSubTaskAndWrongArgumentCountAreRefused) {
  json j = shipped();
  const auto t = task_index(j, "serve");
  const auto s = situation_index(j, t, "fetch");
  json k = j;
  k["tasks"][t]["situations"][s]["task"] = "fly";
  expect_fault(k, "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/task",
               "unknown task 'fly'");
  j["tasks"][t]["situations"][s]["in"] = json::array();
  expect_fault(j, "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/in",
               "takes 1 arguments");
}

TEST(TaskIo, UnknownActionAndMissingFinalAreRefused) {
  json j = shipped();
  const auto t = task_index(j, "restock_shelves");
  const auto s = situation_index(j, t, "go");
  json k = j;
  k["tasks"][t]["situations"][s]["arcs"][0]["do"] = json::array({"teleport(warehouse)"});
  expect_fault(k,
               "/tasks/" + std::to_string(t) + "/situations/" + std::to_string(s) + "/arcs/0/do/0",
               "unknown action");
  const auto d = situation_index(j, t, "done");
  j["tasks"][t]["situations"][d]["kind"] = "speech";
  j["tasks"][t]["situations"][d]["do"] = "say(done)";
  j["tasks"][t]["situations"][d].erase("result");
  j["tasks"][t]["situations"][d]["arcs"] = json::array({json{{"expect", "said"}, {"next", "go"}}});
  expect_fault(j, "/tasks/" + std::to_string(t) + "/situations", "no final situation");
}

TEST(TaskIo, MissingFileIsAnError) {
  const auto r = load_task_file("/nonexistent/task.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().str(), HasSubstr("/nonexistent/task.json"));
}

}  // namespace
}  // namespace situate
