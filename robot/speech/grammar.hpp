#pragma once
// The recognizer's grammar (IOCA recognition, robot/speech/recognizer.hpp), generated from the
// running domain: what interpretation understands (robot/interpretation.hpp), as JSGF. Its
// items and their plurals, its places (by id, number, ordinal, category), quantities, and the
// shapes of a request ("could I get two sodas and a beer please"), a report ("I put the beer
// on shelf one", "the soup is on shelf two"), a question ("where is the soup", "do you have
// beer", "what is on shelf two") and an answer (yes, no). A recognizer that hears only what
// the grammar allows hears the domain's words, not the general language's.
// Pure: the same domain gives the same grammar.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "inference/domain.hpp"

namespace situate::speech {

struct SpeechGrammar {
  std::string jsgf;                // "#JSGF V1.0; grammar situate; public <utterance> = ...;"
  std::vector<std::string> words;  // every word it may hear, sorted, each once
  // Phrases left out: a word of theirs cannot be pronounced (not in the recognizer's
  // dictionary), e.g. an item named in letters no dictionary has.
  std::vector<std::string> left_out;
  // How a multi-digit number is said, to the words interpretation reads: "room one oh one" is
  // written "room 101". Applied to what was heard, longest first.
  std::vector<std::pair<std::string, std::string>> written;
};

// `pronounceable`: whether the recognizer can hear a word (lower case); every word when empty.
SpeechGrammar speech_grammar(const Domain& domain,
                             const std::function<bool(const std::string&)>& pronounceable = {});

// What was heard, as interpretation reads it: the grammar's `written` forms applied.
std::string as_written(const SpeechGrammar& grammar, const std::string& heard);

}  // namespace situate::speech
