#include "inference/diagnosis/key_bound.hpp"

#include <algorithm>
#include <cstring>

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

// The partial key is built context by context only up to its first difference from the
// incumbent's, d: a token inserted in a later context's segment goes after d, so it cannot
// change the comparison, and neither can the rest of the key.
bool KeyBound::may_beat(const std::string& incumbent, const std::vector<int>& order,
                        const std::vector<std::string>& visit, const std::vector<Token>& placed,
                        std::span<const Token> possible) {
  constexpr std::size_t kBeyond = static_cast<std::size_t>(-1);
  const std::size_t n = visit.size();
  at_.resize(n);
  by_context_.resize(n);
  for (std::size_t c = 0; c < n; ++c) by_context_[c].clear();
  start_.assign(n, kBeyond);
  in_order_.assign(n, 0);
  for (const int c : order) in_order_[static_cast<std::size_t>(c)] = 1;
  for (const auto& t : placed) by_context_[static_cast<std::size_t>(t.context)].push_back(&t);
  // Appends `text` to the partial key, comparing as it goes; true once it differs (the key then
  // as long as it agrees: d).
  std::size_t length = 0;  // of the partial key built
  bool differs = false, smaller = false;
  auto append = [&](const std::string& text) {
    const std::size_t room = std::min(text.size(), incumbent.size() - length);
    if (room == text.size() && std::memcmp(text.data(), incumbent.data() + length, room) == 0) {
      length += room;
      return false;
    }
    const auto [mine, theirs] =
        std::mismatch(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(room),
                      incumbent.begin() + static_cast<std::ptrdiff_t>(length));
    length += static_cast<std::size_t>(mine - text.begin());
    differs = true;
    smaller = length < incumbent.size() && *mine < *theirs;
    return true;
  };
  for (const int c : order) {
    const auto uc = static_cast<std::size_t>(c);
    start_[uc] = length;
    at_[uc].clear();
    if (append(visit[uc])) break;
    auto& mine = by_context_[uc];
    std::sort(mine.begin(), mine.end(),
              [](const Token* a, const Token* b) { return a->rank < b->rank; });
    for (const Token* t : mine) {
      if (append(*t->text)) {
        // The token the difference is in, and those after it: an insertion after them goes
        // after d.
        at_[uc].emplace_back(t->rank, kBeyond);
        break;
      }
      at_[uc].emplace_back(t->rank, length);  // the key's length after this token
    }
    if (differs) break;
  }
  if (!differs || smaller) return true;  // a prefix of the incumbent's key (or it), or smaller
  const std::size_t d = length;
  // Larger at d: only an insertion at or before d can change that.
  for (const Token& t : possible) {
    const auto uc = static_cast<std::size_t>(t.context);
    if (!in_order_[uc]) return true;      // it would change the contexts visited: undecided
    if (start_[uc] == kBeyond) continue;  // a context after the difference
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
