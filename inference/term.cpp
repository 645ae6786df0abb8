#include "inference/term.hpp"

#include <cctype>
#include <functional>

namespace situate {

bool Term::is_variable() const {
  if (!args.empty() || functor.empty()) return false;
  const char c = functor.front();
  return c == '_' || std::isupper(static_cast<unsigned char>(c)) != 0;
}

bool Term::is_ground() const {
  if (is_variable()) return false;
  for (const auto& a : args)
    if (!a.is_ground()) return false;
  return true;
}

namespace {
// A quoted atom ('a b', '') prints quoted when its text is not a plain name, so that
// parse_term(t.str()) gives t back (found by tests/fuzz/fuzz_term.cpp).
std::string functor_text(const std::string& f) {
  bool plain = !f.empty();
  for (const char c : f)
    plain = plain &&
            (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.');
  return plain ? f : "'" + f + "'";
}
}  // namespace

std::string Term::str() const {
  if (args.empty()) return functor_text(functor);
  std::string out = functor_text(functor);
  out += '(';
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i) out += ',';
    out += args[i].str();
  }
  out += ')';
  return out;
}

// NOLINTBEGIN(modernize-use-nullptr): clang-tidy 14 reads `c != 0` on an ordering as a pointer
std::strong_ordering operator<=>(const Term& a, const Term& b) {
  if (auto c = a.functor <=> b.functor; c != 0) return c;
  if (auto c = a.args.size() <=> b.args.size(); c != 0) return c;
  for (std::size_t i = 0; i < a.args.size(); ++i)
    if (auto c = a.args[i] <=> b.args[i]; c != 0) return c;
  return std::strong_ordering::equal;
}
// NOLINTEND(modernize-use-nullptr)

namespace {

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  Result<Term> parse_all() {
    skip_space();
    auto t = parse_one(0);
    if (!t) return t;
    skip_space();
    if (pos_ != s_.size())
      return fail("unexpected '" + std::string(1, s_[pos_]) + "' after the term");
    return t;
  }

 private:
  static constexpr int kMaxDepth = 64;

  Error fail(const std::string& what) const {
    return Error{"", "",
                 what + " (column " + std::to_string(pos_ + 1) + " of '" + std::string(s_) + "')"};
  }

  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }

  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  }

  Result<Term> parse_one(int depth) {
    if (depth > kMaxDepth) return fail("term nested too deeply");
    skip_space();
    if (pos_ >= s_.size()) return fail("a term was expected");
    std::string name;
    if (s_[pos_] == '\'') {  // quoted atom: any text but a quote
      ++pos_;
      while (pos_ < s_.size() && s_[pos_] != '\'') name += s_[pos_++];
      if (pos_ >= s_.size()) return fail("unterminated quoted atom");
      ++pos_;
    } else {
      while (pos_ < s_.size() && name_char(s_[pos_])) name += s_[pos_++];
      if (name.empty()) return fail("a name was expected");
    }
    Term t(std::move(name));
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == '(') {
      if (t.is_variable()) return fail("a variable cannot take arguments");
      ++pos_;
      for (;;) {
        auto arg = parse_one(depth + 1);
        if (!arg) return arg;
        t.args.push_back(std::move(arg.value()));
        skip_space();
        if (pos_ < s_.size() && s_[pos_] == ',') {
          ++pos_;
          continue;
        }
        if (pos_ < s_.size() && s_[pos_] == ')') {
          ++pos_;
          break;
        }
        return fail("',' or ')' was expected");
      }
    }
    return t;
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

}  // namespace

Result<Term> parse_term(std::string_view text) {
  return Parser(text).parse_all();
}

const Term* Bindings::find(std::string_view var) const {
  for (const auto& [k, v] : items_)
    if (k == var) return &v;
  return nullptr;
}

namespace {
bool match_into(const Term& p, const Term& g, Bindings& b) {
  if (p.is_variable()) {
    if (p.is_anonymous()) return true;
    if (const Term* bound = b.find(p.functor)) return *bound == g;
    b.bind(p.functor, g);
    return true;
  }
  if (p.functor != g.functor || p.args.size() != g.args.size()) return false;
  for (std::size_t i = 0; i < p.args.size(); ++i)
    if (!match_into(p.args[i], g.args[i], b)) return false;
  return true;
}

void collect_vars(const Term& t, std::vector<std::string>& out) {
  if (t.is_variable()) {
    if (!t.is_anonymous()) {
      for (const auto& v : out)
        if (v == t.functor) return;
      out.push_back(t.functor);
    }
    return;
  }
  for (const auto& a : t.args) collect_vars(a, out);
}
}  // namespace

bool match(const Term& pattern, const Term& ground, Bindings& b) {
  const std::size_t mark = b.size();
  if (match_into(pattern, ground, b)) return true;
  b.truncate(mark);
  return false;
}

Term substitute(const Term& pattern, const Bindings& b) {
  if (pattern.is_variable()) {
    if (const Term* v = b.find(pattern.functor)) return *v;
    return pattern;
  }
  Term out(pattern.functor);
  out.args.reserve(pattern.args.size());
  for (const auto& a : pattern.args) out.args.push_back(substitute(a, b));
  return out;
}

std::vector<std::string> variables_of(const Term& pattern) {
  std::vector<std::string> out;
  collect_vars(pattern, out);
  return out;
}

std::size_t TermHash::operator()(const Term& t) const noexcept {
  std::size_t h = std::hash<std::string>{}(t.functor);
  for (const auto& a : t.args) h = h * 1000003u ^ (*this)(a);
  return h;
}

}  // namespace situate
