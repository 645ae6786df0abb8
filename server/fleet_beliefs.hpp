#pragma once
// The fleet's shared beliefs as the server keeps them (inference/task/belief_board.hpp behind a
// lock): each robot's worker publishes what a step of its dialogue manager changed in them and
// adopts what the other robots changed, before its next step. Any worker's thread.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "inference/task/belief_board.hpp"

namespace situate::server {

class FleetBeliefs final {
 public:
  explicit FleetBeliefs(SharedBeliefs initial) : board_(std::move(initial)) {}

  // What the board holds now, and the units reserved from `robot`, when the board is newer
  // than `seen` (which then becomes its version); nullopt when `robot` has seen it all.
  std::optional<std::pair<SharedBeliefs, std::vector<std::string>>> newer(
      const std::string& robot, std::uint64_t& seen) const {
    std::lock_guard lk(mutex_);
    if (board_.version() == seen) return std::nullopt;
    seen = board_.version();
    return std::pair{board_.shared(), board_.reserved_for(robot)};
  }

  // Robot `robot`'s change and what it serves or holds now. `seen` follows the board only when
  // nothing from another robot came in since `robot` last adopted: what did comes next time.
  void publish(const std::string& robot, const BeliefChange& change,
               std::vector<std::string> claims, std::uint64_t& seen) {
    std::lock_guard lk(mutex_);
    const bool current = board_.version() == seen;
    board_.publish(robot, change, std::move(claims));
    if (current) seen = board_.version();
  }

  // A new day (a reset): the board starts again from `initial`, nothing claimed.
  void reset(SharedBeliefs initial) {
    std::lock_guard lk(mutex_);
    const std::uint64_t next = board_.version() + 1;
    board_ = BeliefBoard(std::move(initial), next);
  }

 private:
  mutable std::mutex mutex_;
  BeliefBoard board_;
};

}  // namespace situate::server
