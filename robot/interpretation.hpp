#pragma once
// Interpretation (IOCA, the paper's Figure 5): what a person said, as transcribed, into the
// terms the task structure's expectations are about. The vocabulary is the domain's own:
// its items ("orange juice" for orange_juice, plurals), its locations ("shelf one", "shelf 1",
// "the drinks shelf" by category, "the customer"), and a small fixed set of words for asking
// (bring, want, get, ...) and reporting (put, placed, left, ...).
//
//   "bring me a soda please"          -> request(soda)
//   "I put the beer on shelf one"     -> report(beer,shelf1)
//   "I left soup and beer on the drinks shelf" -> report(soup,shelf1), report(beer,shelf1)
//
// A word it does not know is never guessed at: the result has no meaning, the unknown words,
// and the question to ask back. So is an utterance it cannot make into a request or a report.
// Pure: no I/O, the same words give the same answer.
#include <string>
#include <string_view>
#include <vector>

#include "inference/domain.hpp"
#include "inference/term.hpp"

namespace situate {

struct Interpretation {
  std::vector<Term> meaning;          // empty: not understood
  std::vector<std::string> unknown;   // the words that are not in the vocabulary
  std::string clarification;          // what to ask back when not understood
  bool understood() const { return !meaning.empty(); }
};

// At most kMaxTranscriptBytes of `transcript` are read; longer ones are not understood.
inline constexpr std::size_t kMaxTranscriptBytes = 2000;

Interpretation interpret(const Domain& domain, std::string_view transcript);

}  // namespace situate
