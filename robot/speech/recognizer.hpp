#pragma once
// Recognition (IOCA, the paper's Figure 5) for speech: audio in, a transcription and its
// confidence out, heard through CMU PocketSphinx with the grammar of the running domain
// (robot/speech/grammar.hpp), so that it hears the domain's words ("two sodas and a beer")
// and not the general language's. Offline; the acoustic model and dictionary are Debian's
// pocketsphinx-en-us. Interpretation (robot/interpretation.hpp) then gives it a meaning.
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/result.hpp"
#include "robot/speech/grammar.hpp"

struct ps_decoder_s;

namespace situate::speech {

// Where the acoustic model and the pronouncing dictionary are.
struct RecognizerModel {
  std::string acoustic = "/usr/share/pocketsphinx/model/en-us/en-us";
  std::string dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
};

struct Heard {
  std::string text;         // as interpretation reads it ("put the beer in room 101"); "" if none
  std::string words;        // as recognized ("... room one oh one")
  double confidence = 0.0;  // the hypothesis' posterior probability, 0..1
};

class SpeechRecognizer {
 public:
  // The model loaded; an error (naming the path) when it cannot be.
  static Result<std::unique_ptr<SpeechRecognizer>> open(const RecognizerModel& model = {});
  ~SpeechRecognizer();
  SpeechRecognizer(const SpeechRecognizer&) = delete;
  SpeechRecognizer& operator=(const SpeechRecognizer&) = delete;

  // Hears `domain` from now on: its grammar generated and loaded (again when the domain
  // changes). An error when the decoder refuses the grammar.
  Result<bool> use_domain(const Domain& domain);
  // What was said in `samples` (16 kHz mono, robot/speech/audio.hpp), by the domain's grammar;
  // text "" when nothing was heard. One utterance at a time (the calls are serialised).
  Heard recognize(const std::vector<std::int16_t>& samples);
  // The grammar in use (empty before use_domain).
  SpeechGrammar grammar() const;

 private:
  explicit SpeechRecognizer(ps_decoder_s* decoder) : decoder_(decoder) {}

  mutable std::mutex mutex_;
  ps_decoder_s* decoder_;
  SpeechGrammar grammar_;
};

}  // namespace situate::speech
