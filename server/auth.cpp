#include "server/auth.hpp"

#include <cctype>

namespace situate::server {

bool constant_time_equal(std::string_view a, std::string_view b) {
  // Compare over the longer length so a short guess takes as long as a long one.
  const std::size_t n = a.size() > b.size() ? a.size() : b.size();
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0u;
    const auto y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0u;
    diff |= x ^ y;
  }
  // Keep the compiler from short-circuiting the loop above.
  volatile unsigned sink = diff;
  return sink == 0;
}

const TokenEntry* Authenticator::find(std::string_view token) const {
  if (token.empty()) return nullptr;
  const TokenEntry* found = nullptr;
  for (const auto& t : tokens_)  // no early exit: every token is compared
    if (constant_time_equal(t.token, token) && found == nullptr) found = &t;
  return found;
}

std::string_view bearer_token(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() <= kScheme.size()) return {};
  for (std::size_t i = 0; i < kScheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != kScheme[i]) return {};
  std::string_view t = authorization.substr(kScheme.size());
  while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  return t;
}

}  // namespace situate::server
