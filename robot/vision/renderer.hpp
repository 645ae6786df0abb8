#pragma once
// The camera of the simulated Golem-III: 640x480 frames of a shelf with the packages that are
// truly there, at varied scale, rotation and perspective, under uneven light, with blur and
// sensor noise, and partly covered by a neighbouring package, a price card, the shelf's lip or
// the robot's own gripper. A frame is a function of its seed. A blind camera gives a dark,
// noisy frame.
#include <array>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace situate::vision {

struct RenderOptions {
  // No package is covered beyond this fraction of its area (measured on the frame); frames
  // are redrawn until it holds. The recognizer's accuracy is stated for 0.35.
  double max_occlusion = 0.35;
  bool occluders = true;         // price cards, the shelf lip, the gripper, overlaps
  double occluder_scale = 1.0;   // > 1: bigger occluders (for tests beyond the limit)
  double max_noise_sigma = 8.0;  // grey levels
  double max_blur_sigma = 1.2;   // pixels
  // Packages of things the recognizer does not know, put among the items (their names only
  // seed their designs).
  std::vector<std::string> strangers;
};

struct PackageTruth {
  std::string item;
  std::array<cv::Point2f, 4> quad;  // the front's corners in the frame: tl, tr, br, bl
  double occluded = 0.0;            // fraction of the front covered by something in front
  bool stranger = false;            // drawn from RenderOptions::strangers
};

struct Frame {
  cv::Mat image;  // CV_8UC3
  std::vector<PackageTruth> packages;
};

class ShelfRenderer {
 public:
  explicit ShelfRenderer(cv::Size size = {640, 480});

  // The shelf with `items` standing on it left to right (at most a handful fit a frame).
  Frame render(const std::vector<std::string>& items, std::uint64_t seed,
               const RenderOptions& options = {});
  // What a blind or covered camera returns.
  Frame blind(std::uint64_t seed) const;

  cv::Size size() const { return size_; }

 private:
  const cv::Mat& design(const std::string& name);
  // One try at a frame; false when a package is covered beyond the limit.
  bool draw(Frame& frame, const std::vector<std::string>& names, cv::RNG& rng,
            const RenderOptions& options, bool occluders);

  cv::Size size_;
  std::map<std::string, cv::Mat> designs_;  // by name, drawn once
};

}  // namespace situate::vision
