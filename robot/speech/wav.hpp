#pragma once
// WAV files as people's speech comes in (the kiosk's microphone, a recording): RIFF/WAVE with
// integer PCM, mono, 8-48 kHz, 8 or 16 bits. Anything else is refused with what it is, never
// guessed at; a file longer than the limit is refused before its samples are kept.
// Pure: bytes in, samples or the fault out.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace situate::speech {

inline constexpr int kMinWavRate = 8000;   // Hz
inline constexpr int kMaxWavRate = 48000;  // Hz

struct WavAudio {
  enum class Fault {
    kNone,
    kNotWav,       // not RIFF/WAVE, or its header is cut short (HTTP 415)
    kUnsupported,  // a WAV, but not mono integer PCM of 8 or 16 bits at 8-48 kHz (415)
    kTooLong,      // longer than the limit (413)
  };
  Fault fault = Fault::kNone;
  std::string why;                    // for a fault: what the file is, in plain words
  int rate = 0;                       // Hz
  std::vector<std::int16_t> samples;  // mono, 16-bit (8-bit samples scaled up)
  double seconds() const { return rate > 0 ? static_cast<double>(samples.size()) / rate : 0.0; }
};

WavAudio read_wav(std::string_view bytes, double max_seconds);

}  // namespace situate::speech
