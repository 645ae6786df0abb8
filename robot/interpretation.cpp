#include "robot/interpretation.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>

namespace situate {

std::string_view to_string(Utterance u) {
  switch (u) {
    case Utterance::kRequest:
      return "request";
    case Utterance::kReport:
      return "report";
    case Utterance::kQuestion:
      return "question";
    case Utterance::kUnknown:
      break;
  }
  return "unknown";
}

namespace {

// kPlaceNoun: the noun of numbered places ("shelf" of shelf1), which names none of them
// ("which shelf is the soup on?").
enum class Kind { kItem, kLocation, kPlaceNoun };

struct Phrase {
  std::vector<std::string> words;
  Kind kind;
  std::string id;
};

using WordSet = std::set<std::string, std::less<>>;

constexpr std::array<std::string_view, 10> kNumbers = {"zero", "one", "two",   "three", "four",
                                                       "five", "six", "seven", "eight", "nine"};
constexpr std::array<std::string_view, 10> kOrdinals = {
    "zeroth", "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth"};
// How many: up to twenty in words (past kMaxUnits only to say that it is too many).
constexpr std::array<std::string_view, 21> kQuantities = {
    "zero",     "one",     "two",     "three",     "four",     "five",     "six",
    "seven",    "eight",   "nine",    "ten",       "eleven",   "twelve",   "thirteen",
    "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen", "twenty"};

const WordSet& request_words() {
  static const WordSet w = {"bring", "get",  "want",  "give", "need", "fetch",
                            "have",  "like", "order", "buy",  "find"};
  return w;
}
const WordSet& report_words() {
  static const WordSet w = {"put",     "placed", "place",   "left", "leave",
                            "stocked", "moved",  "dropped", "set"};
  return w;
}
// Saying where something is: "the cereal is on shelf two", "soup's on shelf 2".
const WordSet& copula_words() {
  static const WordSet w = {"is", "are", "'s", "was", "were"};
  return w;
}
// Asking: "where is ...", "what is on ...", "how many ...", "I'm looking for ...".
const WordSet& question_words() {
  static const WordSet w = {"where", "what", "whereabouts", "how", "looking"};
  return w;
}
// A question by its first word: "is there any soda?", "do you have beer?", "which shelf ...".
// Not the modals (can, could, would, will): "could I get a soda?" asks for one. Nor "which"
// further on: "bring me the soda which is on shelf one" asks for it.
const WordSet& question_openers() {
  static const WordSet w = {"is",   "are", "was", "were", "do",
                            "does", "did", "has", "have", "which"};
  return w;
}
// Said before the utterance proper: "excuse me, is there any soda?".
const WordSet& openers_to_skip() {
  static const WordSet w = {"hey",   "hi",   "hello", "robot",  "golem",  "excuse", "me",
                            "sorry", "ok",   "okay",  "please", "so",     "um",     "uh",
                            "oh",    "well", "yes",   "and",    "thanks", "thank",  "you"};
  return w;
}
// Words that carry no meaning here: articles, courtesy, pronouns, prepositions, auxiliaries.
const WordSet& filler_words() {
  static const WordSet w = {
      "a",     "an",    "the",  "me",      "please", "i",      "i'd",    "i'm",     "i've",
      "would", "could", "can",  "you",     "some",   "of",     "for",    "my",      "and",
      "also",  "there", "is",   "are",     "it",     "them",   "on",     "at",      "in",
      "onto",  "to",    "from", "just",    "now",    "thanks", "thank",  "hello",   "hi",
      "robot", "golem", "we",   "we've",   "have",   "has",    "been",   "do",      "will",
      "let's", "let",   "us",   "go",      "with",   "your",   "our",    "that",    "this",
      "these", "those", "here", "ok",      "okay",   "yes",    "hey",    "kindly",  "maybe",
      "too",   "as",    "well", "then",    "into",   "back",   "over",   "by",      "one's",
      "all",   "both",  "'s",   "any",     "got",    "does",   "did",    "was",     "were",
      "many",  "much",  "more", "another", "know",   "tell",   "wonder", "excuse",  "sorry",
      "so",    "um",    "uh",   "oh",      "look",   "kept",   "stored", "located", "see",
      "which"};
  return w;
}

bool contains_word(const std::vector<std::string>& list, const std::string& w) {
  return std::find(list.begin(), list.end(), w) != list.end();
}

// "two" -> 2, "2" -> 2, "couple" -> 2 ("a couple of"); -1 if not a quantity. Digits saturate
// past kMaxUnits' range, so "99999999999999999999" is just too many.
int quantity_of(const std::string& w) {
  if (w == "couple" || w == "pair") return 2;
  if (w == "dozen") return 12;
  if (const auto q = std::find(kQuantities.begin(), kQuantities.end(), w); q != kQuantities.end())
    return static_cast<int>(q - kQuantities.begin());
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  if (w.empty() || !std::all_of(w.begin(), w.end(), digit)) return -1;
  int n = 0;
  for (char c : w) n = std::min(1000, n * 10 + (c - '0'));
  return n;
}

std::vector<std::string> split_id(const std::string& id) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : id) {
    if (c == '_') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// "shelf2" -> {"shelf", "2"}, "room101" -> {"room", "101"}; otherwise nothing.
bool numbered(const std::string& id, std::string& noun, std::string& digits) {
  std::size_t i = id.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(id[i - 1]))) --i;
  if (i == 0 || i == id.size()) return false;
  noun = id.substr(0, i);
  if (!noun.empty() && noun.back() == '_') noun.pop_back();
  digits = id.substr(i);
  return !noun.empty();
}

