#pragma once
// The planner's state space over a grounded task (Fast Downward's shape): the initial state,
// which operators apply, what a step costs, the successor, and the goal (every bag entry used).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/task.hpp"

namespace situate::planning {

struct State {
  std::vector<std::uint64_t> bits;  // facts, then used bag entries
  PlaceId robot;                    // where the robot is, or none (not known)
  EntryId last;                     // the bag entry done last, or none
  friend bool operator==(const State&, const State&) = default;
};

struct StateHash {
  std::size_t operator()(const State& s) const noexcept {
    std::uint64_t h = 1469598103934665603ULL;
    for (auto w : s.bits) h = (h ^ w) * 1099511628211ULL;
    h = (h ^ static_cast<std::uint64_t>(s.robot.raw() + 7)) * 1099511628211ULL;
    h = (h ^ static_cast<std::uint64_t>(s.last.raw() + 11)) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
};

class StateSpace {
 public:
  explicit StateSpace(const Task& t);

  const Task& task() const { return t_; }
  State initial() const;
  // Whether bag entry e has been done in s.
  bool used(const State& s, EntryId e) const { return test(s, nf_ + e.index()); }
  bool applicable(const State& s, const GroundOp& op) const;
  // The step's cost and time in state s (moves add travel; carried facts add to the cost).
  std::pair<Cost, double> cost(const State& s, const GroundOp& op) const;
  State apply(const State& s, const GroundOp& op) const;
  // The same into `out`, reusing its words (the search's inner loop allocates nothing).
  void apply(const State& s, const GroundOp& op, State& out) const;
  std::size_t words() const { return words_; }
  bool goal(const State& s) const;
  // A state's bytes in a search's StatePool (its words and one for the place and last entry).
  std::size_t state_bytes() const { return (words_ + 1) * sizeof(std::uint64_t); }

  // Whether fact f holds in s.
  static bool holds(const State& s, FactId f) { return test(s, f.index()); }
  // Bit i of a state: fact i, or (from the number of facts on) bag entry i - facts.
  static bool test(const State& s, std::size_t i) { return (s.bits[i / 64] >> (i % 64)) & 1U; }
  static void set(State& s, std::size_t i) { s.bits[i / 64] |= std::uint64_t{1} << (i % 64); }
  static void clear(State& s, std::size_t i) { s.bits[i / 64] &= ~(std::uint64_t{1} << (i % 64)); }

 private:
  const Task& t_;
  std::size_t nf_;
  std::size_t words_ = 0;
  std::vector<FactId> carried_;  // facts that count as carried
  // Whether not_after forbids entry e right after entry prev: [e * bag + prev].
  bool blocked(EntryId e, EntryId prev) const {
    return blocked_[e.index() * t_.bag.size() + prev.index()];
  }
  std::vector<char> blocked_;
};

// The search's inner loop: defined here so that the driver's calls inline.
inline bool StateSpace::applicable(const State& s, const GroundOp& op) const {
  const BagEntry& be = t_.bag[op.entry];
  if (!be.schema->repeatable && used(s, op.entry)) return false;
  if (op.at.valid() && op.at != s.robot) return false;
  if (op.after.valid() && s.last != op.after) return false;
  if (s.last.valid() && blocked(op.entry, s.last)) return false;
  for (const FactId f : op.pre)
    if (!holds(s, f)) return false;
  for (const FactId f : op.pre_not)
    if (holds(s, f)) return false;
  return true;
}

inline std::pair<Cost, double> StateSpace::cost(const State& s, const GroundOp& op) const {
  double time = op.time;
  if (op.move_to.valid() && s.robot.valid()) time += t_.travel[s.robot][op.move_to] * t_.tpd;
  double c = time + t_.risk * -std::log(std::max(op.success, 1e-12));
  if (t_.carry > 0.0) {
    int held = 0;
    for (const FactId f : carried_)
      if (holds(s, f)) ++held;
    c += t_.carry * held * time;
  }
  return {to_units(c), time};
}

inline void StateSpace::apply(const State& s, const GroundOp& op, State& n) const {
  n.bits.assign(s.bits.begin(), s.bits.end());
  n.robot = s.robot;
  for (const FactId f : op.del) clear(n, f.index());
  for (const FactId f : op.add) set(n, f.index());
  set(n, nf_ + op.entry.index());
  if (op.move_to.valid()) n.robot = op.move_to;
  n.last = op.entry;
}

inline State StateSpace::apply(const State& s, const GroundOp& op) const {
  State n;
  apply(s, op, n);
  return n;
}

inline bool StateSpace::goal(const State& s) const {
  for (const EntryId e : t_.bag.ids())
    if (!used(s, e)) return false;
  return true;
}

}  // namespace situate::planning
