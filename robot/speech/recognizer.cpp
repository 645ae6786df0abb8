// PocketSphinx behind the recognizer: one decoder, its search the domain's JSGF grammar.
#include "robot/speech/recognizer.hpp"

#include <pocketsphinx.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fsg_model.h>
#include <sphinxbase/jsgf.h>

#include <filesystem>

namespace situate::speech {
namespace {

constexpr const char* kSearch = "domain";
constexpr int kPasses = 4;
constexpr float kLanguageWeight = 6.5F;  // PocketSphinx's default -lw, as ps_set_jsgf_string uses

}  // namespace

Result<std::unique_ptr<SpeechRecognizer>> SpeechRecognizer::open(const RecognizerModel& model) {
  for (const auto& path : {model.acoustic, model.dictionary})
    if (!std::filesystem::exists(path))
      return Error{path, "", "no speech model here (Debian: apt-get install pocketsphinx-en-us)"};
  // PocketSphinx logs every step to stderr; what fails comes back as a value instead.
  err_set_logfp(nullptr);
  cmd_ln_t* config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", model.acoustic.c_str(), "-dict",
                                 model.dictionary.c_str(), "-logfn", "/dev/null", "-remove_silence",
                                 "no", nullptr);
  if (!config) return Error{model.acoustic, "", "PocketSphinx refused its configuration"};
  ps_decoder_t* decoder = ps_init(config);
  cmd_ln_free_r(config);  // the decoder keeps its own reference
  if (!decoder) return Error{model.acoustic, "", "PocketSphinx could not load the model"};
  return std::unique_ptr<SpeechRecognizer>(new SpeechRecognizer(decoder));
}

SpeechRecognizer::~SpeechRecognizer() {
  ps_free(decoder_);
}

Result<bool> SpeechRecognizer::use_domain(const Domain& domain) {
  std::lock_guard lock(mutex_);
  const auto pronounceable = [this](const std::string& word) {
    char* phones = ps_lookup_word(decoder_, word.c_str());
    if (!phones) return false;
    ckd_free(phones);
    return true;
  };
  SpeechGrammar g = speech_grammar(domain, pronounceable);
  // Parsed and compiled here, not by ps_set_jsgf_string, which never frees the parsed grammar
  // (about 40 kB a domain, by valgrind).
  jsgf_t* jsgf = jsgf_parse_string(g.jsgf.c_str(), nullptr);
  if (!jsgf) return Error{domain.name, "", "PocketSphinx could not parse the domain's grammar"};
  jsgf_rule_t* rule = jsgf_get_public_rule(jsgf);
  fsg_model_t* fsg =
      rule ? jsgf_build_fsg(jsgf, rule, ps_get_logmath(decoder_), kLanguageWeight) : nullptr;
  const bool set =
      fsg && ps_set_fsg(decoder_, kSearch, fsg) >= 0 && ps_set_search(decoder_, kSearch) >= 0;
  if (fsg) fsg_model_free(fsg);  // the search keeps its own reference
  jsgf_grammar_free(jsgf);
  if (!set) return Error{domain.name, "", "PocketSphinx refused the domain's grammar"};
  grammar_ = std::move(g);
  return true;
}

Heard SpeechRecognizer::recognize(const std::vector<std::int16_t>& samples) {
  std::lock_guard lock(mutex_);
  Heard heard;
  if (grammar_.jsgf.empty() || samples.empty()) return heard;
  // Live cepstral mean normalisation adapts to the voice and the channel as it hears: the
  // utterance is heard again until two passes agree (at most kPasses), so the first utterance
  // of a new speaker is heard as well as the next.
  std::string last;
  for (int pass = 0; pass < kPasses; ++pass) {
    if (ps_start_utt(decoder_) < 0) return heard;
    ps_process_raw(decoder_, samples.data(), samples.size(), FALSE, FALSE);
    ps_end_utt(decoder_);
    int32 ignored = 0;
    const char* h = ps_get_hyp(decoder_, &ignored);
    const std::string now = h ? h : "";
    if (pass > 0 && now == last) break;
    last = now;
  }
  int32 score = 0;
  const char* hyp = ps_get_hyp(decoder_, &score);
  if (!hyp || !*hyp) return heard;
  heard.words = hyp;
  heard.text = as_written(grammar_, heard.words);
  heard.confidence = logmath_exp(ps_get_logmath(decoder_), ps_get_prob(decoder_));
  return heard;
}

SpeechGrammar SpeechRecognizer::grammar() const {
  std::lock_guard lock(mutex_);
  return grammar_;
}

}  // namespace situate::speech
