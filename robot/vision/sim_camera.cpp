#include "robot/vision/sim_camera.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>

#include "robot/vision/recognizer.hpp"
#include "robot/vision/renderer.hpp"

namespace situate::vision {

namespace {

// Building templates costs a few milliseconds per item; tests make hundreds of worlds.
std::shared_ptr<const Recognizer> shared_recognizer(const std::vector<std::string>& items) {
  static std::mutex mutex;
  static std::map<std::vector<std::string>, std::shared_ptr<const Recognizer>> cache;
  const std::lock_guard lock(mutex);
  auto& r = cache[items];
  if (!r) r = std::make_shared<const Recognizer>(items);
  return r;
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finalizer
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

struct SimCamera::Impl {
  std::shared_ptr<const Recognizer> recognizer;
  ShelfRenderer renderer;
  std::string dump_dir;
  int dumped = 0;
};

SimCamera::SimCamera(const std::vector<std::string>& known_items)
    : impl_(std::make_unique<Impl>(Impl{shared_recognizer(known_items), ShelfRenderer{}, "", 0})) {}
SimCamera::~SimCamera() = default;
SimCamera::SimCamera(SimCamera&&) noexcept = default;
SimCamera& SimCamera::operator=(SimCamera&&) noexcept = default;

void SimCamera::dump_frames(const std::string& dir) {
  impl_->dump_dir = dir;
}

std::vector<Recognized> SimCamera::look(const std::vector<std::string>& there, std::uint64_t seed,
                                        bool blind, const std::string& place) {
  std::vector<Frame> frames;
  if (blind) {
    frames.push_back(impl_->renderer.blind(mix(seed)));
  } else {
    std::size_t from = 0;
    do {
      const std::size_t to = std::min(there.size(), from + kPackagesPerFrame);
      const std::vector<std::string> part(there.begin() + static_cast<std::ptrdiff_t>(from),
                                          there.begin() + static_cast<std::ptrdiff_t>(to));
      frames.push_back(impl_->renderer.render(part, mix(seed + frames.size())));
      from = to;
    } while (from < there.size());
  }
  std::vector<Recognized> out;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (!impl_->dump_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame-%04d-", ++impl_->dumped);
      cv::imwrite(impl_->dump_dir + "/" + name + (place.empty() ? "camera" : place) + ".png",
                  frames[f].image);
    }
    auto seen = impl_->recognizer->recognize(frames[f].image);
    std::sort(seen.begin(), seen.end(),
              [](const Detection& a, const Detection& b) { return a.centre.x < b.centre.x; });
    // The frames of a pan show disjoint parts of the shelf: every package is counted once.
    for (const auto& d : seen)
      out.push_back({d.item, d.confidence, d.centre.x, d.centre.y, static_cast<int>(f)});
  }
  return out;
}

std::unique_ptr<Camera> rendering_camera(const Domain& domain) {
  std::vector<std::string> ids;
  for (const auto& i : domain.items) ids.push_back(i.id);
  return std::make_unique<SimCamera>(ids);
}

}  // namespace situate::vision