bool is_vowel(char c) {
  return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u';
}

// The plurals of a noun: "soda" -> sodas, "glass" -> glasses, "battery" -> batteries,
// "loaf" -> loafs and loaves. A form nobody says is never heard, so a wrong extra is harmless.
std::vector<std::string> plurals(const std::string& w) {
  const auto ends = [&](std::string_view s) { return w.size() > s.size() && w.ends_with(s); };
  if (ends("s") || ends("x") || ends("z") || ends("ch") || ends("sh")) return {w + "es"};
  if (ends("y") && !is_vowel(w[w.size() - 2])) return {w.substr(0, w.size() - 1) + "ies", w + "s"};
  if (ends("fe")) return {w + "s", w.substr(0, w.size() - 2) + "ves"};
  if (ends("f")) return {w + "s", w.substr(0, w.size() - 1) + "ves"};
  return {w + "s"};
}

std::vector<Phrase> vocabulary(const Domain& d) {
  std::vector<Phrase> v;
  for (const auto& it : d.items) {
    auto w = split_id(it.id);
    if (w.empty()) continue;
    v.push_back({w, Kind::kItem, it.id});
    for (const auto& p : plurals(w.back())) {
      auto plural = w;
      plural.back() = p;
      v.push_back({plural, Kind::kItem, it.id});
    }
  }
  for (const auto& l : d.locations) {
    v.push_back({split_id(l.id), Kind::kLocation, l.id});
    std::string noun, digits;
    if (numbered(l.id, noun, digits)) {
      v.push_back({{noun}, Kind::kPlaceNoun, noun});
      for (const auto& p : plurals(noun)) v.push_back({{p}, Kind::kPlaceNoun, noun});
      v.push_back({{noun, digits}, Kind::kLocation, l.id});  // "shelf 2", "room 101"
      if (digits.size() == 1) {
        const auto n = static_cast<std::size_t>(digits[0] - '0');
        v.push_back({{noun, std::string(kNumbers[n])}, Kind::kLocation, l.id});
        v.push_back({{std::string(kOrdinals[n]), noun}, Kind::kLocation, l.id});
      }
    }
  }
  // "the drinks shelf": the location where a category belongs, by the location's noun.
  for (const auto& c : d.categories) {
    std::string noun, digits;
    if (numbered(c.location, noun, digits))
      v.push_back({{c.id, noun}, Kind::kLocation, c.location});
  }
  // Longest first, so "orange juice" wins over "orange" and "shelf two" over "two".
  std::stable_sort(v.begin(), v.end(), [](const Phrase& a, const Phrase& b) {
    return a.words.size() > b.words.size();
  });
  return v;
}

