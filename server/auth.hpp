#pragma once
// Bearer tokens to roles. Every configured token is compared, each in constant time, so the
// time a check takes tells nothing about which token nearly matched or how much of it.
#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/config.hpp"

namespace situate::server {

// Equal contents; the time depends only on the lengths, never on where the bytes differ.
bool constant_time_equal(std::string_view a, std::string_view b);

class Authenticator {
 public:
  explicit Authenticator(std::vector<TokenEntry> tokens) : tokens_(std::move(tokens)) {}
  // The entry whose token is `token`, or nothing (also for an empty token).
  const TokenEntry* find(std::string_view token) const;
  bool empty() const { return tokens_.empty(); }

 private:
  std::vector<TokenEntry> tokens_;
};

// Slows down guessing: a client address that sent `limit` bad tokens within `window` is
// refused (429, with the seconds until it may try again) until that window has passed.
// Good tokens never count. At most `max_clients` addresses are tracked; past that the
// oldest window is forgotten first. Thread-safe; the clock is passed in (tests).
class BadTokenLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  BadTokenLimiter(int limit, std::chrono::seconds window, std::size_t max_clients = 10000)
      : limit_(limit), window_(window), max_clients_(max_clients) {}

  // Seconds to wait when `client` is refused now, else nothing. limit 0 turns it off.
  std::optional<int> refused(const std::string& client, Clock::time_point now) const;
  void bad_token(const std::string& client, Clock::time_point now);

 private:
  struct Window {
    Clock::time_point start;
    int bad = 0;
  };
  int limit_;
  std::chrono::seconds window_;
  std::size_t max_clients_;
  mutable std::mutex mu_;
  std::map<std::string, Window> clients_;
};

// "Bearer abc" -> "abc"; anything else -> "".
std::string_view bearer_token(std::string_view authorization);

}  // namespace situate::server
