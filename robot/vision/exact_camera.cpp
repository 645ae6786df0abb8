#include "robot/vision/exact_camera.hpp"

namespace situate::vision {

std::vector<Recognized> ExactCamera::look(const std::vector<std::string>& there, std::uint64_t seed,
                                          bool blind, const std::string& place) {
  (void)seed;
  (void)place;
  std::vector<Recognized> out;
  if (blind) return out;
  constexpr std::size_t kPerFrame = 4;  // as the rendering camera pans
  constexpr double kSpacing = 150.0;    // pixels between package centres
  for (std::size_t i = 0; i < there.size(); ++i)
    out.push_back({there[i], 1.0, kSpacing * static_cast<double>(i % kPerFrame + 1), 240.0,
                   static_cast<int>(i / kPerFrame)});
  return out;
}

}  // namespace situate::vision