// Lower-case words; "soup's" and "where's" are two ("soup", "'s").
std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    while (!cur.empty() && cur.back() == '\'') cur.pop_back();
    while (!cur.empty() && cur.front() == '\'') cur.erase(cur.begin());
    if (cur.size() > 2 && cur.ends_with("'s")) {
      out.push_back(cur.substr(0, cur.size() - 2));
      out.emplace_back("'s");
    } else if (!cur.empty()) {
      out.push_back(cur);
    }
    cur.clear();
  };
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || ch == '\'')
      cur += static_cast<char>(std::tolower(c));
    else
      flush();
  }
  flush();
  return out;
}

std::string quoted_list(const std::vector<std::string>& w) {
  std::string s;
  for (std::size_t i = 0; i < w.size(); ++i)
    s += (i ? (i + 1 == w.size() ? " and " : ", ") : "") + ("'" + w[i] + "'");
  return s;
}

std::string spoken(const std::string& id) {
  std::string s = id;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

std::string capitalised(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

Interpretation not_understood(Utterance kind, std::string question) {
  Interpretation r;
  r.kind = kind;
  r.clarification = std::move(question);
  return r;
}

// What an utterance named, in the order it named it.
struct Named {
  std::vector<std::string> items;  // each once
  std::vector<int> units;          // per item: how many were asked for, summed over its mentions
  std::vector<int> mentions;       // per item: how often it was named
  std::vector<std::string> locations;
  std::string dangling;  // a quantity that no item followed ("bring me two")
};

}  // namespace

Interpretation interpret(const Domain& domain, std::string_view transcript) {
  if (transcript.size() > kMaxTranscriptBytes)
    return not_understood(Utterance::kUnknown,
                          "That was too long for me. Could you say it in a few words?");
  const auto words = words_of(transcript);
  if (words.empty())
    return not_understood(Utterance::kUnknown, "I did not hear anything. What would you like?");
  const auto vocab = vocabulary(domain);

  Named named;
  std::vector<std::string> unknown;
  bool asks = false, reports = false, says_where = false, wh = false;
  const bool question_mark = transcript.find('?') != std::string_view::npos;
  // A question by its first word past the greetings.
  bool opens_as_question = false;
  for (const auto& w : words) {
    if (openers_to_skip().count(w)) continue;
    opens_as_question = question_openers().count(w) > 0;
    break;
  }

  int pending = -1;  // a quantity waiting for its item
  std::string pending_word;
  for (std::size_t i = 0; i < words.size();) {
    const Phrase* found = nullptr;
    for (const auto& p : vocab) {
      if (i + p.words.size() > words.size()) continue;
      if (std::equal(p.words.begin(), p.words.end(),
                     words.begin() + static_cast<std::ptrdiff_t>(i))) {
        found = &p;
        break;
      }
    }
    if (found) {
      i += found->words.size();
      if (found->kind == Kind::kPlaceNoun) continue;
      if (found->kind == Kind::kLocation) {
        if (std::find(named.locations.begin(), named.locations.end(), found->id) ==
            named.locations.end())
          named.locations.push_back(found->id);
        if (pending >= 0 && named.dangling.empty()) named.dangling = pending_word;
        pending = -1;
        continue;
      }
      const int n = pending >= 0 ? pending : 1;
      pending = -1;
      const auto at = std::find(named.items.begin(), named.items.end(), found->id);
      if (at == named.items.end()) {
        named.items.push_back(found->id);
        named.units.push_back(n);
        named.mentions.push_back(1);
      } else {
        const auto k = static_cast<std::size_t>(at - named.items.begin());
        named.units[k] = std::min(1000, named.units[k] + n);
        ++named.mentions[k];
      }
      continue;
    }
    const std::string& w = words[i++];
    if (const int q = quantity_of(w); q >= 0) {
      if (pending >= 0 && named.dangling.empty()) named.dangling = pending_word;
      pending = q;
      pending_word = w;
      continue;
    }
    if (question_words().count(w))
      wh = true;
    else if (request_words().count(w))
      asks = true;
    else if (report_words().count(w))
      reports = true;
    else if (copula_words().count(w))
      says_where = true;
    else if (filler_words().count(w))
      continue;
    else if (std::find(unknown.begin(), unknown.end(), w) == unknown.end())
      unknown.push_back(w);
  }
  if (pending >= 0 && named.dangling.empty()) named.dangling = pending_word;

  Interpretation r;
  r.unknown = unknown;
  if (!unknown.empty()) {
    r.clarification = "Sorry, I do not know the word" +
                      std::string(unknown.size() > 1 ? "s " : " ") + quoted_list(unknown) +
                      ". Could you say it another way?";
    return r;
  }
  const auto& items = named.items;
  const auto& locations = named.locations;

  // A question never orders: "where is the soup?", "do you have beer?", "soup?".
  if (wh || opens_as_question || (question_mark && !asks && !reports)) {
    r.kind = Utterance::kQuestion;
    for (const auto& it : items) r.meaning.push_back(Term("where", {Term(it)}));
    if (items.empty())
      for (const auto& l : locations) r.meaning.push_back(Term("what_at", {Term(l)}));
    if (r.meaning.empty()) {
      r.clarification = "What would you like to know? You can ask me where something is";
      r.clarification += domain.items.empty()
                             ? std::string(".")
                             : ", e.g. 'where is the " + spoken(domain.items.front().id) + "?'";
    }
    return r;
  }
  // A report: what was put where, or where something is; how many does not matter.
  if (reports || (says_where && !asks)) {
    r.kind = Utterance::kReport;
    if (items.empty())
      r.clarification = reports ? "What did you put there?" : "What is there?";
    else if (locations.empty())
      r.clarification = reports ? "Where did you put it?"
                                : "Sorry, I did not understand: where is the " +
                                      spoken(items.front()) + "? Or would you like me to bring it?";
    else if (locations.size() > 1)
      r.clarification = "Which place did you mean: " + quoted_list(locations) + "?";
    else
      for (const auto& it : items)
        r.meaning.push_back(Term("report", {Term(it), Term(locations.front())}));
    return r;
  }
  if (items.empty()) {
    if (asks || !named.dangling.empty()) r.kind = Utterance::kRequest;
    r.clarification = !named.dangling.empty() ? capitalised(named.dangling) + " of what?"
                      : asks                  ? "What would you like me to bring?"
                                              : "Sorry, I did not understand. What would you like?";
    return r;
  }
  // An item and a place and no verb: to bring, or said to be there? Asked, not guessed.
  if (!asks && !locations.empty()) {
    r.clarification = "Would you like me to bring the " + spoken(items.front()) +
                      ", or are you telling me where it is?";
    return r;
  }
  r.kind = Utterance::kRequest;
  if (!named.dangling.empty()) {
    r.clarification = capitalised(named.dangling) + " of what?";
    return r;
  }
  int total = 0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (named.mentions[k] > 1) {
      r.clarification =
          "You named the " + spoken(items[k]) + " more than once: how many would you like?";
      return r;
    }
    if (named.units[k] == 0) {
      r.clarification = "How many of the " + spoken(items[k]) + " would you like?";
      return r;
    }
    total = std::min(1000, total + named.units[k]);
  }
  if (total > kMaxUnits) {
    r.clarification = "That is more than I can bring at once: at most " +
                      std::to_string(kMaxUnits) + " things in one go. Could you ask for fewer?";
    return r;
  }
  for (std::size_t k = 0; k < items.size(); ++k)
    for (int u = 0; u < named.units[k]; ++u) r.meaning.push_back(Term("request", {Term(items[k])}));
  return r;
}

