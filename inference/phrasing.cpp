// The robot's words from phrase templates: matching, filling, the readable defaults.
#include "inference/phrasing.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <vector>

#include "inference/unit.hpp"

namespace situate {
namespace {

bool variable_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

std::string spaced(std::string_view id) {
  std::string s(id);
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

// "shelf1" -> "shelf 1", "room_101" -> "room 101"; anything else as it is, spaced.
std::string place_words(std::string_view id) {
  std::size_t i = id.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(id[i - 1]))) --i;
  if (i == 0 || i == id.size()) return spaced(id);
  std::string noun = spaced(id.substr(0, i));
  if (noun.back() != ' ') noun += ' ';
  return noun + std::string(id.substr(i));
}

std::string capitalised(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

// `text` with each {V} replaced by the words for V's binding (phrase_fault found none unbound).
std::string filled(const Domain& domain, const std::string& text, const Bindings& b) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '{') {
      out += text[i];
      continue;
    }
    const std::size_t close = text.find('}', i);
    const std::string name = text.substr(i + 1, close - i - 1);
    if (const Term* v = b.find(name)) out += words_for(domain, *v);
    i = close;
  }
  return out;
}

// How open a pattern is: its variables, `_` counted each time.
std::size_t openness(const Term& t) {
  if (t.is_variable()) return 1;
  std::size_t n = 0;
  for (const auto& a : t.args) n += openness(a);
  return n;
}

// The phrase of `phrases` that matches `said` with the fewest variables (the first of those),
// filled; nothing when none matches.
std::optional<std::string> phrased(const Domain& domain, const std::vector<PhraseTemplate>& phrases,
                                   const Term& said) {
  const PhraseTemplate* best = nullptr;
  Bindings best_b;
  std::size_t best_vars = 0;
  for (const PhraseTemplate& p : phrases) {
    Bindings b;
    if (!match(p.pattern, said, b)) continue;
    const std::size_t vars = openness(p.pattern);
    if (best && vars >= best_vars) continue;
    best = &p;
    best_b = std::move(b);
    best_vars = vars;
  }
  if (!best) return std::nullopt;
  return capitalised(filled(domain, best->text, best_b));
}

PhraseTemplate built_in(std::string_view pattern, std::string text) {
  return {parse_term(pattern).value(), std::move(text)};
}

// What an order's status says when the domain has no phrase for it.
const std::vector<PhraseTemplate>& default_order_phrases() {
  static const std::vector<PhraseTemplate> phrases = {
      built_in("order_accepted(I)", "Your order for the {I} is in the queue."),
      built_in("order_in_progress(I)", "I am getting the {I} for you."),
      built_in("order_delivered(I)", "Here is your {I}."),
      built_in("order_failed(I,_)", "Sorry, I could not bring you the {I}."),
      built_in("order_failed(I,cancelled)", "Your order for the {I} was cancelled."),
      built_in("order_failed(I,reset)",
               "Sorry, your order for the {I} was dropped when the store was reset."),
  };
  return phrases;
}

}  // namespace

std::string phrase_fault(const PhraseTemplate& phrase) {
  const std::vector<std::string> vars = variables_of(phrase.pattern);
  const std::string& t = phrase.text;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '}')
      return "a '}' at column " + std::to_string(i + 1) + " closes no '{' in \"" + t + "\"";
    if (t[i] != '{') continue;
    const std::size_t close = t.find('}', i);
    if (close == std::string::npos)
      return "the '{' at column " + std::to_string(i + 1) + " is never closed in \"" + t + "\"";
    const std::string name = t.substr(i + 1, close - i - 1);
    const bool is_name = !name.empty() &&
                         (std::isupper(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
                         std::all_of(name.begin(), name.end(), variable_char);
    if (!is_name || name == "_" || std::find(vars.begin(), vars.end(), name) == vars.end()) {
      std::string known;
      for (const auto& v : vars) known += (known.empty() ? "" : ", ") + v;
      return "'{" + name + "}' names no variable of '" + phrase.pattern.str() + "' (" +
             (known.empty() ? std::string("it has none") : "its variables: " + known) + ")";
    }
    i = close;
  }
  return "";
}

std::string words_for(const Domain& domain, const Term& t) {
  if (t.is_atom()) {
    if (domain.item(t.functor)) return spaced(product_of(t.functor));
    if (domain.location(t.functor)) return place_words(t.functor);
  }
  std::string out = spaced(t.functor);
  for (const auto& a : t.args) out += " " + words_for(domain, a);
  return out;
}

std::string sentence(const Domain& domain, const Term& said) {
  if (auto s = phrased(domain, domain.phrases, said)) return std::move(*s);
  return capitalised(words_for(domain, said)) + ".";
}

std::optional<Term> order_end(std::string_view reason) {
  if (reason.starts_with("cancelled")) return Term("cancelled");
  if (reason.find("reset the world") != std::string_view::npos) return Term("reset");
  constexpr std::string_view kMetBy = " met by ";
  const std::size_t at = reason.find(kMetBy);
  if (at == std::string_view::npos) return std::nullopt;
  std::string_view rest = reason.substr(at + kMetBy.size());
  rest = rest.substr(0, rest.find(' '));
  while (!rest.empty() && (rest.back() == ':' || rest.back() == ',')) rest.remove_suffix(1);
  auto t = parse_term(rest);
  if (!t || !t->is_ground()) return std::nullopt;
  return std::move(t).value();
}

std::string order_sentence(const Domain& domain, std::string_view item, std::string_view status,
                           std::string_view reason) {
  const Term it{std::string(item)};
  Term said("order_" + std::string(status), {it});
  if (status == "failed") said.args.push_back(order_end(reason).value_or(Term("unknown")));
  // The domain's phrases and the defaults together, the domain's first: its order_failed(I,_)
  // is said for a failure it has no closer phrase for, a cancellation still as one.
  std::vector<PhraseTemplate> phrases = domain.phrases;
  phrases.insert(phrases.end(), default_order_phrases().begin(), default_order_phrases().end());
  if (auto s = phrased(domain, phrases, said)) return std::move(*s);
  return capitalised("your order for the " + words_for(domain, it) + " is " + spaced(status)) + ".";
}

}  // namespace situate
