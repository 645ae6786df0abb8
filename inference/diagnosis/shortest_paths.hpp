#pragma once
// The shortest path from a start through every point of a set to a fixed end: the agent's route
// through the contexts a hypothesis visits (a travelling-salesman path, so exponential in the
// worst case; here it only breaks ties between hypotheses of equal score).
//
// The method: a set of at most kDense points is solved by Held-Karp's dynamic programme over its
// subsets; a larger one by depth-first branch and bound over the first point, each rest solved the
// same way and remembered by (first point, rest). At every node of that search: a good path first
// (nearest neighbour, then 2-opt and Or-opt moves), so that the search only has to beat it; then
// lower bounds that hold for any non-negative legs: the plain one (the cheapest leg into the rest,
// a minimum spanning tree of the rest, legs taken in their cheaper direction, and the cheapest
// leg out to the end) and Held and Karp's penalised spanning tree, its penalties raised by
// subgradient ascent from where the last node left them. A node whose bound reaches its good path
// is settled without branching. Its first points are tried cheapest bound first, each bounded by
// the spanning tree that must hold the leg to it (the tree with that leg added and the dearest
// leg on the cycle it closes taken out), and asked only for paths shorter than the best so far.
// Every call takes a limit: paths dearer than it need not be found, which is what lets the bound
// cut early when the caller only asks "is there a route within the incumbent's?"; fits() asks
// just that, and any path within the limit answers it.
//
// Points are 0..points()-1; points() itself stands for the start (the agent's origin).
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "inference/memo.hpp"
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

  // Whether some path from `from` through `rest` to the end costs at most `limit` (cheaper to
  // learn than the cheapest's cost: any path within the limit will do).
  bool fits(std::size_t from, const PointSet& rest, double limit);

  // A lower bound on cost(from, rest).
  double lower_bound(std::size_t from, const PointSet& rest) const;

  // Per point u (kNone for those not in `rest`), a lower bound on the paths from `from` through
  // `rest` to the end that go to u first, that leg included; the penalties are first raised
  // toward `target` (the length the caller needs to know about).
  std::vector<double> first_legs(std::size_t from, const PointSet& rest, double target);

  // A good path, quickly and not necessarily the shortest: `from` first, then every point of
  // `rest`, nearest neighbour first, improved by 2-opt and Or-opt moves until none shortens it.
  std::vector<std::size_t> good_path(std::size_t from, const PointSet& rest) const;
  // The length of a path that starts at its first point; the end follows its last.
  double path_cost(const std::vector<std::size_t>& path) const;

  double leg(std::size_t from, std::size_t to) const { return leg_[from][to]; }

  void set_stop(StopCheck* stop) { stop_ = stop; }
  bool stopped() const { return stop_ && stop_->reason() != StopReason::kNone; }
  std::size_t memory_bytes() const;
  std::size_t nodes() const { return nodes_; }  // search nodes beyond the dense size, since reset

 private:
  struct Key {
    PointSet rest;
    std::size_t from = 0;
  };
  // What is known of a cost: exactly it, or that it is above `value` and at most `path` (the
  // length of a path a fits() question met).
  struct Known {
    double value = 0.0;
    double path = kNone;
    bool exact = false;
  };
  // What one ascent found: the best bound, and the length of a path it met as a tree (kNone).
  struct Ascent {
    double bound = -kNone;
    double path = kNone;
  };
  static constexpr std::size_t kMaxRemembered = 1U << 20;  // then the memo starts afresh
  // Rounds of the penalties' ascent: at most kAscent for a question from outside, kNodeAscent at
  // each node of the search below it; the step shrinks when the bound has not risen for
  // kPatience rounds, and the ascent ends when the step is too small to matter.
  static constexpr int kAscent = 2000;
  static constexpr int kNodeAscent = 30;
  static constexpr int kPatience = 20;

  static constexpr double kSlack = 1e-12;  // relative: sums in another order may differ so much
  // Below c by more than rounding: what a path must cost to be shorter than one of length c.
  static double shorter(double c);

  double ask(std::size_t from, const PointSet& rest, double limit, bool any);
  double remembered(std::size_t from, const PointSet& rest, double limit);
  bool poll() { return stop_ && stop_->stopped(); }
  void improve(std::vector<std::size_t>& path) const;
  double held_karp(std::size_t from, const PointSet& rest);
  double solve(std::size_t from, const PointSet& rest, double limit);
  double branch(std::size_t from, const PointSet& rest, double limit,
                const std::vector<std::pair<double, std::size_t>>& first);
  double mst(const std::size_t* q, std::size_t m) const;
  // A spanning tree of the nodes 0 (from), 1..m (the points) and m + 1 (the end): each node's
  // degree, its parent (via, 0 for the root) and the penalised weight of the leg to it, and the
  // nodes in the order they joined.
  struct Tree {
    std::vector<int> degree;
    std::vector<std::size_t> via, added;
    std::vector<double> weight;
  };
  double tree_bound(std::size_t from, const std::size_t* q, std::size_t m, Tree* tree) const;
  void first_leg_bounds(std::size_t from, const std::vector<std::size_t>& q, double bound,
                        double spanning, std::vector<std::pair<double, std::size_t>>& out) const;
  double tree_path(std::size_t from, const std::vector<std::size_t>& q,
                   const std::vector<std::size_t>& via) const;
  Ascent ascend(std::size_t from, const std::vector<std::size_t>& q, double target, int rounds);

  std::vector<std::vector<double>> leg_;  // [a][b], a in [0, k], b in [0, k)
  std::vector<std::vector<double>> sym_;  // [a][b] = min(leg a->b, leg b->a), a, b in [0, k)
  std::vector<double> to_end_;            // [a], a in [0, k]
  std::vector<double> pi_;                // Held-Karp penalties per point and the start
  double pi_end_ = 0.0;                   // and the end's
  Memo<Known> memo_{kMaxRemembered};
  std::vector<double> table_;  // Held-Karp scratch, 2^kDense x kDense
  StopCheck* stop_ = nullptr;
  bool any_ = false;       // the question is fits(): any path within the limit will do
  int depth_ = 0;          // of branch(): a question from outside is asked at 0
  std::size_t nodes_ = 0;  // search nodes beyond the dense size, since reset
  Tree tree_;              // the last tree the ascent built
};

}  // namespace situate::diagnosis