InterpretedWords interpreted_words(const Domain& domain) {
  InterpretedWords out;
  for (auto& p : vocabulary(domain)) {
    if (p.kind == Kind::kPlaceNoun) {
      if (!contains_word(out.place_nouns, p.words.front()))
        out.place_nouns.push_back(p.words.front());
      continue;
    }
    auto& list = p.kind == Kind::kLocation   ? out.places
                 : p.words == split_id(p.id) ? out.items
                                             : out.plurals;
    if (std::find(list.begin(), list.end(), p.words) == list.end())
      list.push_back(std::move(p.words));
  }
  out.asking.assign(request_words().begin(), request_words().end());
  out.reporting.assign(report_words().begin(), report_words().end());
  for (int n = 1; n <= kMaxUnits; ++n)
    out.quantities.emplace_back(kQuantities[static_cast<std::size_t>(n)]);
  out.quantities.emplace_back("couple");
  return out;
}

namespace {

// "shelf1", "shelf1 and warehouse"
std::string and_list(const std::vector<std::string>& w) {
  std::string s;
  for (std::size_t i = 0; i < w.size(); ++i)
    s += (i ? (i + 1 == w.size() ? " and " : ", ") : "") + w[i];
  return s;
}

// "the soup is", "the biscuits are": a spoken name that ends as a plural does is one.
std::string the_item_is(const std::string& id) {
  const std::string s = spoken(id);
  const bool plural = s.size() > 2 && s.back() == 's' && s[s.size() - 2] != 's';
  return "the " + s + (plural ? " are" : " is");
}

}  // namespace

