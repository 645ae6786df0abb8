// The shortest path through a set of points (the agent's route in the exact diagnosis) against
// every ordering, on random legs: symmetric and not, metric and not, with and without an end, and
// with limits; beyond the dense size, against a Held-Karp over all subsets written here.
#include "inference/diagnosis/shortest_paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace situate::diagnosis {
namespace {

struct Legs {
  std::vector<std::vector<double>> leg;  // [a][b], a in [0, k] (k the start)
  std::vector<double> to_end;            // [a], a in [0, k]
};

// k points in the plane (Euclidean legs), or arbitrary non-negative legs when `arbitrary`.
Legs random_legs(std::size_t k, std::mt19937_64& rng, bool arbitrary, bool with_end) {
  std::uniform_real_distribution<double> coord(0.0, 100.0);
  std::vector<std::pair<double, double>> at(k + 2);  // k points, the start, the end
  for (auto& p : at) p = {coord(rng), coord(rng)};
  auto dist = [&](std::size_t a, std::size_t b) {
    if (arbitrary) return std::floor(coord(rng) / 10.0);  // integers 0..9: many ties
    return std::hypot(at[a].first - at[b].first, at[a].second - at[b].second);
  };
  Legs l{std::vector<std::vector<double>>(k + 1, std::vector<double>(k, 0.0)),
         std::vector<double>(k + 1, 0.0)};
  for (std::size_t a = 0; a <= k; ++a) {
    for (std::size_t b = 0; b < k; ++b) l.leg[a][b] = a == b ? 0.0 : dist(a, b);
    if (with_end) l.to_end[a] = dist(a, k + 1);
  }
  return l;
}

// Every ordering of the points of `rest`, from `from`.
double by_every_ordering(const Legs& l, std::size_t from, const std::vector<std::size_t>& rest) {
  std::vector<std::size_t> order = rest;
  std::sort(order.begin(), order.end());
  double best = ShortestPaths::kNone;
  do {
    double c = 0.0;
    std::size_t at = from;
    for (const std::size_t u : order) {
      c += l.leg[at][u];
      at = u;
    }
    best = std::min(best, c + l.to_end[at]);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// Held-Karp over every subset of `rest` (the reference for sets too large to permute).
double by_every_subset(const Legs& l, std::size_t from, const std::vector<std::size_t>& q) {
  const std::size_t m = q.size(), full = (std::size_t{1} << m) - 1;
  std::vector<double> t((full + 1) * m, ShortestPaths::kNone);
  for (std::size_t S = 0; S <= full; ++S)
    for (std::size_t j = 0; j < m; ++j) {
      if (S >> j & 1U) continue;
      double& v = t[S * m + j];
      if (S == 0) v = l.to_end[q[j]];
      for (std::size_t i = 0; i < m; ++i)
        if (S >> i & 1U)
          v = std::min(v, l.leg[q[j]][q[i]] + t[(S & ~(std::size_t{1} << i)) * m + i]);
    }
  double best = ShortestPaths::kNone;
  for (std::size_t j = 0; j < m; ++j)
    best = std::min(best, l.leg[from][q[j]] + t[(full & ~(std::size_t{1} << j)) * m + j]);
  return best;
}

PointSet set_of(const std::vector<std::size_t>& q) {
  PointSet s;
  for (const std::size_t u : q) s.set(u);
  return s;
}

std::vector<std::size_t> random_subset(std::size_t k, std::size_t size, std::mt19937_64& rng) {
  std::vector<std::size_t> all(k);
  std::iota(all.begin(), all.end(), 0);
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(size);
  return all;
}

TEST(ShortestPaths, SameAsEveryOrderingOnRandomLegs) {
  std::mt19937_64 rng(7);
  int compared = 0;
  for (const bool arbitrary : {false, true})
    for (const bool with_end : {false, true})
      for (int trial = 0; trial < 40; ++trial) {
        const std::size_t k = 2 + static_cast<std::size_t>(trial % 7);  // 2..8 points
        const Legs l = random_legs(k, rng, arbitrary, with_end);
        ShortestPaths paths;
        ASSERT_TRUE(paths.reset(l.leg, l.to_end));
        for (std::size_t size = 0; size <= k; ++size) {
          const auto rest = random_subset(k, size, rng);
          const double want = by_every_ordering(l, k, rest);
          EXPECT_NEAR(paths.cost(k, set_of(rest)), want, 1e-9) << k << " points, " << size;
          EXPECT_LE(paths.lower_bound(k, set_of(rest)), want + 1e-9);
          ++compared;
        }
      }
  EXPECT_GE(compared, 800);
}

TEST(ShortestPaths, ALimitReturnsNoneOnlyForDearerPaths) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t k = 3 + static_cast<std::size_t>(trial % 6);
    const Legs l = random_legs(k, rng, trial % 2 == 1, true);
    ShortestPaths paths;
    ASSERT_TRUE(paths.reset(l.leg, l.to_end));
    const auto rest = random_subset(k, k - 1, rng);
    const double want = by_every_ordering(l, k, rest);
    // Asked below, at and above the cost, in an order that exercises what is remembered.
    EXPECT_EQ(paths.cost(k, set_of(rest), want - 0.5), ShortestPaths::kNone);
    EXPECT_EQ(paths.cost(k, set_of(rest), want - 1.0), ShortestPaths::kNone);
    EXPECT_NEAR(paths.cost(k, set_of(rest), want + 1e-9), want, 1e-9);
    EXPECT_EQ(paths.cost(k, set_of(rest), want - 0.5), ShortestPaths::kNone);
    EXPECT_NEAR(paths.cost(k, set_of(rest)), want, 1e-9);
  }
}

TEST(ShortestPaths, BeyondTheDenseSizeSameAsEverySubset) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const std::size_t k = 14 + static_cast<std::size_t>(trial % 3);  // 14..16 points
    const Legs l = random_legs(k, rng, trial % 2 == 1, trial % 3 != 0);
    ShortestPaths paths;
    ASSERT_TRUE(paths.reset(l.leg, l.to_end));
    const auto rest = random_subset(k, k - static_cast<std::size_t>(trial % 2), rng);
    ASSERT_GT(rest.size(), ShortestPaths::kDense);
    const double want = by_every_subset(l, k, rest);
    EXPECT_NEAR(paths.cost(k, set_of(rest), want + 1e-9), want, 1e-9) << "trial " << trial;
    EXPECT_NEAR(paths.cost(k, set_of(rest)), want, 1e-9) << "trial " << trial;
    // From a point of the set's complement too (the key's greedy asks so).
    if (rest.size() < k) {
      std::size_t from = 0;
      while (std::find(rest.begin(), rest.end(), from) != rest.end()) ++from;
      EXPECT_NEAR(paths.cost(from, set_of(rest)), by_every_subset(l, from, rest), 1e-9);
    }
  }
}

TEST(ShortestPaths, RefusesNegativeLegs) {
  ShortestPaths paths;
  EXPECT_FALSE(paths.reset({{0.0, -1.0}, {1.0, 0.0}, {1.0, 1.0}}, {0.0, 0.0, 0.0}));
  EXPECT_TRUE(paths.reset({{0.0, 1.0}, {1.0, 0.0}, {1.0, 1.0}}, {0.0, 0.0, 0.0}));
}

TEST(ShortestPaths, StopsWhenTold) {
  std::mt19937_64 rng(3);
  const std::size_t k = 40;
  const Legs l = random_legs(k, rng, true, true);
  ShortestPaths paths;
  ASSERT_TRUE(paths.reset(l.leg, l.to_end));
  const std::atomic<bool> cancel{true};
  StopCheck stop(StopCondition{.deadline = std::nullopt, .cancel = &cancel});
  paths.set_stop(&stop);
  PointSet all;
  for (std::size_t u = 0; u < k; ++u) all.set(u);
  EXPECT_EQ(paths.cost(k, all), ShortestPaths::kNone);
  EXPECT_TRUE(paths.stopped());
}

}  // namespace
}  // namespace situate::diagnosis
