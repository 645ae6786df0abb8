// The domain's grammar as JSGF: the rules below spell out interpretation's sentence shapes over
// the domain's own phrases.
#include "robot/speech/grammar.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>
#include <string_view>

#include "robot/interpretation.hpp"

namespace situate::speech {
namespace {

using Phrase = std::vector<std::string>;

constexpr std::array<std::string_view, 10> kDigitWords = {"zero", "one", "two",   "three", "four",
                                                          "five", "six", "seven", "eight", "nine"};

bool all_digits(const std::string& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  });
}

// A JSGF token a dictionary may have: lower-case letters and apostrophes.
bool token(const std::string& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(),
                                   [](char c) { return (c >= 'a' && c <= 'z') || c == '\''; });
}

std::string joined(const Phrase& p) {
  std::string s;
  for (const auto& w : p) s += (s.empty() ? "" : " ") + w;
  return s;
}

class Builder {
 public:
  explicit Builder(const std::function<bool(const std::string&)>& pronounceable)
      : pronounceable_(pronounceable) {}

  // The phrase, if every word can be said; else it is left out.
  bool admit(const Phrase& p) {
    for (const auto& w : p)
      if (!token(w) || (pronounceable_ && !pronounceable_(w))) {
        left_out_.insert(joined(p));
        return false;
      }
    for (const auto& w : p) words_.insert(w);
    return true;
  }

  // "( a b | c )" of the phrases admitted, each once; <VOID> when none is.
  std::string alternatives(const std::vector<Phrase>& phrases) {
    std::vector<std::string> alts;
    for (const auto& p : phrases)
      if (admit(p)) {
        const std::string s = joined(p);
        if (std::find(alts.begin(), alts.end(), s) == alts.end()) alts.push_back(s);
      }
    if (alts.empty()) return "<VOID>";
    std::string out = "(";
    for (std::size_t i = 0; i < alts.size(); ++i) out += (i ? " | " : " ") + alts[i];
    return out + " )";
  }

  std::vector<std::string> words() const { return {words_.begin(), words_.end()}; }
  std::vector<std::string> left_out() const { return {left_out_.begin(), left_out_.end()}; }

 private:
  const std::function<bool(const std::string&)>& pronounceable_;
  std::set<std::string> words_, left_out_;
};

