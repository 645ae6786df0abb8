#pragma once
// Cancellation and deadlines for the searches of the cycle. The core has no threads of its
// own: whoever runs a cycle on a worker (the server) keeps an std::atomic<bool> and sets it to
// cancel; the search polls it, and the steady clock against the deadline, every few hundred
// nodes, and stops with found = false and problem "cancelled" or "deadline" (the anytime
// planner keeps the best plan it has, with its bound).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace situate {

struct StopCondition {
  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> deadline;  // none: no time limit
  const std::atomic<bool>* cancel = nullptr;  // none: cannot be cancelled; not owned

  // A deadline `budget` from now.
  static StopCondition within(Clock::duration budget, const std::atomic<bool>* cancel = nullptr) {
    return StopCondition{Clock::now() + budget, cancel};
  }
  bool active() const { return deadline.has_value() || cancel != nullptr; }
  // "" while the search may go on, else "cancelled" (checked first) or "deadline".
  const char* reason() const {
    if (cancel && cancel->load(std::memory_order_relaxed)) return "cancelled";
    if (deadline && Clock::now() >= *deadline) return "deadline";
    return "";
  }
};

// Polls a StopCondition on the first call and then every `every` calls (reading the clock
// costs tens of nanoseconds; a node costs about a microsecond), and stays stopped once it is.
class StopCheck {
 public:
  explicit StopCheck(const StopCondition& c, std::uint32_t every = 256) : c_(c), every_(every) {}
  bool stopped() {
    if (!reason_.empty()) return true;
    if (!c_.active() || n_++ % every_ != 0) return false;
    reason_ = c_.reason();
    return !reason_.empty();
  }
  // Checks now, whatever the count (between stages).
  bool stopped_now() {
    if (reason_.empty() && c_.active()) reason_ = c_.reason();
    return !reason_.empty();
  }
  const std::string& reason() const { return reason_; }

 private:
  StopCondition c_;
  std::uint32_t every_;
  std::uint32_t n_ = 0;
  std::string reason_;
};

}  // namespace situate
