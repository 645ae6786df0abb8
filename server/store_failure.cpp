#include "server/store_failure.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <mutex>
#include <string>

namespace situate::server {

Outcome store_failure(const Error& e) {
  static std::mutex mutex;
  static std::string last;
  static std::chrono::steady_clock::time_point logged;
  const std::string message = "storage: " + e.str();
  {
    std::lock_guard lk(mutex);
    const auto now = std::chrono::steady_clock::now();
    if (message != last || now - logged >= std::chrono::seconds(10)) {
      spdlog::warn("a request failed with 503: {}", message);
      last = message;
      logged = now;
    }
  }
  return Outcome::fail(503, "unavailable", message);
}

}  // namespace situate::server
