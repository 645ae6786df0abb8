#pragma once
// The tests' speaker: eSpeak NG saying a text, as 16-bit mono samples at its own rate
// (22050 Hz). eSpeak NG keeps global state: one speaker per process, one text at a time.
#include <espeak-ng/speak_lib.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace situate::testing {

class EspeakSpeaker {
 public:
  EspeakSpeaker() {
    rate_ = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, 0);
    if (rate_ <= 0) throw std::runtime_error("eSpeak NG did not start (apt-get install espeak-ng)");
    espeak_SetSynthCallback(&EspeakSpeaker::collect);
  }
  ~EspeakSpeaker() { espeak_Terminate(); }
  EspeakSpeaker(const EspeakSpeaker&) = delete;
  EspeakSpeaker& operator=(const EspeakSpeaker&) = delete;

  int rate() const { return rate_; }

  // `text` in `voice` at `words_per_minute`, with silence around it.
  std::vector<std::int16_t> say(const std::string& text, const std::string& voice = "en-us",
                                int words_per_minute = 160) {
    if (espeak_SetVoiceByName(voice.c_str()) != EE_OK)
      throw std::runtime_error("no eSpeak NG voice " + voice);
    espeak_SetParameter(espeakRATE, words_per_minute, 0);
    samples().clear();
    espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr,
                 nullptr);
    espeak_Synchronize();
    // A quarter of a second of silence on each side, as a microphone gives before and after.
    std::vector<std::int16_t> padded(static_cast<std::size_t>(rate_ / 4), 0);
    padded.insert(padded.end(), samples().begin(), samples().end());
    padded.insert(padded.end(), static_cast<std::size_t>(rate_ / 4), 0);
    return padded;
  }

 private:
  static std::vector<std::int16_t>& samples() {
    static std::vector<std::int16_t> s;
    return s;
  }
  static int collect(short* wav, int n, espeak_EVENT* /*events*/) {
    if (wav && n > 0) samples().insert(samples().end(), wav, wav + n);
    return 0;
  }
  int rate_ = 0;
};

}  // namespace situate::testing
