// Recognition's accuracy on a generated test set: 300 seeded frames of the supermarket's
// shelves with 0..4 of its items (each combination drawn from a seeded generator), every
// package at its own scale, lean, perspective and light, with blur, noise and occlusion up to
// 35% of a package. A frame is right when every item on it is detected where it is and
// nothing else is. The recognizer's speed is in BENCHMARKS.md's opening table.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "robot/vision/recognizer.hpp"
#include "robot/vision/renderer.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using namespace situate::vision;

struct Tally {
  int tp = 0, fp = 0, fn = 0;
};

// Inside the package's true outline: the detection is of that package, not a guess elsewhere.
bool inside(const PackageTruth& p, cv::Point2f c) {
  const std::vector<cv::Point2f> q(p.quad.begin(), p.quad.end());
  return cv::pointPolygonTest(q, c, false) >= 0;
}

TEST(RecognitionAccuracy, AtLeast99PercentOfGeneratedFramesAreExactlyRight) {
  const Domain d = testing::shipped_domain("supermarket");
  std::vector<std::string> items;
  for (const auto& i : d.items) items.push_back(i.id);
  const Recognizer recognizer(items);
  ShelfRenderer camera;
  RenderOptions options;
  options.max_occlusion = 0.35;

  constexpr int kFrames = 300;
  cv::RNG pick(2026);
  std::map<std::string, Tally> tally;
  int right = 0, packages = 0, occluded = 0;
  double worst_occlusion = 0.0;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<std::string> pool = items;
    for (std::size_t i = pool.size() - 1; i > 0; --i)
      std::swap(pool[i], pool[static_cast<std::size_t>(pick.uniform(0, static_cast<int>(i) + 1))]);
    const std::vector<std::string> shown(pool.begin(), pool.begin() + f % 5);
    const Frame frame = camera.render(shown, 1000 + static_cast<std::uint64_t>(f), options);
    ASSERT_EQ(frame.packages.size(), shown.size());
    const auto seen = recognizer.recognize(frame.image);

    bool ok = true;
    std::set<std::string> found;
    for (const auto& det : seen) {
      EXPECT_GE(det.confidence, recognizer.options().min_confidence);
      EXPECT_LE(det.confidence, 1.0);
      const auto truth = std::find_if(frame.packages.begin(), frame.packages.end(),
                                      [&](const PackageTruth& p) { return p.item == det.item; });
      if (truth != frame.packages.end() && inside(*truth, det.centre)) {
        ++tally[det.item].tp;
        found.insert(det.item);
      } else {
        ++tally[det.item].fp;
        ok = false;
      }
    }
    for (const auto& p : frame.packages) {
      ++packages;
      if (p.occluded > 0.05) ++occluded;
      worst_occlusion = std::max(worst_occlusion, p.occluded);
      EXPECT_LE(p.occluded, options.max_occlusion);
      if (!found.count(p.item)) {
        ++tally[p.item].fn;
        ok = false;
      }
    }
    if (ok) ++right;
  }

  std::printf("recognition on %d frames (%d packages, %d more than 5%% covered, worst %.0f%%):\n",
              kFrames, packages, occluded, 100 * worst_occlusion);
  Tally all;
  for (const auto& [item, t] : tally) {
    std::printf("  %-9s precision %.4f recall %.4f (tp %d fp %d fn %d)\n", item.c_str(),
                t.tp + t.fp ? static_cast<double>(t.tp) / (t.tp + t.fp) : 1.0,
                t.tp + t.fn ? static_cast<double>(t.tp) / (t.tp + t.fn) : 1.0, t.tp, t.fp, t.fn);
    all.tp += t.tp;
    all.fp += t.fp;
    all.fn += t.fn;
  }
  const double accuracy = static_cast<double>(right) / kFrames;
  std::printf("  frames exactly right %d/%d = %.4f; all items precision %.4f recall %.4f\n", right,
              kFrames, accuracy, static_cast<double>(all.tp) / std::max(1, all.tp + all.fp),
              static_cast<double>(all.tp) / std::max(1, all.tp + all.fn));
  // The test set is not trivial: many packages are partly covered.
  EXPECT_GT(occluded, packages / 10);
  EXPECT_GE(accuracy, 0.99);
}

}  // namespace
}  // namespace situate
