#pragma once
// The planner's state space over a grounded task (Fast Downward's shape): the initial state,
// which operators apply, what a step costs, the successor, and the goal (every bag entry used).
#include <cstdint>
#include <utility>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/task.hpp"

namespace situate::planning {

struct State {
  std::vector<std::uint64_t> bits;  // facts, then used bag entries
  int robot = -1;
  int last = -1;  // bag entry done last
  friend bool operator==(const State&, const State&) = default;
};

struct StateHash {
  std::size_t operator()(const State& s) const noexcept {
    std::uint64_t h = 1469598103934665603ULL;
    for (auto w : s.bits) h = (h ^ w) * 1099511628211ULL;
    h = (h ^ static_cast<std::uint64_t>(s.robot + 7)) * 1099511628211ULL;
    h = (h ^ static_cast<std::uint64_t>(s.last + 11)) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
};

class StateSpace {
 public:
  explicit StateSpace(const Task& t);

  const Task& task() const { return t_; }
  State initial() const;
  // Whether bag entry e has been done in s.
  bool used(const State& s, int e) const { return test(s, nf_ + static_cast<std::size_t>(e)); }
  bool applicable(const State& s, const GroundOp& op) const;
  // The step's cost and time in state s (moves add travel; carried facts add to the cost).
  std::pair<Cost, double> cost(const State& s, const GroundOp& op) const;
  State apply(const State& s, const GroundOp& op) const;
  bool goal(const State& s) const;
  std::size_t state_bytes() const { return sizeof(State) + words_ * sizeof(std::uint64_t); }

  // Bit i of a state: fact i, or (from the number of facts on) bag entry i - facts.
  static bool test(const State& s, std::size_t i) { return (s.bits[i / 64] >> (i % 64)) & 1U; }
  static void set(State& s, std::size_t i) { s.bits[i / 64] |= std::uint64_t{1} << (i % 64); }
  static void clear(State& s, std::size_t i) { s.bits[i / 64] &= ~(std::uint64_t{1} << (i % 64)); }

 private:
  const Task& t_;
  std::size_t nf_;
  std::size_t words_ = 0;
  std::vector<std::size_t> carried_;  // facts that count as carried
  std::vector<char> blocked_;         // [entry * bag + previous entry]: not_after forbids it
};

}  // namespace situate::planning
