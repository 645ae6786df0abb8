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

std::optional<int> BadTokenLimiter::refused(const std::string& client,
                                            Clock::time_point now) const {
  if (limit_ <= 0) return std::nullopt;
  std::lock_guard lk(mu_);
  const auto it = clients_.find(client);
  if (it == clients_.end() || it->second.bad < limit_ || now - it->second.start >= window_)
    return std::nullopt;
  const auto left = std::chrono::ceil<std::chrono::seconds>(it->second.start + window_ - now);
  return static_cast<int>(std::max<std::int64_t>(1, left.count()));
}

void BadTokenLimiter::bad_token(const std::string& client, Clock::time_point now) {
  if (limit_ <= 0) return;
  std::lock_guard lk(mu_);
  auto it = clients_.find(client);
  if (it == clients_.end()) {
    if (clients_.size() >= max_clients_) {
      auto oldest = clients_.begin();
      for (auto j = clients_.begin(); j != clients_.end(); ++j)
        if (j->second.start < oldest->second.start) oldest = j;
      clients_.erase(oldest);
    }
    it = clients_.emplace(client, Window{now, 0}).first;
  }
  if (now - it->second.start >= window_) it->second = Window{now, 0};
  ++it->second.bad;
}

}  // namespace situate::server
