#pragma once
// Cancellation and deadlines for the searches of the cycle. The core has no threads of its
// own: whoever runs a cycle on a worker (the server) keeps an std::atomic<bool> and sets it to
// cancel; the search polls it, and the steady clock against the deadline (the planner before
// every node and child, the diagnosis every few hundred steps), and stops with found = false, its
// StopReason, and problem "cancelled" or "deadline" (the anytime planner keeps the best plan it
// has, with its bound).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>

namespace situate {

// Why a search stopped from outside, if it did.
enum class StopReason { kNone, kCancelled, kDeadline };

// "", "cancelled", "deadline": the words results and logs use.
inline const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::kCancelled:
      return "cancelled";
    case StopReason::kDeadline:
      return "deadline";
    case StopReason::kNone:
      break;
  }
  return "";
}

struct StopCondition {
  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> deadline;  // none: no time limit
  const std::atomic<bool>* cancel = nullptr;  // none: cannot be cancelled; not owned

  // A deadline `budget` from now.
  static StopCondition within(Clock::duration budget, const std::atomic<bool>* cancel = nullptr) {
    return StopCondition{Clock::now() + budget, cancel};
  }
  bool active() const { return deadline.has_value() || cancel != nullptr; }
  // The same cancel flag and a deadline `fraction` of the way from `now` to this one (none
  // without one): a stage's share of what is left.
  StopCondition share(double fraction, Clock::time_point now = Clock::now()) const {
    StopCondition s = *this;
    if (deadline && *deadline > now)
      s.deadline = now + std::chrono::duration_cast<Clock::duration>((*deadline - now) * fraction);
    return s;
  }
  // kNone while the search may go on, else kCancelled (checked first) or kDeadline: the
  // deadline counts as passed `early` before it.
  StopReason reason(Clock::duration early = Clock::duration::zero()) const {
    if (cancel && cancel->load(std::memory_order_relaxed)) return StopReason::kCancelled;
    if (deadline && Clock::now() + early >= *deadline) return StopReason::kDeadline;
    return StopReason::kNone;
  }
};

// Polls a StopCondition on the first call and then every `every` calls (reading the clock
// costs tens of nanoseconds; a node costs about a microsecond), and stays stopped once it is.
class StopCheck {
 public:
  explicit StopCheck(const StopCondition& c, std::uint32_t every = 256) : c_(c), every_(every) {}
  bool stopped() {
    if (reason_ != StopReason::kNone) return true;
    if (!c_.active() || n_++ % every_ != 0) return false;
    reason_ = c_.reason(reserve_);
    return reason_ != StopReason::kNone;
  }
  // Checks now, whatever the count (between stages).
  bool stopped_now() {
    if (reason_ == StopReason::kNone && c_.active()) reason_ = c_.reason(reserve_);
    return reason_ != StopReason::kNone;
  }
  StopReason reason() const { return reason_; }
  // The time the stage needs once it stops (to free what it holds, to read its bound): the
  // deadline stops it that much before it comes. A stage sets it as it grows.
  void reserve(StopCondition::Clock::duration r) { reserve_ = r; }
  StopCondition::Clock::duration reserve() const { return reserve_; }
  // A stage that has an answer stops at its share of the time, one without goes on to the whole
  // deadline: once answered() is called, the deadline is also `by` (when sooner), and the next
  // call polls.
  void stop_once_answered(StopCondition::Clock::time_point by) { answer_by_ = by; }
  void answered() {
    if (!answer_by_) return;
    if (!c_.deadline || *answer_by_ < *c_.deadline) c_.deadline = *answer_by_;
    answer_by_.reset();
    n_ = 0;
  }

 private:
  StopCondition c_;
  StopCondition::Clock::duration reserve_{};
  std::optional<StopCondition::Clock::time_point> answer_by_;
  std::uint32_t every_;
  std::uint32_t n_ = 0;
  StopReason reason_ = StopReason::kNone;
};

}  // namespace situate
