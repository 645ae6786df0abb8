// World files: the true world and what the human assistant says he placed.
#include "robot/sim/world.hpp"

#include <gtest/gtest.h>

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
  auto j = nlohmann::json::parse(R"({"report": [{"item": "soda", "at": "shelf1"}, {"item": "caviar", "at": "shelf1"}]})");
  auto w = sim::parse_world(j, d, "w.json");
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().source, "w.json");
  EXPECT_EQ(w.error().pointer, "/report/1/item");
  j = nlohmann::json::parse(R"({"report": [{"item": "soda", "at": "moon"}]})");
  EXPECT_EQ(sim::parse_world(j, d, "w.json").error().pointer, "/report/0/at");
}

}  // namespace
}  // namespace situate
