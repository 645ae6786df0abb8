#pragma once
// The help desk of the help-recovery protocol: the one request pending, its id, and its answer
// or expiry, each reported to the event sink. Why the robot asks, and what an answer does to
// the task, are the interpreter's.
#include <cstdint>
#include <optional>
#include <string>

#include "inference/domain.hpp"
#include "inference/result.hpp"
#include "inference/task/event_sink.hpp"
#include "inference/task/task.hpp"
#include "inference/term.hpp"

namespace situate {

// What the robot asks in situation `s`: where(I) when its command is about an item I (with the
// frame's `vars`), else help(S).
Term help_question(const Domain& domain, const Situation& s, const Bindings& vars);

class HelpDesk {
 public:
  explicit HelpDesk(EventSink& sink) : sink_(sink) {}

  // Raises a request with the next id (1, 2, ...) and reports it; at most one is pending, so
  // a request still pending is replaced.
  const HelpRequest& ask(std::string task, std::string situation, Term question,
                         std::string reason);
  const std::optional<HelpRequest>& pending() const { return pending_; }
  // The pending request `id` answered with a ground `answer`, or expired (as give_up): reported,
  // no longer pending. Its question; an error (nothing changed) when no request `id` is pending
  // or the answer is not ground.
  Result<Term> answer(std::uint64_t id, const Term& answer);
  Result<Term> expire(std::uint64_t id);

 private:
  std::optional<Error> not_pending(std::uint64_t id) const;
  Term close(const HelpEvent& e);

  EventSink& sink_;
  std::optional<HelpRequest> pending_;
  std::uint64_t next_id_ = 1;
};

}  // namespace situate
