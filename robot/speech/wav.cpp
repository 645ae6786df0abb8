// RIFF chunks read with every length checked against what is there.
#include "robot/speech/wav.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

namespace situate::speech {
namespace {

std::uint32_t le32(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8U |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16U |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24U;
}
std::uint16_t le16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) |
                                    static_cast<unsigned>(static_cast<unsigned char>(b[at + 1]))
                                        << 8U);
}

WavAudio fault(WavAudio::Fault f, std::string why) {
  WavAudio w;
  w.fault = f;
  w.why = std::move(why);
  return w;
}

// "20.5": a duration in tenths of a second.
std::string tenths(double seconds) {
  const long t = std::lround(seconds * 10);
  return std::to_string(t / 10) + "." + std::to_string(t % 10);
}

constexpr std::uint16_t kPcm = 1;
constexpr std::uint16_t kExtensible = 0xFFFE;

}  // namespace

WavAudio read_wav(std::string_view bytes, double max_seconds) {
  using F = WavAudio::Fault;
  if (bytes.size() < 12 || bytes.substr(0, 4) != "RIFF" || bytes.substr(8, 4) != "WAVE")
    return fault(F::kNotWav, "not a WAV file (no RIFF/WAVE header)");
  std::optional<std::string_view> fmt, data;
  for (std::size_t at = 12; at + 8 <= bytes.size();) {
    const std::string_view id = bytes.substr(at, 4);
    const std::size_t size = le32(bytes, at + 4);
    const std::size_t body = at + 8;
    // A writer that streamed the file may leave the data's size unknown (0xFFFFFFFF): what is
    // there.
    const std::size_t have = std::min(size, bytes.size() - body);
    if (id == "fmt ") fmt = bytes.substr(body, have);
    if (id == "data") {
      data = bytes.substr(body, have);
      break;
    }
    if (size > bytes.size() - body) break;
    at = body + size + (size % 2);  // chunks are padded to an even length
  }
  if (!fmt || fmt->size() < 16) return fault(F::kNotWav, "a WAV file without its format chunk");
  if (!data) return fault(F::kNotWav, "a WAV file without a data chunk");
  std::uint16_t format = le16(*fmt, 0);
  const std::uint16_t channels = le16(*fmt, 2);
  const std::uint32_t rate = le32(*fmt, 4);
  const std::uint16_t bits = le16(*fmt, 14);
  if (format == kExtensible && fmt->size() >= 26) format = le16(*fmt, 24);  // its sub-format
  if (format != kPcm)
    return fault(F::kUnsupported, "WAV of format " + std::to_string(format) +
                                      ": only integer PCM (format 1) is read");
  if (channels != 1)
    return fault(F::kUnsupported,
                 "WAV with " + std::to_string(channels) + " channels: only mono is read");
  if (rate < kMinWavRate || rate > kMaxWavRate)
    return fault(F::kUnsupported, "WAV at " + std::to_string(rate) + " Hz: only " +
                                      std::to_string(kMinWavRate) + "-" +
                                      std::to_string(kMaxWavRate) + " Hz is read");
  if (bits != 8 && bits != 16)
    return fault(F::kUnsupported,
                 "WAV of " + std::to_string(bits) + " bits a sample: only 8 or 16 are read");
  const std::size_t width = bits / 8U;
  const std::size_t n = data->size() / width;
  const double seconds = static_cast<double>(n) / rate;
  if (seconds > max_seconds)
    return fault(F::kTooLong, "WAV of " + tenths(seconds) + " s: at most " + tenths(max_seconds) +
                                  " s is heard");
  WavAudio w;
  w.rate = static_cast<int>(rate);
  w.samples.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int sample = width == 2
                           ? static_cast<std::int16_t>(le16(*data, 2 * i))
                           : (static_cast<int>(static_cast<unsigned char>((*data)[i])) - 128) * 256;
    w.samples.push_back(static_cast<std::int16_t>(sample));
  }
  return w;
}

}  // namespace situate::speech
