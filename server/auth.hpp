#pragma once
// Bearer tokens to roles. Every configured token is compared, each in constant time, so the
// time a check takes tells nothing about which token nearly matched or how much of it.
#include <optional>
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

// "Bearer abc" -> "abc"; anything else -> "".
std::string_view bearer_token(std::string_view authorization);

}  // namespace situate::server
