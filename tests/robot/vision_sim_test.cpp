// The simulated world sees through its camera: a search renders the location's true contents
// and reports what recognition makes of the frame, with confidences.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "robot/sim/world.hpp"
#include "robot/vision/sim_camera.hpp"
#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

TEST(VisionInTheWorld, ASearchReportsWhatIsRecognizedAtTheLocation) {
  const Domain d = testing::shipped_domain("supermarket");
  sim::SimWorld w(d, testing::shipped_world("paper.json", d), vision::rendering_camera(d));
  ASSERT_TRUE(w.move("shelf1").ok());
  const SearchResult r = w.search("soup");
  EXPECT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.seen, (std::vector<std::string>{"soup", "beer"}));
  ASSERT_EQ(w.recognized().size(), 2u);
  for (const auto& s : w.recognized()) {
    EXPECT_GE(s.confidence, 0.6);
    EXPECT_LE(s.confidence, 1.0);
  }
  EXPECT_LT(w.recognized()[0].x, w.recognized()[1].x);  // left to right, as they stand
  const SearchResult soda = w.search("soda");
  EXPECT_EQ(soda.failure, FailureKind::kNotFound) << soda.detail;
  ASSERT_TRUE(w.move("warehouse").ok());
  EXPECT_EQ(w.search("").failure, FailureKind::kNothingSeen);
}

TEST(VisionInTheWorld, TheCameraFaultIsABlindFrame) {
  const Domain d = testing::shipped_domain("supermarket");
  sim::SimWorld w(d, testing::shipped_world("paper.json", d), vision::rendering_camera(d));
  ASSERT_TRUE(w.move("shelf1").ok());
  w.inject("search", FailureKind::kNothingSeen, 1);
  const SearchResult r = w.search("soup");
  EXPECT_EQ(r.failure, FailureKind::kNothingSeen);
  EXPECT_TRUE(r.seen.empty());
  EXPECT_TRUE(w.recognized().empty());
  EXPECT_TRUE(w.search("soup").ok());  // the fault was for one frame
}

TEST(VisionInTheWorld, ALongShelfIsLookedAtInSeveralFrames) {
  const Domain d = testing::shipped_domain("supermarket");
  sim::SimWorld w(d, testing::shipped_world("paper.json", d), vision::rendering_camera(d));
  for (const auto& i : {"soda", "beer", "soup", "cereal", "biscuits"}) w.put(i, "shelf2");
  ASSERT_TRUE(w.move("shelf2").ok());
  const SearchResult r = w.search("biscuits");
  EXPECT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.seen, (std::vector<std::string>{"soda", "beer", "soup", "cereal", "biscuits"}));
  EXPECT_EQ(w.recognized().back().frame, 1);
}

TEST(VisionInTheWorld, RunsAreReproducibleAndFramesCanBeDumped) {
  const Domain d = testing::shipped_domain("supermarket");
  sim::SimWorld a(d, testing::shipped_world("paper.json", d), vision::rendering_camera(d)),
      b(d, testing::shipped_world("paper.json", d), vision::rendering_camera(d));
  const auto dir =
      std::filesystem::temp_directory_path() / ("situate-vision-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  a.dump_frames(dir.string());
  for (auto* w : {&a, &b}) {
    ASSERT_TRUE(w->move("shelf3").ok());
    ASSERT_TRUE(w->search("soda").ok());
  }
  ASSERT_EQ(a.recognized().size(), b.recognized().size());
  for (std::size_t i = 0; i < a.recognized().size(); ++i)
    EXPECT_EQ(a.recognized()[i].confidence, b.recognized()[i].confidence);
  EXPECT_TRUE(std::filesystem::exists(dir / "frame-0001-shelf3.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace situate
