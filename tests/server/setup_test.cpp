// A domain, task and world that do not fit each other are refused before anything starts, with
// the file and the JSON pointer of the fault (the issue's case: the puddle domain with the
// supermarket's task and world).
#include "server/setup.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace situate::server {
namespace {

using ::testing::HasSubstr;

std::string src(const std::string& rel) {
  return std::string(SITUATE_SOURCE_DIR) + "/" + rel;
}

TEST(Setup, TheShippedRunsFit) {
  EXPECT_TRUE(load_setup(src("inference/domains/supermarket/domain.json"),
                         src("inference/domains/supermarket/task.json"),
                         src("robot/sim/worlds/paper.json")));
  auto puddle =
      load_setup(src("inference/domains/puddle/domain.json"),
                 src("inference/domains/puddle/task.json"), src("robot/sim/worlds/puddle.json"));
  ASSERT_TRUE(puddle) << puddle.error().str();
  EXPECT_EQ(puddle->world.known.size(), 1u);
}

TEST(Setup, ATaskTheDomainCannotPerformIsRefused) {
  auto s = load_setup(src("inference/domains/puddle/domain.json"),
                      src("inference/domains/supermarket/task.json"),
                      src("robot/sim/worlds/puddle.json"));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().source, src("inference/domains/supermarket/task.json"));
  EXPECT_THAT(s.error().pointer, HasSubstr("/do"));
  EXPECT_THAT(s.error().message, HasSubstr("puddle"));
}

TEST(Setup, AWorldOfAnotherDomainIsRefused) {
  auto s =
      load_setup(src("inference/domains/puddle/domain.json"),
                 src("inference/domains/puddle/task.json"), src("robot/sim/worlds/paper.json"));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().source, src("robot/sim/worlds/paper.json"));
  EXPECT_THAT(s.error().message, HasSubstr("unknown location 'customer'"));
}

TEST(Setup, AWorldFactTheDomainCannotExpressIsRefused) {
  const std::string path =
      ::testing::TempDir() + "situate_setup_" + std::to_string(::getpid()) + ".json";
  std::ofstream(path)
      << R"J({"robot": {"at": "street"}, "facts": ["puddle(door)", "flooded(street,deep)"]})J";
  auto s = load_setup(src("inference/domains/puddle/domain.json"),
                      src("inference/domains/puddle/task.json"), path);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().pointer, "/facts/1");
  EXPECT_THAT(s.error().message, HasSubstr("cannot express 'flooded(street,deep)'"));
  std::ofstream(path) << R"J({"facts": ["puddle(P)"]})J";
  auto v = load_setup(src("inference/domains/puddle/domain.json"),
                      src("inference/domains/puddle/task.json"), path);
  ASSERT_FALSE(v);
  EXPECT_THAT(v.error().message, HasSubstr("ground"));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace situate::server
