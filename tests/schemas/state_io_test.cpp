// State files: the paper's state loads against the supermarket, a state survives
// state_to_json and back, and every kind of bad input comes back as an Error naming the
// file and the exact JSON pointer of the fault.
#include "schemas/state_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "schemas/domain_io.hpp"
#include "schemas/json_io.hpp"

namespace situate {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string kDir = std::string(SITUATE_SOURCE_DIR) + "/inference/domains/supermarket/";
const std::string kData = std::string(SITUATE_SOURCE_DIR) + "/tests/schemas/data/";

const Domain& supermarket() {
  static const Domain d = [] {
    auto r = load_domain_file(kDir + "domain.json");
    if (!r) ADD_FAILURE() << r.error().str();
    return r ? *r : Domain{};
  }();
  return d;
}

json paper_state() {
  auto j = read_json_file(kDir + "paper-state.json");
  if (!j) ADD_FAILURE() << j.error().str();
  return j ? *j : json::object();
}

std::string temp_file(const std::string& name, const std::string& content) {
  // The pid keeps two runs of the suite (two build trees) from sharing files.
  std::string path =
      ::testing::TempDir() + "situate_state_io_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

void expect_fault(const json& j, const Domain& domain, const std::string& pointer,
                  const std::string& words) {
  const auto s = parse_state(j, domain, "state.json");
  ASSERT_FALSE(s.ok()) << "expected a fault at " << pointer;
  EXPECT_EQ(s.error().source, "state.json");
  EXPECT_EQ(s.error().pointer, pointer) << s.error().str();
  EXPECT_THAT(s.error().message, HasSubstr(words)) << s.error().str();
}

void expect_fault(const json& j, const std::string& pointer, const std::string& words) {
  expect_fault(j, supermarket(), pointer, words);
}

std::vector<std::string> strs(const std::vector<Term>& terms) {
  std::vector<std::string> out;
  out.reserve(terms.size());
  for (const auto& t : terms) out.push_back(t.str());
  return out;
}

void expect_same(const WorldState& a, const WorldState& b) {
  EXPECT_EQ(a.robot_at, b.robot_at);
  EXPECT_EQ(a.holding, b.holding);
  EXPECT_EQ(a.report, b.report);
  EXPECT_EQ(a.beliefs, b.beliefs);
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    EXPECT_EQ(a.observations[i].at, b.observations[i].at);
    EXPECT_EQ(a.observations[i].seen, b.observations[i].seen);
  }
  EXPECT_EQ(a.requests, b.requests);
  EXPECT_EQ(a.facts, b.facts);
}

// A domain without an observes pattern: `seen` lists facts (the puddle at the door).
Domain without_observes() {
  Domain d = supermarket();
  d.diagnosis.observes.reset();
  return d;
}

// --- Good input -------------------------------------------------------------------------

TEST(StateIo, PaperStateLoads) {
  const auto s = load_state_file(kDir + "paper-state.json", supermarket());
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(s->robot_at, "shelf1");
  EXPECT_TRUE(s->holding.empty());
  ASSERT_EQ(s->report.size(), 4u);
  EXPECT_EQ(s->report[3], (Placement{"biscuits", "shelf3"}));
  EXPECT_TRUE(s->beliefs.empty());
  ASSERT_EQ(s->observations.size(), 1u);
  EXPECT_EQ(s->observations[0].at, "shelf1");
  EXPECT_EQ(strs(s->observations[0].seen), (std::vector<std::string>{"soup", "beer"}));
  EXPECT_EQ(s->requests, (std::vector<std::string>{"soda"}));
  EXPECT_TRUE(s->facts.empty());
}

TEST(StateIo, PaperStateRoundTrips) {
  const auto s = parse_state(paper_state(), supermarket(), "paper-state.json");
  ASSERT_TRUE(s.ok()) << s.error().str();
  const json out = state_to_json(*s);
  const auto back = parse_state(out, supermarket(), "round trip");
  ASSERT_TRUE(back.ok()) << back.error().str() << "\n" << out.dump(2);
  expect_same(*s, *back);
  EXPECT_EQ(state_to_json(*back), out);
}

TEST(StateIo, EveryPartRoundTrips) {
  WorldState s;
  s.robot_at = "warehouse";
  s.holding = {{"left", "soup"}, {"right", "beer"}};
  s.report = {{"soda", "shelf1"}, {"cereal", "shelf2"}};
  s.beliefs = {{"soda", "shelf3"}};
  s.observations.push_back({std::string("shelf3"), {Term("soda"), Term("biscuits")}});
  s.observations.push_back({std::nullopt, {}});
  s.requests = {"soda", "cereal"};
  s.facts = {Term("open", {Term("store")}), Term("price", {Term("soda"), Term("2")})};
  const json j = state_to_json(s);
  EXPECT_EQ(j["robot"]["holding"]["left"], "soup");
  EXPECT_EQ(j["facts"][1], "price(soda,2)");
  EXPECT_FALSE(j["observations"][1].contains("at"));
  const auto back = parse_state(j, supermarket(), "round trip");
  ASSERT_TRUE(back.ok()) << back.error().str() << "\n" << j.dump(2);
  expect_same(s, *back);
}

TEST(StateIo, SeenFactsWithoutAnObservesPattern) {
  const Domain d = without_observes();
  json j = paper_state();
  j["observations"][0]["seen"] = json::array({"puddle(door)", "wet(floor)"});
  const auto s = parse_state(j, d, "state.json");
  ASSERT_TRUE(s.ok()) << s.error().str();
  EXPECT_EQ(strs(s->observations[0].seen),
            (std::vector<std::string>{"puddle(door)", "wet(floor)"}));
  const auto back = parse_state(state_to_json(*s), d, "round trip");
  ASSERT_TRUE(back.ok()) << back.error().str();
  expect_same(*s, *back);
}

// --- Schema faults ----------------------------------------------------------------------

TEST(StateIo, MissingField) {
  json j = paper_state();
  j["robot"].erase("at");
  expect_fault(j, "/robot", "missing required property 'at'");
  j = paper_state();
  j["report"][1].erase("at");
  expect_fault(j, "/report/1", "missing required property 'at'");
}

TEST(StateIo, WrongType) {
  json j = paper_state();
  j["requests"] = "soda";
  expect_fault(j, "/requests", "expected an array, found a string");
  j = paper_state();
  j["robot"]["holding"] = json::object({{"left", 3}});
  expect_fault(j, "/robot/holding/left", "expected a string, found 3");
}

TEST(StateIo, UnknownProperty) {
  json j = paper_state();
  j["observations"][0]["when"] = "now";
  expect_fault(j, "/observations/0/when", "unknown property 'when' (allowed: at, seen)");
}

// --- References -------------------------------------------------------------------------

TEST(StateIo, UnknownLocation) {
  json j = paper_state();
  j["robot"]["at"] = "kitchen";
  expect_fault(j, "/robot/at", "unknown location 'kitchen' in domain 'supermarket'");
  j = paper_state();
  j["report"][1]["at"] = "shelf9";
  expect_fault(j, "/report/1/at", "unknown location 'shelf9'");
  j = paper_state();
  j["observations"][0]["at"] = "roof";
  expect_fault(j, "/observations/0/at", "unknown location 'roof'");
  j = paper_state();
  j["beliefs"] = json::array({{{"item", "soda"}, {"at", "basement"}}});
  expect_fault(j, "/beliefs/0/at", "unknown location 'basement'");
}

TEST(StateIo, UnknownItem) {
  json j = paper_state();
  j["report"][2]["item"] = "milk";
  expect_fault(j, "/report/2/item", "unknown item 'milk'");
  j = paper_state();
  j["requests"] = json::array({"soda", "wine"});
  expect_fault(j, "/requests/1", "unknown item 'wine'");
  j = paper_state();
  j["observations"][0]["seen"][1] = "bear";
  expect_fault(j, "/observations/0/seen/1", "unknown item 'bear'");
  j = paper_state();
  j["robot"]["holding"] = json::object({{"left", "tofu"}});
  expect_fault(j, "/robot/holding/left", "unknown item 'tofu'");
}

TEST(StateIo, UnknownArmAndUnitHeldTwice) {
  json j = paper_state();
  j["robot"]["holding"] = json::object({{"middle", "soda"}});
  expect_fault(j, "/robot/holding/middle", "the robot has no arm 'middle'");
  // Two arms holding "soda" hold two sodas (soda and soda.2); one unit cannot be in both.
  j["robot"]["holding"] = json::object({{"left", "soda.2"}, {"right", "soda.2"}});
  expect_fault(j, "/robot/holding/right", "'soda.2' is already held by arm 'left'");
}

// --- Terms ------------------------------------------------------------------------------

TEST(StateIo, UnparsableFact) {
  json j = paper_state();
  j["facts"] = json::array({"weather(dry)", "weather(dry"});
  expect_fault(j, "/facts/1", "cannot read the term: ',' or ')' was expected");
  j["facts"] = json::array({"weather(W)"});
  expect_fault(j, "/facts/0", "must be ground");
}

TEST(StateIo, UnparsableSeenTermWithoutAnObservesPattern) {
  json j = paper_state();
  j["observations"][0]["seen"] = json::array({"puddle(door)", "wet(,floor)"});
  expect_fault(j, without_observes(), "/observations/0/seen/1", "cannot read the term");
}

// --- Files ------------------------------------------------------------------------------

TEST(StateIo, FixtureWithAnUnknownItem) {
  const std::string path = kData + "unknown-item.state.json";
  const auto s = load_state_file(path, supermarket());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().source, path);
  EXPECT_EQ(s.error().pointer, "/report/1/item");
}

TEST(StateIo, FileFaults) {
  const std::string missing = ::testing::TempDir() + "situate_no_such_state.json";
  auto s = load_state_file(missing, supermarket());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().source, missing);
  EXPECT_THAT(s.error().message, HasSubstr("cannot open the file"));

  s = load_state_file(kData + "empty.json", supermarket());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().source, kData + "empty.json");
  EXPECT_THAT(s.error().message, HasSubstr("empty"));

  const auto bad = temp_file("malformed.json", "{\n  \"robot\": { \"at\": shelf1 }\n}\n");
  s = load_state_file(bad, supermarket());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().source, bad);
  EXPECT_EQ(s.error().pointer, "");
  EXPECT_THAT(s.error().message, HasSubstr("malformed JSON at line 2, column 20"));

  const auto huge = temp_file("huge.json", std::string(kDefaultMaxJsonBytes + 1, ' '));
  s = load_state_file(huge, supermarket());
  std::filesystem::remove(huge);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().source, huge);
  EXPECT_THAT(s.error().message, HasSubstr("too large"));
}

}  // namespace
}  // namespace situate