std::vector<Phrase> phrases(std::initializer_list<std::string_view> list) {
  std::vector<Phrase> out;
  for (std::string_view s : list) {
    Phrase p;
    std::string cur;
    for (char c : s) {
      if (c == ' ') {
        if (!cur.empty()) p.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!cur.empty()) p.push_back(cur);
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Phrase> singles(const std::vector<std::string>& words) {
  std::vector<Phrase> out;
  out.reserve(words.size());
  for (const auto& w : words) out.push_back({w});
  return out;
}

}  // namespace

SpeechGrammar speech_grammar(const Domain& domain,
                             const std::function<bool(const std::string&)>& pronounceable) {
  const InterpretedWords known = interpreted_words(domain);
  SpeechGrammar g;
  Builder b(pronounceable);

  // A place whose number has several digits is said digit by digit: "room one oh one".
  std::vector<Phrase> places;
  const auto has_digit = [](const std::string& w) {
    return std::any_of(w.begin(), w.end(),
                       [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  };
  for (const auto& p : known.places) {
    // "shelf1" as one word is said as "shelf one", another phrase of the vocabulary.
    if (std::any_of(p.begin(), p.end(),
                    [&](const std::string& w) { return has_digit(w) && !all_digits(w); }))
      continue;
    if (std::none_of(p.begin(), p.end(), all_digits)) {
      places.push_back(p);
      continue;
    }
    if (p.size() < 2 || std::count_if(p.begin(), p.end(), all_digits) != 1) continue;
    const std::string& digits = *std::find_if(p.begin(), p.end(), all_digits);
    if (digits.size() < 2) continue;  // "shelf one" is in the vocabulary already
    for (const bool oh : {false, true}) {
      Phrase said;
      for (const auto& w : p) {
        if (!all_digits(w)) {
          said.push_back(w);
          continue;
        }
        for (char c : w)
          said.emplace_back(c == '0' && oh ? std::string_view("oh")
                                           : kDigitWords[static_cast<std::size_t>(c - '0')]);
      }
      places.push_back(said);
      g.written.emplace_back(joined(said), joined(p));
    }
  }
  std::sort(g.written.begin(), g.written.end(),
            [](const auto& x, const auto& y) { return x.first.size() > y.first.size(); });

  // One of a thing, or several: "a soda", "two sodas", "some biscuits" (an id said as a
  // plural has no other), never "a sodas".
  std::vector<Phrase> several;
  for (const auto& q : known.quantities)
    if (q != "one") several.push_back(q == "couple" ? Phrase{"a", "couple", "of"} : Phrase{q});
  several.push_back({"some"});
  several.push_back({"the"});

  const std::string nl = "\n";
  g.jsgf = "#JSGF V1.0;" + nl + "grammar situate;" + nl;
  g.jsgf +=
      "public <utterance> = [<opener>] ( <request> | <report> | <question> | <answer> );" + nl;
  g.jsgf += "<opener> = " +
            b.alternatives(
                phrases({"hello", "hi", "excuse me", "hey robot", "please", "sorry", "okay"})) +
            ";" + nl;
  g.jsgf += "<item> = " + b.alternatives(known.items) + ";" + nl;
  // PocketSphinx takes a <VOID> among alternatives for the whole grammar's: a rule that may be
  // empty is given another body or left unused. Plurals no dictionary has: said as the item.
  const std::string plurals = b.alternatives(known.plurals);
  g.jsgf += "<items> = " + (plurals == "<VOID>" ? std::string("<item>") : plurals) + ";" + nl;
  g.jsgf += "<place> = " + b.alternatives(places) + ";" + nl;
  g.jsgf += "<one> = " + b.alternatives(phrases({"a", "an", "one", "the", "some"})) + ";" + nl;
  g.jsgf += "<several> = " + b.alternatives(several) + ";" + nl;
  g.jsgf += "<thing> = [<one>] <item> | [<several>] ( <items> | <item> );" + nl;
  g.jsgf += "<things> = <thing> ( and <thing> )*;" + nl;
  g.jsgf += "<modal> = " +
            b.alternatives(phrases({"could i", "can i", "may i", "could you", "can you",
                                    "would you", "i would", "i", "please", "i would like to"})) +
            ";" + nl;
  // "like" only as "I would like": alone it is what an unclear "could I get" sounds like.
  std::vector<std::string> verbs;
  for (const auto& v : known.asking)
    if (v != "like") verbs.push_back(v);
  g.jsgf += "<verb> = " + b.alternatives(singles(verbs)) + ";" + nl;
  g.jsgf +=
      "<request> = [<modal>] <verb> [me] <things> [please]"
      " | [i] would like <things> [please] | <things> please;" +
      nl;
  g.jsgf += "<put> = " + b.alternatives(singles(known.reporting)) + ";" + nl;
  g.jsgf += "<at> = " + b.alternatives(phrases({"on", "in", "at", "onto", "into"})) + ";" + nl;
  g.jsgf +=
      "<report> = [i] [have] <put> <things> <at> [the] <place>"
      " | <thing> ( is | are ) <at> [the] <place>;" +
      nl;
  const std::string nouns = b.alternatives(singles(known.place_nouns));
  if (nouns != "<VOID>") g.jsgf += "<noun> = " + nouns + ";" + nl;
  g.jsgf +=
      "<question> = where ( is | are ) [the] ( <item> | <items> )"
      " | ( do | does ) you have [any] ( <item> | <items> )"
      " | ( is | are ) there [any] ( <item> | <items> )"
      " | what is <at> [the] <place>" +
      std::string(nouns != "<VOID>" ? " | which <noun> ( is | are ) [the] ( <item> | <items> ) <at>"
                                    : "") +
      ";" + nl;
  g.jsgf += "<answer> = " +
            b.alternatives(phrases({"yes", "no", "yes please", "no thanks", "no thank you"})) +
            ";" + nl;
  // The grammar's own words, beside the alternatives' (which admit() counted).
  for (const auto& w : {"the", "and", "me", "please", "i", "have", "is", "are", "where", "do",
                        "does", "you", "any", "there", "what", "which", "would", "like"})
    b.admit({w});
  g.words = b.words();
  g.left_out = b.left_out();
  return g;
}

std::string as_written(const SpeechGrammar& grammar, const std::string& heard) {
  std::string out = " " + heard + " ";
  for (const auto& [said, written] : grammar.written) {
    const std::string from = " " + said + " ";
    for (std::size_t at = out.find(from); at != std::string::npos; at = out.find(from, at + 1))
      out.replace(at, from.size(), " " + written + " ");
  }
  return out.substr(1, out.size() - 2);
}

}  // namespace situate::speech
