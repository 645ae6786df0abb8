// Several simulated robots in one world (robot/sim/truth.hpp): what one takes no other sees,
// in one process (LocalTruth) and across processes (TruthFile), where the file lock keeps two
// robots' changes from overwriting each other and a robot killed with a unit in its arm leaves
// it there for its restart to find.
#include "robot/sim/truth.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <memory>

#include "robot/sim/world.hpp"
#include "tests/support/paths.hpp"

namespace situate::sim {
namespace {

class TruthTest : public ::testing::Test {
 protected:
  TruthTest() : domain_(testing::shipped_domain("supermarket")) {
    spec_.contents["shelf1"] = {"soda"};
    spec_.contents["shelf2"] = {"beer"};
    spec_.robots_at = {{"a", "shelf1"}, {"b", "shelf1"}};
    dir_ = std::filesystem::temp_directory_path() /
           ("situate-truth-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TruthTest() override { std::filesystem::remove_all(dir_); }

  std::shared_ptr<TruthFile> open_file() {
    auto f = TruthFile::open((dir_ / "truth.json").string(), initial_truth(domain_, spec_));
    if (!f) throw std::runtime_error(f.error().str());
    return std::shared_ptr<TruthFile>(std::move(f).value());
  }

  Domain domain_;
  WorldSpec spec_;
  std::filesystem::path dir_;
};

TEST_F(TruthTest, WhatOneRobotTakesNoOtherFinds) {
  auto truth = std::make_shared<LocalTruth>(initial_truth(domain_, spec_));
  SimWorld a(domain_, spec_, truth, "a"), b(domain_, spec_, truth, "b");
  EXPECT_EQ(a.robot_at(), "shelf1");
  EXPECT_EQ(b.robot_at(), "shelf1");
  EXPECT_TRUE(b.search("soda").ok());  // both see the one soda
  ASSERT_TRUE(a.grasp("soda").ok());
  EXPECT_EQ(b.grasp("soda").failure, FailureKind::kNotGrasped);
  EXPECT_EQ(b.search("soda").failure, FailureKind::kNothingSeen);
  EXPECT_EQ(a.holding().begin()->second, "soda");
  EXPECT_TRUE(b.holding().empty());

  // One robot's move is its own; what it hands over has left the world for all.
  ASSERT_TRUE(a.move("customer").ok());
  EXPECT_EQ(b.robot_at(), "shelf1");
  ASSERT_TRUE(a.release("soda").ok());
  EXPECT_EQ(b.handed_over().at("soda"), 1);
  EXPECT_EQ(b.truth().bodies.size(), 2u);
}

TEST_F(TruthTest, ARobotNotNamedInTheWorldStartsWhereItsRobotDoes) {
  spec_.robot_at = "shelf2";
  auto truth = std::make_shared<LocalTruth>(initial_truth(domain_, spec_));
  SimWorld c(domain_, spec_, truth, "c");
  EXPECT_EQ(c.robot_at(), "shelf2");
  SimWorld alone(domain_, spec_);  // the one robot of today, in a truth of its own
  EXPECT_EQ(alone.name(), kDefaultRobot);
  EXPECT_EQ(alone.robot_at(), "shelf2");
}

TEST_F(TruthTest, TheFileRoundTripsAndABadOneSaysWhere) {
  Truth t = initial_truth(domain_, spec_);
  t.bodies["a"] = Body{"shelf1", {{"right", "soda"}}};
  t.handed_over["beer"] = 2;
  auto back = truth_from_json(to_json(t), "t.json");
  ASSERT_TRUE(back) << back.error().str();
  EXPECT_EQ(*back, t);
  auto bad = truth_from_json(nlohmann::json::parse(R"j({"facts": ["ok(a)", 3]})j"), "t.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().pointer, "/facts/1");
}

// Each of two processes hands over units of one shelf through the truth file, grasp and
// release as separate changes. A change written over another's (no lock, or a lock not held
// across read and write) loses a hand-over or brings a unit back: the sum would not be whole.
TEST_F(TruthTest, TwoProcessesOnOneFileLoseNoChange) {
  constexpr std::size_t kEach = 40;
  spec_.contents["customer"] = {};
  spec_.contents["shelf1"].assign(2 * kEach, "soda");
  spec_.robots_at = {{"a", "customer"}, {"b", "customer"}};
  open_file();  // the world starts once
  pid_t kids[2];
  for (int k = 0; k < 2; ++k) {
    kids[k] = ::fork();
    ASSERT_GE(kids[k], 0);
    if (kids[k] == 0) {
      int code = 0;
      try {
        SimWorld me(domain_, spec_, open_file(), k == 0 ? "a" : "b");
        for (std::size_t i = 0; i < kEach && code == 0; ++i) {
          if (!me.move("shelf1").ok() || !me.grasp("soda").ok() || !me.move("customer").ok() ||
              !me.release("soda").ok())
            code = 2;
        }
      } catch (...) {
        code = 3;
      }
      ::_exit(code);
    }
  }
  for (pid_t kid : kids) {
    int status = 0;
    ASSERT_EQ(::waitpid(kid, &status, 0), kid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  SimWorld reader(domain_, spec_, open_file(), "reader");
  EXPECT_EQ(reader.handed_over().at("soda"), static_cast<int>(2 * kEach));
  EXPECT_TRUE(reader.contents("shelf1").empty());
}

// A robot's process killed with a unit in its arm: the unit stays there, no other robot can
// take it, and the robot restarted under its name finds it in its arm where it was.
TEST_F(TruthTest, AKilledRobotKeepsWhatItHeld) {
  open_file();
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t kid = ::fork();
  ASSERT_GE(kid, 0);
  if (kid == 0) {
    SimWorld a(domain_, spec_, open_file(), "a");
    const char ok = a.grasp("soda").ok() ? 'y' : 'n';
    (void)!::write(ready[1], &ok, 1);
    ::pause();  // until killed
    ::_exit(0);
  }
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1);
  ASSERT_EQ(ok, 'y');
  ::kill(kid, SIGKILL);
  ::waitpid(kid, nullptr, 0);
  ::close(ready[0]);
  ::close(ready[1]);

  SimWorld b(domain_, spec_, open_file(), "b");
  EXPECT_EQ(b.grasp("soda").failure, FailureKind::kNotGrasped);
  SimWorld a_again(domain_, spec_, open_file(), "a");
  EXPECT_EQ(a_again.robot_at(), "shelf1");
  ASSERT_EQ(a_again.holding().size(), 1u);
  EXPECT_EQ(a_again.holding().begin()->second, "soda");
}

}  // namespace
}  // namespace situate::sim
