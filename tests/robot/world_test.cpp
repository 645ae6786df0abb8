// World files: the true world and what the human assistant says he placed.
#include "robot/sim/world.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

TEST(WorldFile, ThePapersWorldCarriesTheAssistantsReport) {
  const Domain d = testing::shipped_domain("supermarket");
  auto w = sim::load_world_file(testing::source_path("robot/sim/worlds/paper.json"), d);
  ASSERT_TRUE(w) << w.error().str();
  ASSERT_EQ(w->report.size(), 4u);
  EXPECT_EQ(w->report[0], (Placement{"soda", "shelf1"}));
  EXPECT_EQ(w->report[3], (Placement{"biscuits", "shelf3"}));
  EXPECT_EQ(w->contents.at("shelf3"), (std::vector<std::string>{"soda", "biscuits"}));
}

TEST(WorldFile, AReportOfAnUnknownItemIsRefusedWithItsPointer) {
  const Domain d = testing::shipped_domain("supermarket");
  auto j = nlohmann::json::parse(
      R"({"report": [{"item": "soda", "at": "shelf1"}, {"item": "caviar", "at": "shelf1"}]})");
  auto w = sim::parse_world(j, d, "w.json");
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().source, "w.json");
  EXPECT_EQ(w.error().pointer, "/report/1/item");
  j = nlohmann::json::parse(R"({"report": [{"item": "soda", "at": "moon"}]})");
  EXPECT_EQ(sim::parse_world(j, d, "w.json").error().pointer, "/report/0/at");
}

// The domain each shipped world belongs to, by its file name.
std::string domain_of(const std::string& world) {
  if (world.rfind("puddle", 0) == 0) return "puddle";
  if (world.rfind("ward", 0) == 0) return "ward";
  return "supermarket";
}

TEST(WorldSchema, EveryShippedWorldValidatesAndLoads) {
  int seen = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(testing::source_path("robot/sim/worlds"))) {
    if (e.path().extension() != ".json") continue;
    ++seen;
    const std::string name = e.path().filename().string();
    auto j = read_json_file(e.path().string());
    ASSERT_TRUE(j) << j.error().str();
    const auto fault = validate(*j, schemas::world_schema_json, name);
    EXPECT_FALSE(fault) << fault->str();
    const Domain d = testing::shipped_domain(domain_of(name));
    auto w = sim::load_world_file(e.path().string(), d);
    EXPECT_TRUE(w) << w.error().str();
  }
  EXPECT_EQ(seen, 6);
}

TEST(WorldSchema, FaultsAreRefusedWithTheirPointer) {
  const Domain d = testing::shipped_domain("supermarket");
  auto base = read_json_file(testing::source_path("robot/sim/worlds/paper.json"));
  ASSERT_TRUE(base) << base.error().str();
  const auto expect_fault = [&](const std::string& at, const nlohmann::json& value,
                                const std::string& pointer, const std::string& message) {
    nlohmann::json j = *base;
    j[nlohmann::json::json_pointer(at)] = value;
    auto w = sim::parse_world(j, d, "paper.json");
    ASSERT_FALSE(w) << at;
    EXPECT_EQ(w.error().source, "paper.json");
    EXPECT_EQ(w.error().pointer, pointer);
    EXPECT_EQ(w.error().message, message);
  };
  expect_fault("/seed", -1, "/seed", "must be at least 0, found -1");
  expect_fault("/seed", "7", "/seed", "expected an integer, found a string");
  expect_fault("/outcomes", "random", "/outcomes",
               R"(must be "certain" or "seeded", found "random")");
  expect_fault("/robot/at", 3, "/robot/at", "expected a string, found 3");
  expect_fault("/robot", "customer", "/robot", "expected an object, found a string");
  expect_fault("/contents/shelf1", "soup", "/contents/shelf1", "expected an array, found a string");
  expect_fault("/contents/shelf1/0", 1, "/contents/shelf1/0",
               "expected a string or an object, found 1");
  expect_fault("/contents/shelf1/0", {{"item", "soda"}, {"count", -2}}, "/contents/shelf1/0/count",
               "must be at least 0, found -2");
  expect_fault("/contents/shelf1/0", {{"item", "soda"}}, "/contents/shelf1/0",
               "missing required property 'count'");
  // The world holds products; units are the beliefs' names.
  expect_fault("/contents/shelf1/0", "soda.2", "/contents/shelf1/0",
               "the world holds products: 'soda.2' names a unit of soda (the robot's beliefs name "
               "units; the world "
               "has soda once per unit, or with a count)");
  expect_fault("/report/0/item", nullptr, "/report/0/item", "expected a string, found null");
  expect_fault("/facts", {1}, "/facts/0", "expected a string, found 1");
  expect_fault("/robotz", {{"at", "customer"}}, "/robotz",
               "unknown property 'robotz' (allowed: contents, description, facts, known, outcomes, "
               "report, robot, robots, seed)");
  // A fleet's robots: each {at: LOCATION}, a location the domain knows.
  expect_fault("/robots", {{"a", "customer"}}, "/robots/a", "expected an object, found a string");
  expect_fault("/robots", {{"a", {{"at", "moon"}}}}, "/robots/a/at", "unknown location 'moon'");
  nlohmann::json j = *base;
  j["report"][0].erase("at");
  auto w = sim::parse_world(j, d, "paper.json");
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().pointer, "/report/0");
  EXPECT_EQ(w.error().message, "missing required property 'at'");
  // What only the domain can tell stays the reader's: an unknown id, an item in two places.
  expect_fault("/contents/shelf1/0", "caviar", "/contents/shelf1/0", "unknown item 'caviar'");
  expect_fault("/contents/moon", nlohmann::json::array(), "/contents/moon",
               "unknown location 'moon'");
}

// The schema's top-level keys are exactly the reader's, and it refuses any other.
TEST(WorldSchema, KeysAreExactlyTheKeysTheReaderAccepts) {
  const auto schema = nlohmann::json::parse(schemas::world_schema_json);
  std::set<std::string> keys;
  for (const auto& [k, unused] : schema.at("properties").items()) keys.insert(k);
  EXPECT_EQ(keys, sim::world_keys());
  EXPECT_EQ(schema.value("additionalProperties", true), false);
}

}  // namespace
}  // namespace situate
