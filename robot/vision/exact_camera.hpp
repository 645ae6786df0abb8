#pragma once
// The exact camera: every package in view is recognized, with certainty, in the order it stands
// (one frame per SimCamera::kPackagesPerFrame packages, as the rendering camera pans). No OpenCV.
#include "robot/vision/camera.hpp"

namespace situate::vision {

class ExactCamera final : public Camera {
 public:
  std::vector<Recognized> look(const std::vector<std::string>& there, std::uint64_t seed,
                               bool blind, const std::string& place) override;
};

}  // namespace situate::vision
