#pragma once
// The shortest path from a start through every point of a set to a fixed end: the agent's route
// through the contexts a hypothesis visits (a travelling-salesman path, so exponential in the
// worst case; here it only breaks ties between hypotheses of equal score).
//
// The method: a set of at most kDense points is solved by Held-Karp's dynamic programme over its
// subsets; a larger one by depth-first branch and bound over the first point, each rest solved the
// same way and remembered by (first point, rest). A branch is cut by a lower bound that holds for
// any non-negative legs: the better of the cheapest leg into the rest, a minimum spanning tree of
// the rest (a path through it is a spanning tree; legs taken in their cheaper direction) and the
// cheapest leg out to the end, and Held and Karp's penalised spanning tree, its penalties raised
// by subgradient ascent for each question from outside. Every call takes a limit: paths dearer than
// it need not be found, which is what lets the bound cut early when the caller only asks "is there
// a route within the incumbent's?".
//
// Points are 0..points()-1; points() itself stands for the start (the agent's origin).
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "inference/stop.hpp"

namespace situate::diagnosis {

inline constexpr std::size_t kMaxRoutePoints = 256;
using PointSet = std::bitset<kMaxRoutePoints>;

class ShortestPaths {
 public:
  static constexpr std::size_t kDense = 10;  // sets this small go to Held-Karp directly
  static constexpr double kNone = std::numeric_limits<double>::infinity();

  // `leg[a][b]`: a in [0, k] (k the start), b in [0, k); `to_end[a]`, a in [0, k]: the last leg
  // (all 0 when routes end anywhere). False (and nothing set) when a leg is negative: the bound
  // needs non-negative legs.
  bool reset(std::vector<std::vector<double>> leg, std::vector<double> to_end);

  std::size_t points() const { return to_end_.size() - 1; }
  std::size_t start() const { return points(); }

  // The cheapest path from `from` through every point of `rest` (which must not hold `from`) and
  // then to the end; kNone when every such path costs more than `limit`. Polls `stop` (when set)
  // and returns kNone once it says stop: the caller checks it.
  double cost(std::size_t from, const PointSet& rest, double limit = kNone);

  // A lower bound on cost(from, rest).
  double lower_bound(std::size_t from, const PointSet& rest) const;

  double leg(std::size_t from, std::size_t to) const { return leg_[from][to]; }

  void set_stop(StopCheck* stop) { stop_ = stop; }
  bool stopped() const { return stop_ && stop_->reason() != StopReason::kNone; }
  std::size_t memory_bytes() const;

 private:
  struct Key {
    PointSet rest;
    std::size_t from = 0;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept {
      return std::hash<PointSet>{}(k.rest) * 31U + k.from;
    }
  };
  // What is known of a cost: exactly it, or only that it is above `value`.
  struct Known {
    double value = 0.0;
    bool exact = false;
  };
  static constexpr std::size_t kMaxRemembered = 1U << 20;  // then the memo starts afresh
  static constexpr int kAscent = 100;                      // rounds of the penalties' ascent

  static constexpr double kSlack = 1e-12;  // relative: sums in another order may differ so much

  double improved_path(std::size_t from, const PointSet& rest) const;
  double held_karp(std::size_t from, const PointSet& rest);
  double branch(std::size_t from, const PointSet& rest, double limit);
  double mst(const std::size_t* q, std::size_t m) const;
  double tree_bound(std::size_t from, const std::size_t* q, std::size_t m,
                    std::vector<int>* degree) const;
  void ascend(std::size_t from, const PointSet& rest, double upper);

  std::vector<std::vector<double>> leg_;  // [a][b], a in [0, k], b in [0, k)
  std::vector<std::vector<double>> sym_;  // [a][b] = min(leg a->b, leg b->a), a, b in [0, k)
  std::vector<double> to_end_;            // [a], a in [0, k]
  std::vector<double> pi_;                // Held-Karp penalties per point and the start
  double pi_end_ = 0.0;                   // and the end's
  std::unordered_map<Key, Known, KeyHash> memo_;
  std::vector<double> table_;  // Held-Karp scratch, 2^kDense x kDense
  StopCheck* stop_ = nullptr;
  int depth_ = 0;  // of branch(): a question from outside is asked at 0
};

}  // namespace situate::diagnosis
