#pragma once
// The simulated Golem-III's eyes: renders a frame of what is truly in front of the robot and
// hands it to the recognizer, so the simulated world reports only what Recognition makes of
// its camera. No OpenCV in this header: the simulated world and whatever includes it stay
// free of it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "robot/vision/camera.hpp"

namespace situate::vision {

class SimCamera final : public Camera {
 public:
  // A shelf of more packages than this is looked at in several frames, panning along it.
  static constexpr std::size_t kPackagesPerFrame = 4;

  // Templates for `known_items` (the domain's items); shared by every camera of this process
  // that knows the same items.
  explicit SimCamera(const std::vector<std::string>& known_items);
  ~SimCamera() override;
  SimCamera(SimCamera&&) noexcept;
  SimCamera& operator=(SimCamera&&) noexcept;

  // Renders `there` (the packages truly in view, left to right; `blind`: the camera sees
  // nothing) from `seed` and returns what is recognized, left to right. `place` names the
  // frames when they are dumped.
  std::vector<Recognized> look(const std::vector<std::string>& there, std::uint64_t seed,
                               bool blind, const std::string& place) override;

  // Writes every frame looked at from now on as DIR/frame-NNNN-PLACE.png ("" stops).
  void dump_frames(const std::string& dir) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The rendering camera for the items of `domain`, as the simulated world takes it.
std::unique_ptr<Camera> rendering_camera(const Domain& domain);

}  // namespace situate::vision
