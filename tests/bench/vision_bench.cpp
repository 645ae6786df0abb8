// situate-bench-vision: the camera renderer and recognition, separately, per 640x480 frame.
// The frames are the accuracy test's kind (tests/robot/vision_accuracy_test.cpp): 0..4 of
// the supermarket's items, occlusion up to 35%, seeded; recognition cycles over 64 of them
// rendered beforehand. ORB (the recognizer's default) and SIFT side by side, and OpenCV's
// own thread count (2 here) against one thread. Figures and the command: BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/vision/recognizer.hpp"
#include "robot/vision/renderer.hpp"
#include "schemas/domain_io.hpp"

namespace {

using namespace situate;
using namespace situate::vision;

const std::vector<std::string>& items() {
  static const std::vector<std::string> ids = [] {
    auto d = load_domain_file(std::string(SITUATE_SOURCE_DIR) +
                              "/inference/domains/supermarket/domain.json");
    if (!d) throw std::runtime_error(d.error().str());
    std::vector<std::string> out;
    for (const auto& i : d->items) out.push_back(i.id);
    return out;
  }();
  return ids;
}

// Frame f shows items f%5 .. f%5 + f%5 - 1 (wrapping): 0..4 packages.
std::vector<std::string> shown(int f) {
  std::vector<std::string> out;
  out.reserve(4);
  for (int k = 0; k < f % 5; ++k)
    out.push_back(items()[static_cast<std::size_t>(f + k) % items().size()]);
  return out;
}

const std::vector<Frame>& frames() {
  static const std::vector<Frame> fs = [] {
    ShelfRenderer r;
    std::vector<Frame> out;
    out.reserve(64);
    for (int f = 0; f < 64; ++f)
      out.push_back(r.render(shown(f), 1000 + static_cast<std::uint64_t>(f)));
    return out;
  }();
  return fs;
}

void render(benchmark::State& st) {
  ShelfRenderer r;
  int f = 0;
  for (auto _ : st) {
    Frame frame = r.render(shown(f), 1000 + static_cast<std::uint64_t>(f));
    benchmark::DoNotOptimize(frame.image.data);
    ++f;
  }
}

void render_blind(benchmark::State& st) {
  ShelfRenderer r;
  std::uint64_t f = 0;
  for (auto _ : st) {
    Frame frame = r.blind(++f);
    benchmark::DoNotOptimize(frame.image.data);
  }
}

void recognize(benchmark::State& st, Features features, int threads) {
  RecognizerOptions o;
  o.features = features;
  const Recognizer rec(items(), o);
  const std::vector<Frame>& fs = frames();  // rendered before the clock starts
  const int before = cv::getNumThreads();
  cv::setNumThreads(threads);
  std::size_t f = 0, detections = 0;
  for (auto _ : st) {
    auto seen = rec.recognize(fs[f % fs.size()].image);
    detections += seen.size();
    benchmark::DoNotOptimize(seen.data());
    ++f;
  }
  cv::setNumThreads(before);
  st.counters["detections_per_frame"] =
      static_cast<double>(detections) / static_cast<double>(std::max<std::size_t>(1, f));
}

void recognize_blind(benchmark::State& st) {
  const Recognizer rec(items());
  ShelfRenderer r;
  const cv::Mat dark = r.blind(3).image;
  for (auto _ : st) {
    auto seen = rec.recognize(dark);
    benchmark::DoNotOptimize(seen.data());
  }
}

void build_templates(benchmark::State& st) {
  for (auto _ : st) {
    Recognizer rec(items());
    benchmark::DoNotOptimize(rec.templates());
  }
}

}  // namespace

BENCHMARK(render)->Unit(benchmark::kMillisecond);
BENCHMARK(render_blind)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(recognize, orb, Features::kOrb, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(recognize, orb_one_thread, Features::kOrb, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(recognize, sift, Features::kSift, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(recognize_blind)->Unit(benchmark::kMillisecond);
BENCHMARK(build_templates)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
