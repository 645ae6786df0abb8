#include "inference/diagnosis/key_bound.hpp"

#include <algorithm>

namespace situate::diagnosis {

namespace {

// Whether `token`, starting at `at` in a key that agrees with `incumbent` before `at`, makes
// that key larger whatever follows: it differs from the incumbent's text there by a larger
// character, or the incumbent ends inside it.
bool larger_whatever_follows(const std::string& token, const std::string& incumbent,
                             std::size_t at) {
  for (std::size_t j = 0; j < token.size(); ++j) {
    if (at + j >= incumbent.size()) return true;  // the incumbent is a prefix: it is smaller
    if (token[j] != incumbent[at + j]) return token[j] > incumbent[at + j];
  }
  return false;  // the token is the incumbent's text there: undecided
}

}  // namespace

bool KeyBound::may_beat(const std::string& incumbent, const std::vector<int>& order,
                        const std::vector<std::string>& visit, const std::vector<Token>& placed,
                        const std::vector<Token>& possible) {
  const std::size_t n = visit.size();
  at_.resize(n);
  by_context_.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    at_[c].clear();
    by_context_[c].clear();
  }
  start_.assign(n, 0);
  in_order_.assign(n, 0);
  for (const int c : order) in_order_[static_cast<std::size_t>(c)] = 1;
  sorted_.clear();
  for (const auto& t : placed) sorted_.push_back(&t);
  std::sort(sorted_.begin(), sorted_.end(),
            [](const Token* a, const Token* b) { return a->rank < b->rank; });
  // The partial key, and where each context's segment starts in it.
  for (const Token* t : sorted_) by_context_[static_cast<std::size_t>(t->context)].push_back(t);
  key_.clear();
  for (const int c : order) {
    const auto uc = static_cast<std::size_t>(c);
    start_[uc] = key_.size();
    key_ += visit[uc];
    for (const Token* t : by_context_[uc]) {
      key_ += *t->text;
      at_[uc].emplace_back(t->rank, key_.size());  // the key's length after this token
    }
  }
  const auto [mine, theirs] =
      std::mismatch(key_.begin(), key_.end(), incumbent.begin(), incumbent.end());
  if (mine == key_.end()) return true;  // a prefix of the incumbent's key (or it): undecided
  if (theirs != incumbent.end() && *mine < *theirs) return true;
  const auto d = static_cast<std::size_t>(mine - key_.begin());
  // Larger at d: only an insertion at or before d can change that.
  for (const Token& t : possible) {
    const auto uc = static_cast<std::size_t>(t.context);
    if (!in_order_[uc]) return true;  // it would change the contexts visited: undecided
    std::size_t at = start_[uc] + visit[uc].size();
    for (const auto& [rank, end] : at_[uc]) {
      if (rank > t.rank) break;
      at = end;
    }
    if (at <= d && !larger_whatever_follows(*t.text, incumbent, at)) return true;
  }
  return false;
}

}  // namespace situate::diagnosis
