// Resampling for the recognizer: speech-band tones keep their pitch and loudness, what lies
// above the new Nyquist frequency does not fold back into the speech band.
#include "robot/speech/audio.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace situate::speech {
namespace {

std::vector<std::int16_t> tone(double hz, int rate, double seconds, double amplitude = 10000) {
  std::vector<std::int16_t> s(static_cast<std::size_t>(rate * seconds));
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = static_cast<std::int16_t>(
        amplitude * std::sin(2 * std::numbers::pi * hz * static_cast<double>(i) / rate));
  return s;
}

int sign_changes(const std::vector<std::int16_t>& s) {
  int n = 0;
  for (std::size_t i = 1; i < s.size(); ++i) n += (s[i - 1] < 0) != (s[i] < 0);
  return n;
}

TEST(Resampling, ASpeechToneKeepsItsPitchAndLoudness) {
  for (const int from : {8000, 22050, 44100, 48000}) {
    const auto in = tone(440, from, 1.0);
    const auto out = resampled(in, from, kRecognizerRate);
    EXPECT_NEAR(static_cast<double>(out.size()), kRecognizerRate, 2) << from;
    EXPECT_NEAR(sign_changes(out), 880, 4) << from;  // 440 Hz for a second
    EXPECT_NEAR(rms(out) / rms(in), 1.0, 0.03) << from;
  }
}

TEST(Resampling, WhatIsAboveTheNewNyquistIsGone) {
  const auto out = resampled(tone(11000, 44100, 1.0), 44100, kRecognizerRate);
  EXPECT_LT(rms(out), 0.05 * rms(tone(11000, 44100, 1.0)));  // would alias to 5 kHz
}

TEST(Resampling, TheSameRateIsTheSameSound) {
  const auto in = tone(300, kRecognizerRate, 0.1);
  EXPECT_EQ(resampled(in, kRecognizerRate, kRecognizerRate), in);
  EXPECT_TRUE(resampled({}, 8000, kRecognizerRate).empty());
  EXPECT_EQ(rms({}), 0.0);
}

}  // namespace
}  // namespace situate::speech
