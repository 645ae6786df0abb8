// Recognition when it must not guess: a blind camera, an empty shelf, packages it has no
// template for, and packages covered beyond the stated limit (35%). Also that designs and
// frames are functions of their names and seeds.
#include <gtest/gtest.h>

#include <set>

#include "robot/vision/package.hpp"
#include "robot/vision/recognizer.hpp"
#include "robot/vision/renderer.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using namespace situate::vision;

std::vector<std::string> supermarket_items() {
  const Domain d = testing::shipped_domain("supermarket");
  std::vector<std::string> items;
  for (const auto& i : d.items) items.push_back(i.id);
  return items;
}

const Recognizer& recognizer() {
  static const Recognizer r(supermarket_items());
  return r;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(PackageDesign, IsAFunctionOfTheNameAndDiffersBetweenNames) {
  EXPECT_TRUE(same(package_design("soda"), package_design("soda")));
  EXPECT_FALSE(same(package_design("soda"), package_design("soup")));
  const cv::Mat d = package_design("a-name-no-domain-has");
  EXPECT_EQ(d.cols, kPackageWidth);
  EXPECT_EQ(d.rows, kPackageHeight);
}

TEST(ShelfRenderer, AFrameIsAFunctionOfItsSeed) {
  ShelfRenderer a, b;
  const Frame f1 = a.render({"soda", "beer"}, 42), f2 = b.render({"soda", "beer"}, 42);
  EXPECT_TRUE(same(f1.image, f2.image));
  EXPECT_FALSE(same(f1.image, a.render({"soda", "beer"}, 43).image));
  EXPECT_EQ(f1.image.cols, 640);
  EXPECT_EQ(f1.image.rows, 480);
  EXPECT_TRUE(same(a.blind(5).image, b.blind(5).image));
}

TEST(RecognitionRobustness, ABlindCameraOrAnEmptyShelfShowsNothing) {
  ShelfRenderer camera;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    EXPECT_TRUE(recognizer().recognize(camera.blind(seed).image).empty()) << "blind frame " << seed;
    EXPECT_TRUE(recognizer().recognize(camera.render({}, seed).image).empty())
        << "empty shelf " << seed;
  }
  EXPECT_TRUE(recognizer().recognize(cv::Mat()).empty());
}

TEST(RecognitionRobustness, PackagesWithoutATemplateAreNeverReported) {
  const std::vector<std::string> strangers{"caviar", "tea",   "olives", "flour",
                                           "rice",   "honey", "salt",   "sardines"};
  const auto items = supermarket_items();
  ShelfRenderer camera;
  int known_shown = 0, known_found = 0;
  for (int f = 0; f < 90; ++f) {
    RenderOptions o;
    o.strangers = {strangers[static_cast<std::size_t>(f) % strangers.size()]};
    if (f % 3 == 0)
      o.strangers.push_back(strangers[static_cast<std::size_t>(f + 3) % strangers.size()]);
    std::vector<std::string> shown;
    shown.reserve(2);
    for (int k = 0; k < f % 3; ++k)
      shown.push_back(items[static_cast<std::size_t>(f + k) % items.size()]);
    const Frame frame = camera.render(shown, 7000 + static_cast<std::uint64_t>(f), o);
    const auto seen = recognizer().recognize(frame.image);
    for (const auto& det : seen)
      EXPECT_NE(std::find(shown.begin(), shown.end(), det.item), shown.end())
          << "frame " << f << " reports " << det.item << ", which is not on it";
    known_shown += static_cast<int>(shown.size());
    for (const auto& s : shown)
      known_found +=
          std::any_of(seen.begin(), seen.end(), [&](const Detection& d) { return d.item == s; });
  }
  // The known items beside the strangers are still recognized.
  EXPECT_GE(known_found, known_shown * 98 / 100) << known_found << " of " << known_shown;
}

TEST(RecognitionRobustness, PackagesCoveredBeyondTheLimitMayBeMissedButNeverMistaken) {
  const auto items = supermarket_items();
  ShelfRenderer camera;
  RenderOptions heavy;
  heavy.max_occlusion = 1.0;  // anything goes
  heavy.occluder_scale = 2.5;
  int beyond = 0, beyond_found = 0;
  for (int f = 0; f < 100; ++f) {
    std::vector<std::string> shown;
    shown.reserve(4);
    for (int k = 0; k < 1 + f % 4; ++k)
      shown.push_back(items[static_cast<std::size_t>(f + k) % items.size()]);
    const Frame frame = camera.render(shown, 9000 + static_cast<std::uint64_t>(f), heavy);
    const auto seen = recognizer().recognize(frame.image);
    for (const auto& det : seen)
      EXPECT_NE(std::find(shown.begin(), shown.end(), det.item), shown.end())
          << "frame " << f << " reports " << det.item << ", which is not on it";
    for (const auto& p : frame.packages)
      if (p.occluded > 0.35) {
        ++beyond;
        beyond_found += std::any_of(seen.begin(), seen.end(),
                                    [&](const Detection& d) { return d.item == p.item; });
      }
  }
  // The frames do cover packages beyond the limit (some of them are still recognized).
  EXPECT_GT(beyond, 30);
  std::printf("covered beyond 35%%: %d packages, %d still recognized, none mistaken\n", beyond,
              beyond_found);
}

}  // namespace
}  // namespace situate
