#pragma once
// Sound as the recognizer takes it: 16-bit mono samples at 16 kHz, resampled from the rate a
// microphone or a file gives (8-48 kHz). Pure.
#include <cstdint>
#include <vector>

namespace situate::speech {

inline constexpr int kRecognizerRate = 16000;  // Hz: the acoustic model's

// `samples` at `from_hz` to `to_hz`, by a windowed sinc whose cutoff is the lower Nyquist
// frequency (nothing above it folds back into speech). Rates must be positive.
std::vector<std::int16_t> resampled(const std::vector<std::int16_t>& samples, int from_hz,
                                    int to_hz);

// The loudness of `samples`: their root mean square, 0 for none (silence is a few tens).
double rms(const std::vector<std::int16_t>& samples);

}  // namespace situate::speech
