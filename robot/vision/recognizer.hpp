#pragma once
// Recognition (the paper's Figure 5): a camera frame into item detections. Local features of
// the frame (ORB, or SIFT) are matched against per-item templates (the items' package
// designs) with Lowe's ratio test; an item is detected only where a homography found by
// RANSAC carries enough of its matches, the template's projected outline is a plausible
// package (convex, not mirrored, of sensible size and shape) and the frame, brought back
// through the homography, looks like the template where it is not covered. Nothing below the
// confidence threshold is ever reported: an unknown package, a dark frame or too little of an item
// gives no detection rather than a guess.
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace situate::vision {

enum class Features { kOrb, kSift };

struct RecognizerOptions {
  Features features = Features::kOrb;
  int frame_features = 2000;    // keypoints kept per frame
  int template_features = 400;  // per template and scale
  std::vector<double> template_scales{1.0, 0.75, 0.55};
  int levels = 2;                // ORB pyramid levels (scale 1.2 each)
  float ratio = 0.8f;            // Lowe's ratio test
  int min_matches = 10;          // good matches before a homography is tried
  int min_inliers = 14;          // RANSAC inliers for a detection
  double reprojection_px = 5.0;  // RANSAC threshold
  double min_agreement = 0.35;   // fraction of the front that must look like the template
  double min_confidence = 0.6;   // 0..1; below it nothing is reported
};

struct Detection {
  std::string item;
  double confidence = 0.0;  // 0..1
  int inliers = 0;
  cv::Point2f centre;               // of the projected outline, in pixels
  std::array<cv::Point2f, 4> quad;  // the template's corners projected: tl, tr, br, bl
};

class Recognizer {
 public:
  // Templates for `items`, drawn from their names (package_design).
  explicit Recognizer(const std::vector<std::string>& items, RecognizerOptions options = {});

  // The packages recognized in a CV_8UC3 frame, most confident first: an item once per
  // package of it in view (up to kMaxInstances). Safe to call from several threads at once.
  std::vector<Detection> recognize(const cv::Mat& frame) const;
  static constexpr std::size_t kMaxInstances = 8;

  const RecognizerOptions& options() const { return options_; }
  std::size_t templates() const { return items_.size(); }

 private:
  struct Template {
    std::vector<cv::Point2f> points;  // keypoint positions in the template
    cv::Mat grey;                     // the design in grey, for the appearance check
  };
  RecognizerOptions options_;
  std::vector<std::string> items_;
  std::vector<Template> templates_;
  cv::Mat descriptors_;                     // every template's descriptors, stacked
  std::vector<std::uint64_t> train_words_;  // the same, ORB's as 64-bit words
  std::vector<int> owner_;                  // descriptor row -> template index
  std::vector<int> first_;                  // template index -> its first row
};

}  // namespace situate::vision
