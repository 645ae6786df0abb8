#pragma once
// Interpretation (IOCA, the paper's Figure 5): what a person said, as transcribed, into the
// terms the task structure's expectations are about. The vocabulary is the domain's own:
// its items ("orange juice" for orange_juice, plurals), its locations ("shelf one", "shelf 1",
// "the drinks shelf" by category, "room 101", "the customer"), and a small fixed set of words
// for asking (bring, want, get, ...), reporting (put, placed, left, ...), saying where
// something is (is, are, 's) and asking about it (where, what, is there ..., do you have ...).
//
// An utterance is one of three kinds, and only a request ever yields request terms:
//   a request, one request(I) per unit asked for (one..ten, "2", "a couple of"):
//     "bring me a soda please"                   -> request(soda)
//     "could I get two sodas and a beer?"        -> request(soda), request(soda), request(beer)
//   a report of where things were put or are (the assistant's; report(I,L)):
//     "I put the beer on shelf one"              -> report(beer,shelf1)
//     "I left soup and beer on the drinks shelf" -> report(soup,shelf1), report(beer,shelf1)
//     "the cereal is on shelf two"               -> report(cereal,shelf2)
//   a question about where things are (where(I)) or what is at a place (what_at(L)):
//     "where is the soup?", "do you have beer?"  -> where(soup) / where(beer)
//     "what is on shelf two?"                    -> what_at(shelf2)
//
// A word it does not know is never guessed at: the result has no meaning, the unknown words,
// and the question to ask back. So is an utterance it cannot make into one of the three kinds,
// a request for more than kMaxUnits things, and an item and a place without a verb ("soda on
// shelf one": to be brought, or said to be there?).
// Pure: no I/O, the same words give the same answer.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "inference/domain.hpp"
#include "inference/state.hpp"
#include "inference/term.hpp"

namespace situate {

enum class Utterance { kUnknown, kRequest, kReport, kQuestion };
std::string_view to_string(Utterance u);  // "unknown", "request", "report", "question"

struct Interpretation {
  // What the person did, as far as it was understood; kUnknown when not even that. Set also
  // when the rest was not understood ("I put the soda": a report, but where?).
  Utterance kind = Utterance::kUnknown;
  std::vector<Term> meaning;         // empty: not understood
  std::vector<std::string> unknown;  // the words that are not in the vocabulary
  std::string clarification;         // what to ask back when not understood
  bool understood() const { return !meaning.empty(); }
};

// At most kMaxTranscriptBytes of `transcript` are read; longer ones are not understood.
inline constexpr std::size_t kMaxTranscriptBytes = 2000;
// At most this many units in one request ("ten sodas"); more is asked back, not cut.
inline constexpr int kMaxUnits = 10;

Interpretation interpret(const Domain& domain, std::string_view transcript);

// The words interpret() knows, for a recognizer's grammar (robot/speech/grammar.hpp): the
// domain's phrases by what they name, each a sequence of lower-case words ("orange juice",
// "sodas", "shelf one", "the drinks shelf" as {"drinks", "shelf"}), and its fixed words by use.
struct InterpretedWords {
  std::vector<std::vector<std::string>> items;    // an item as its id says it ("orange juice")
  std::vector<std::vector<std::string>> plurals;  // its plurals ("orange juices")
  std::vector<std::vector<std::string>> places;   // a place by its id, number, ordinal, category
  std::vector<std::string> place_nouns;           // "shelf", "shelves" ("which shelf ...")
  std::vector<std::string> asking;                // bring, get, want, ...
  std::vector<std::string> reporting;             // put, placed, left, ...
  std::vector<std::string> quantities;            // one .. ten (kMaxUnits), "couple"
};
InterpretedWords interpreted_words(const Domain& domain);

// The answer to a question (kind kQuestion) in plain words, from what the robot believes: where
// each item asked about is (in its hands, at the places it believes), what it believes is at a
// place asked about. "I believe the soup is at shelf2." "I do not know where the beer is."
std::string answer(const Interpretation& question, const std::vector<Placement>& beliefs,
                   const std::map<std::string, std::string>& holding = {});

}  // namespace situate
