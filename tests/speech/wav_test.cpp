// WAV files as speech comes in: what is read, what is refused and why, and bytes that are no
// WAV at all (cut short, lying lengths, random) are a fault, never a crash.
#include "robot/speech/wav.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

namespace situate::speech {
namespace {

using ::testing::HasSubstr;
using Fault = WavAudio::Fault;

void put16(std::string& s, unsigned v) {
  s += static_cast<char>(v & 0xFFU);
  s += static_cast<char>((v >> 8U) & 0xFFU);
}
void put32(std::string& s, std::uint32_t v) {
  put16(s, v & 0xFFFFU);
  put16(s, v >> 16U);
}

struct Shape {
  unsigned format = 1, channels = 1, bits = 16;
  std::uint32_t rate = 16000;
  std::string before_data;  // chunks between fmt and data
  bool extensible = false;
};

// A WAV of `samples` (as 16-bit, or 8-bit when the shape says so).
std::string wav(const std::vector<std::int16_t>& samples, const Shape& sh = {}) {
  std::string fmt;
  put16(fmt, sh.extensible ? 0xFFFEU : sh.format);
  put16(fmt, sh.channels);
  put32(fmt, sh.rate);
  put32(fmt, sh.rate * sh.channels * sh.bits / 8);
  put16(fmt, sh.channels * sh.bits / 8);
  put16(fmt, sh.bits);
  if (sh.extensible) {
    put16(fmt, 22);
    put16(fmt, sh.bits);
    put32(fmt, 0);
    put16(fmt, sh.format);  // the sub-format GUID's first two bytes
    fmt += std::string(14, '\0');
  }
  std::string data;
  for (const auto s : samples)
    if (sh.bits == 8)
      data += static_cast<char>(s / 256 + 128);
    else
      put16(data, static_cast<std::uint16_t>(s));
  std::string out = "RIFF";
  std::string body = "WAVE";
  body += "fmt ";
  put32(body, static_cast<std::uint32_t>(fmt.size()));
  body += fmt + sh.before_data + "data";
  put32(body, static_cast<std::uint32_t>(data.size()));
  body += data;
  put32(out, static_cast<std::uint32_t>(body.size()));
  return out + body;
}

TEST(Wav, MonoPcmIsRead) {
  const std::vector<std::int16_t> s = {0, 1000, -1000, 32767, -32768};
  const WavAudio w = read_wav(wav(s), 15);
  ASSERT_EQ(w.fault, Fault::kNone) << w.why;
  EXPECT_EQ(w.rate, 16000);
  EXPECT_EQ(w.samples, s);
  Shape eight;
  eight.bits = 8;
  eight.rate = 8000;
  const WavAudio e = read_wav(wav({0, 256, -256}, eight), 15);
  ASSERT_EQ(e.fault, Fault::kNone) << e.why;
  EXPECT_EQ(e.samples, (std::vector<std::int16_t>{0, 256, -256}));
  Shape ext;
  ext.extensible = true;
  ext.rate = 48000;
  EXPECT_EQ(read_wav(wav(s, ext), 15).samples, s);
}

TEST(Wav, OtherChunksAndAStreamedLengthAreReadPast) {
  Shape sh;
  sh.before_data =
      std::string("LIST") + std::string("\x03\0\0\0", 4) + "abc" + '\0';  // odd, padded
  const WavAudio w = read_wav(wav({5, 6, 7}, sh), 15);
  ASSERT_EQ(w.fault, Fault::kNone) << w.why;
  EXPECT_EQ(w.samples, (std::vector<std::int16_t>{5, 6, 7}));
  std::string streamed = wav({5, 6, 7});
  streamed.replace(streamed.size() - 6 - 4, 4, std::string("\xFF\xFF\xFF\xFF", 4));
  EXPECT_EQ(read_wav(streamed, 15).samples, (std::vector<std::int16_t>{5, 6, 7}));
}

TEST(Wav, WhatIsNotAWavSaysSo) {
  EXPECT_EQ(read_wav("", 15).fault, Fault::kNotWav);
  EXPECT_EQ(read_wav("{\"text\":\"two sodas\"}", 15).fault, Fault::kNotWav);
  EXPECT_EQ(read_wav("OggS" + std::string(100, '\0'), 15).fault, Fault::kNotWav);
  const std::string good = wav({1, 2, 3});
  for (std::size_t cut = 0; cut < 44; ++cut)
    EXPECT_EQ(read_wav(good.substr(0, cut), 15).fault, Fault::kNotWav) << cut;
}

TEST(Wav, AWavItCannotHearIsRefusedWithWhatItIs) {
  Shape stereo;
  stereo.channels = 2;
  EXPECT_THAT(read_wav(wav({1, 2}, stereo), 15).why, HasSubstr("2 channels: only mono"));
  Shape fl;
  fl.format = 3;
  fl.bits = 32;
  EXPECT_THAT(read_wav(wav({1, 2}, fl), 15).why, HasSubstr("format 3"));
  Shape fast;
  fast.rate = 96000;
  EXPECT_THAT(read_wav(wav({1, 2}, fast), 15).why, HasSubstr("96000 Hz"));
  Shape slow;
  slow.rate = 4000;
  EXPECT_EQ(read_wav(wav({1, 2}, slow), 15).fault, Fault::kUnsupported);
  Shape wide;
  wide.bits = 24;
  EXPECT_THAT(read_wav(wav({1, 2}, wide), 15).why, HasSubstr("24 bits"));
  Shape ext_float;
  ext_float.extensible = true;
  ext_float.format = 3;
  EXPECT_EQ(read_wav(wav({1, 2}, ext_float), 15).fault, Fault::kUnsupported);
}

TEST(Wav, LongerThanTheLimitIsTooLong) {
  const std::vector<std::int16_t> two_seconds(32000, 7);
  const WavAudio w = read_wav(wav(two_seconds), 1.5);
  EXPECT_EQ(w.fault, Fault::kTooLong);
  EXPECT_THAT(w.why, HasSubstr("2.0 s: at most 1.5 s"));
  EXPECT_TRUE(w.samples.empty());
  EXPECT_EQ(read_wav(wav(two_seconds), 2.0).fault, Fault::kNone);
}

// Random bytes and a real header with random damage: a fault or samples, never a crash (run
// under ASan by make sanitize).
TEST(Wav, DamagedBytesAreAFaultNotACrash) {
  std::mt19937 rng(31);
  const std::string good = wav(std::vector<std::int16_t>(100, 3));
  for (int round = 0; round < 5000; ++round) {
    std::string b = good;
    for (int k = 0; k < 4; ++k) b[rng() % b.size()] = static_cast<char>(rng() & 0xFFU);
    b.resize(rng() % (b.size() + 1));
    const WavAudio w = read_wav(b, 15);
    if (w.fault == Fault::kNone) {
      EXPECT_LE(w.samples.size(), b.size());
    }
  }
}

}  // namespace
}  // namespace situate::speech