std::string answer(const Interpretation& question, const std::vector<Placement>& beliefs,
                   const std::map<std::string, std::string>& holding) {
  std::vector<std::string> sentences;
  for (const Term& t : question.meaning) {
    if (t.args.size() != 1) continue;
    const std::string id = t.args[0].str();
    if (t.functor == "where") {
      bool held = false;
      for (const auto& [arm, item] : holding) held = held || item == id;
      std::vector<std::string> at;
      for (const auto& p : beliefs)
        if (p.item == id && std::find(at.begin(), at.end(), p.location) == at.end())
          at.push_back(p.location);
      if (held && at.empty())
        sentences.push_back("I am holding the " + spoken(id) + ".");
      else if (held)
        sentences.push_back("I am holding the " + spoken(id) + ", and I believe there is more at " +
                            and_list(at) + ".");
      else if (!at.empty())
        sentences.push_back("I believe " + the_item_is(id) + " at " + and_list(at) + ".");
      else
        sentences.push_back("I do not know where " + the_item_is(id) + ".");
    } else if (t.functor == "what_at") {
      std::vector<std::string> there;
      for (const auto& p : beliefs)
        if (p.location == id && std::find(there.begin(), there.end(), p.item) == there.end())
          there.push_back(p.item);
      if (there.empty()) {
        sentences.push_back("I do not know of anything at " + id + ".");
        continue;
      }
      if (there.size() == 1) {
        sentences.push_back("I believe " + the_item_is(there.front()) + " at " + id + ".");
        continue;
      }
      std::vector<std::string> named;
      named.reserve(there.size());
      for (const auto& it : there) named.push_back("the " + spoken(it));
      sentences.push_back("I believe " + and_list(named) + " are at " + id + ".");
    }
  }
  std::string out;
  for (const auto& s : sentences) out += (out.empty() ? "" : " ") + s;
  return out;
}

}  // namespace situate
