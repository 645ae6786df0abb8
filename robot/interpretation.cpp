#include "robot/interpretation.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>

namespace situate {

namespace {

enum class Kind { kItem, kLocation };

struct Phrase {
  std::vector<std::string> words;
  Kind kind;
  std::string id;
};

constexpr std::array<std::string_view, 10> kNumbers = {"zero", "one", "two", "three", "four",
                                                       "five", "six", "seven", "eight", "nine"};
constexpr std::array<std::string_view, 10> kOrdinals = {"zeroth", "first", "second", "third", "fourth",
                                                        "fifth", "sixth", "seventh", "eighth", "ninth"};

const std::set<std::string, std::less<>>& request_words() {
  static const std::set<std::string, std::less<>> w = {"bring", "get", "want", "give", "need", "fetch",
                                                       "have", "like", "order", "buy", "find"};
  return w;
}
const std::set<std::string, std::less<>>& report_words() {
  static const std::set<std::string, std::less<>> w = {"put", "placed", "place", "left", "leave", "stocked",
                                                       "moved", "dropped", "set"};
  return w;
}
// Words that carry no meaning here: articles, courtesy, pronouns, prepositions, auxiliaries.
const std::set<std::string, std::less<>>& filler_words() {
  static const std::set<std::string, std::less<>> w = {
      "a",     "an",    "the",   "me",     "please", "i",     "i'd",   "i'm",  "i've",   "would", "could",
      "can",   "you",   "some",  "of",     "for",    "my",    "and",   "also", "there",  "is",    "are",
      "it",    "them",  "on",    "at",     "in",     "onto",  "to",    "from", "just",   "now",   "thanks",
      "thank", "hello", "hi",    "robot",  "golem",  "we",    "we've", "have", "has",    "been",  "do",
      "will",  "let's", "let",   "us",     "go",     "with",  "your",  "our",  "that",   "this",  "these",
      "those", "here",  "ok",    "okay",   "yes",    "hey",   "kindly", "maybe", "too",  "as",    "well",
      "then",  "into",  "back",  "over",   "by",     "one's", "all",   "both", "'s"};
  return w;
}

bool is_number(const std::string& w) {
  if (std::find(kNumbers.begin(), kNumbers.end(), w) != kNumbers.end()) return true;
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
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

// "shelf2" -> {"shelf", 2}; otherwise nothing.
bool numbered(const std::string& id, std::string& noun, int& n) {
  std::size_t i = id.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(id[i - 1]))) --i;
  if (i == 0 || i == id.size() || id.size() - i > 1) return false;  // one digit: spoken forms below
  noun = id.substr(0, i);
  if (!noun.empty() && noun.back() == '_') noun.pop_back();
  n = id[i] - '0';
  return !noun.empty();
}

std::vector<Phrase> vocabulary(const Domain& d) {
  std::vector<Phrase> v;
  for (const auto& it : d.items) {
    auto w = split_id(it.id);
    v.push_back({w, Kind::kItem, it.id});
    auto plural = w;
    plural.back() += plural.back().back() == 's' ? "es" : "s";
    v.push_back({plural, Kind::kItem, it.id});
  }
  for (const auto& l : d.locations) {
    v.push_back({split_id(l.id), Kind::kLocation, l.id});
    std::string noun;
    int n = 0;
    if (numbered(l.id, noun, n)) {
      v.push_back({{noun, std::to_string(n)}, Kind::kLocation, l.id});
      v.push_back({{noun, std::string(kNumbers[static_cast<std::size_t>(n)])}, Kind::kLocation, l.id});
      v.push_back({{std::string(kOrdinals[static_cast<std::size_t>(n)]), noun}, Kind::kLocation, l.id});
    }
  }
  // "the drinks shelf": the location where a category belongs, by the location's noun.
  for (const auto& c : d.categories) {
    std::string noun;
    int n = 0;
    if (numbered(c.location, noun, n)) v.push_back({{c.id, noun}, Kind::kLocation, c.location});
  }
  // Longest first, so "orange juice" wins over "orange".
  std::stable_sort(v.begin(), v.end(), [](const Phrase& a, const Phrase& b) { return a.words.size() > b.words.size(); });
  return v;
}

std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    while (!cur.empty() && cur.back() == '\'') cur.pop_back();
    while (!cur.empty() && cur.front() == '\'') cur.erase(cur.begin());
    if (!cur.empty()) out.push_back(cur);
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
  for (std::size_t i = 0; i < w.size(); ++i) s += (i ? (i + 1 == w.size() ? " and " : ", ") : "") + ("'" + w[i] + "'");
  return s;
}

Interpretation not_understood(std::string question) {
  Interpretation r;
  r.clarification = std::move(question);
  return r;
}

}  // namespace

Interpretation interpret(const Domain& domain, std::string_view transcript) {
  if (transcript.size() > kMaxTranscriptBytes)
    return not_understood("That was too long for me. Could you say it in a few words?");
  const auto words = words_of(transcript);
  if (words.empty()) return not_understood("I did not hear anything. What would you like?");
  const auto vocab = vocabulary(domain);

  std::vector<std::string> items, locations, unknown;
  bool asks = false, reports = false;
  for (std::size_t i = 0; i < words.size();) {
    const Phrase* found = nullptr;
    for (const auto& p : vocab) {
      if (i + p.words.size() > words.size()) continue;
      if (std::equal(p.words.begin(), p.words.end(), words.begin() + static_cast<std::ptrdiff_t>(i))) {
        found = &p;
        break;
      }
    }
    if (found) {
      auto& into = found->kind == Kind::kItem ? items : locations;
      if (std::find(into.begin(), into.end(), found->id) == into.end()) into.push_back(found->id);
      i += found->words.size();
      continue;
    }
    const std::string& w = words[i++];
    if (request_words().count(w)) asks = true;
    else if (report_words().count(w)) reports = true;
    else if (is_number(w) || filler_words().count(w)) continue;  // quantities carry no meaning here
    else if (std::find(unknown.begin(), unknown.end(), w) == unknown.end())
      unknown.push_back(w);
  }

  Interpretation r;
  r.unknown = unknown;
  if (!unknown.empty()) {
    r.clarification = "Sorry, I do not know the word" + std::string(unknown.size() > 1 ? "s " : " ") +
                      quoted_list(unknown) + ". Could you say it another way?";
    return r;
  }
  if (reports) {
    if (items.empty()) r.clarification = "What did you put there?";
    else if (locations.empty()) r.clarification = "Where did you put it?";
    else if (locations.size() > 1) r.clarification = "Which place did you mean: " + quoted_list(locations) + "?";
    else
      for (const auto& it : items) r.meaning.push_back(Term("report", {Term(it), Term(locations.front())}));
    return r;
  }
  if (items.empty()) {
    r.clarification = asks ? "What would you like me to bring?" : "Sorry, I did not understand. What would you like?";
    return r;
  }
  for (const auto& it : items) r.meaning.push_back(Term("request", {Term(it)}));
  return r;
}

}  // namespace situate
