// Resampling by a Hann-windowed sinc, and loudness.
#include "robot/speech/audio.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace situate::speech {

std::vector<std::int16_t> resampled(const std::vector<std::int16_t>& samples, int from_hz,
                                    int to_hz) {
  if (from_hz == to_hz || samples.empty()) return samples;
  constexpr int kHalfWidth = 16;  // taps on each side, in input samples at the cutoff
  const double step = static_cast<double>(from_hz) / to_hz;  // input samples per output sample
  const double cutoff = std::min(1.0, 1.0 / step);           // of the input's Nyquist frequency
  const double reach = kHalfWidth / cutoff;
  const auto n_out = static_cast<std::size_t>(static_cast<double>(samples.size()) / step);
  const auto n_in = static_cast<std::ptrdiff_t>(samples.size());
  std::vector<std::int16_t> out(n_out);
  for (std::size_t i = 0; i < n_out; ++i) {
    const double t = static_cast<double>(i) * step;
    const auto first = static_cast<std::ptrdiff_t>(std::ceil(t - reach));
    const auto last = static_cast<std::ptrdiff_t>(std::floor(t + reach));
    double sum = 0.0;
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(first, 0); k <= std::min(last, n_in - 1);
         ++k) {
      const double x = (static_cast<double>(k) - t) * cutoff;
      const double sinc = x == 0.0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
      const double window = 0.5 + 0.5 * std::cos(std::numbers::pi * x / kHalfWidth);
      sum += samples[static_cast<std::size_t>(k)] * cutoff * sinc * window;
    }
    out[i] = static_cast<std::int16_t>(std::clamp(std::lround(sum), -32768L, 32767L));
  }
  return out;
}

double rms(const std::vector<std::int16_t>& samples) {
  if (samples.empty()) return 0.0;
  double sum = 0.0;
  for (const auto s : samples) sum += static_cast<double>(s) * s;
  return std::sqrt(sum / static_cast<double>(samples.size()));
}

}  // namespace situate::speech
