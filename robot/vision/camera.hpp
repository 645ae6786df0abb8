#pragma once
// A camera of the simulated robot, as the simulated world uses it: what is recognized of the
// packages truly in view. Two cameras: the rendering one (robot/vision/sim_camera.hpp: a frame
// drawn and recognized with OpenCV, situate-sim's), and the exact one (exact_camera.hpp: every
// package, certain, for processes that must not link OpenCV, such as situate-server's
// in-process world). No OpenCV in this header.
#include <cstdint>
#include <string>
#include <vector>

namespace situate::vision {

struct Recognized {
  std::string item;
  double confidence = 0.0;  // 0..1
  double x = 0.0, y = 0.0;  // centre in the frame, pixels
  int frame = 0;            // which frame of the look (the camera pans along a long shelf)
};

class Camera {
 public:
  virtual ~Camera() = default;
  // What is recognized of `there` (the packages truly in view, left to right; `blind`: the
  // camera sees nothing), left to right. `seed` fixes a look's noise; `place` names its frames.
  virtual std::vector<Recognized> look(const std::vector<std::string>& there, std::uint64_t seed,
                                       bool blind, const std::string& place) = 0;
  // Writes every frame looked at from now on into `dir` ("" stops); a camera without frames
  // has nothing to write.
  virtual void dump_frames(const std::string& /*dir*/) {}
};

}  // namespace situate::vision
