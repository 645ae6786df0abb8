// The shortest path through a set of points (the agent's route in the exact diagnosis) against
// every ordering, on random legs: symmetric and not, metric and not, with and without an end, and
// with limits; beyond the dense size, against a Held-Karp over all subsets written here, on the
// plane, on a lattice (many equal paths) and on arbitrary legs; the first legs' bounds, fits() and
// the good path's local moves; and on 40 to 100 lattice points whose shortest path is known.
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

// k points on a lattice of `cols` columns one apart and rows `gap` apart (the generated store's
// aisles), the start and the end among the free cells: many paths of equal length.
Legs lattice_legs(std::size_t k, std::size_t cols, double gap, std::mt19937_64& rng,
                  bool with_end) {
  std::vector<std::size_t> cells(k + 2 + k / 3);
  std::iota(cells.begin(), cells.end(), 0);
  std::shuffle(cells.begin(), cells.end(), rng);
  auto pos = [&](std::size_t a) {
    const std::size_t row = cells[a] / cols;  // whole rows
    return std::pair<double, double>(static_cast<double>(cells[a] % cols),
                                     gap * static_cast<double>(row));
  };
  auto dist = [&](std::size_t a, std::size_t b) {
    return std::hypot(pos(a).first - pos(b).first, pos(a).second - pos(b).second);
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

// Sets of 11 to 16 points: the search with its bounds, memo and first legs, against every subset.
TEST(ShortestPaths, BeyondTheDenseSizeSameAsEverySubsetOnManyStores) {
  std::mt19937_64 rng(17);
  int compared = 0;
  for (int trial = 0; trial < 48; ++trial) {
    const std::size_t k = 11 + static_cast<std::size_t>(trial % 6);  // 11..16 points
    const int kind = trial % 3;  // the plane, a lattice, arbitrary legs
    Legs l = random_legs(k, rng, kind == 2, trial % 4 != 0);
    if (kind == 1) l = lattice_legs(k, 4, 2.0, rng, trial % 4 != 0);
    ShortestPaths paths;
    ASSERT_TRUE(paths.reset(l.leg, l.to_end));
    const auto rest = random_subset(k, k - static_cast<std::size_t>(trial % 2), rng);
    const double want = by_every_subset(l, k, rest);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_NEAR(paths.cost(k, set_of(rest)), want, 1e-9);
    EXPECT_LE(paths.lower_bound(k, set_of(rest)), want + 1e-9);
    // Asked again with limits, after the memo holds it, and from a fresh one with a limit.
    EXPECT_EQ(paths.cost(k, set_of(rest), want - 1e-6), ShortestPaths::kNone);
    ShortestPaths fresh;
    ASSERT_TRUE(fresh.reset(l.leg, l.to_end));
    EXPECT_EQ(fresh.cost(k, set_of(rest), want - 1e-6), ShortestPaths::kNone);
    EXPECT_NEAR(fresh.cost(k, set_of(rest), want + 1e-9), want, 1e-9);
    ++compared;
  }
  EXPECT_EQ(compared, 48);
}

TEST(ShortestPaths, FitsSaysWhetherAPathIsWithinTheLimit) {
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t k = 11 + static_cast<std::size_t>(trial % 5);
    const Legs l = trial % 2 ? random_legs(k, rng, trial % 3 == 0, true)
                             : lattice_legs(k, 4, 2.0, rng, trial % 3 != 0);
    const auto rest = random_subset(k, k, rng);
    const double want = by_every_subset(l, k, rest);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ShortestPaths paths;
    ASSERT_TRUE(paths.reset(l.leg, l.to_end));
    // Below the shortest first (nothing fits), then at and above it, then below again: what a
    // fits() remembers (a path within a limit) must not answer a cost() or a tighter fits().
    EXPECT_FALSE(paths.fits(k, set_of(rest), want - 1e-6));
    EXPECT_TRUE(paths.fits(k, set_of(rest), want + 1e-9));
    EXPECT_TRUE(paths.fits(k, set_of(rest), want + 5.0));
    EXPECT_FALSE(paths.fits(k, set_of(rest), want - 1e-6));
    EXPECT_NEAR(paths.cost(k, set_of(rest), want + 5.0), want, 1e-9);
    // And from a fresh one asked with a generous limit first.
    ShortestPaths fresh;
    ASSERT_TRUE(fresh.reset(l.leg, l.to_end));
    EXPECT_TRUE(fresh.fits(k, set_of(rest), want + 5.0));
    EXPECT_NEAR(fresh.cost(k, set_of(rest)), want, 1e-9);
  }
}

TEST(ShortestPaths, FirstLegBoundsHoldForEveryFirstPoint) {
  std::mt19937_64 rng(23);
  int tight = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const std::size_t k = 9 + static_cast<std::size_t>(trial % 6);
    const Legs l = trial % 2 ? random_legs(k, rng, trial % 3 == 0, trial % 4 != 0)
                             : lattice_legs(k, 4, 2.0, rng, true);
    ShortestPaths paths;
    ASSERT_TRUE(paths.reset(l.leg, l.to_end));
    const auto rest = random_subset(k, k - static_cast<std::size_t>(trial % 2), rng);
    const double want = by_every_subset(l, k, rest);
    const std::vector<double> first = paths.first_legs(k, set_of(rest), want);
    ASSERT_EQ(first.size(), k);
    for (std::size_t u = 0; u < k; ++u) {
      const bool in = std::find(rest.begin(), rest.end(), u) != rest.end();
      if (!in) {
        EXPECT_EQ(first[u], ShortestPaths::kNone);
        continue;
      }
      std::vector<std::size_t> after;
      for (const std::size_t v : rest)
        if (v != u) after.push_back(v);
      const double through_u =
          l.leg[k][u] + (after.empty() ? l.to_end[u] : by_every_subset(l, u, after));
      EXPECT_LE(first[u], through_u + 1e-9) << "trial " << trial << ", point " << u;
      tight += first[u] > want + 1e-6 ? 1 : 0;  // a first point the bound rules out
    }
  }
  EXPECT_GT(tight, 20);  // and the bounds are worth having
}

// No 2-opt or Or-opt move, priced by whole lengths here, shortens the good path.
TEST(ShortestPaths, TheGoodPathIsAPathNoLocalMoveShortens) {
  std::mt19937_64 rng(29);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t k = 6 + static_cast<std::size_t>(trial * 3 % 40);
    const Legs l = trial % 3 == 0   ? random_legs(k, rng, true, true)
                   : trial % 3 == 1 ? random_legs(k, rng, false, trial % 2 == 0)
                                    : lattice_legs(k, 4, 2.0, rng, true);
    ShortestPaths paths;
    ASSERT_TRUE(paths.reset(l.leg, l.to_end));
    const auto rest = random_subset(k, k - static_cast<std::size_t>(trial % 2), rng);
    const std::vector<std::size_t> path = paths.good_path(k, set_of(rest));
    SCOPED_TRACE("trial " + std::to_string(trial));
    ASSERT_EQ(path.size(), rest.size() + 1);
    EXPECT_EQ(path.front(), k);
    std::vector<std::size_t> points(path.begin() + 1, path.end()), sorted = rest;
    std::sort(points.begin(), points.end());
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(points, sorted);
    auto length = [&](const std::vector<std::size_t>& p) {
      double c = 0.0;
      for (std::size_t i = 0; i + 1 < p.size(); ++i) c += l.leg[p[i]][p[i + 1]];
      return c + l.to_end[p.back()];
    };
    const double c = length(path);
    EXPECT_NEAR(paths.path_cost(path), c, 1e-9);
    // No longer than the nearest neighbour's path it starts from: every move taken shortened it.
    std::vector<std::size_t> nearest{k};
    std::vector<bool> left(k, false);
    for (const std::size_t u : rest) left[u] = true;
    for (std::size_t step = 0; step < rest.size(); ++step) {
      std::size_t next = k;
      for (std::size_t u = 0; u < k; ++u)
        if (left[u] && (next == k || l.leg[nearest.back()][u] < l.leg[nearest.back()][next]))
          next = u;
      nearest.push_back(next);
      left[next] = false;
    }
    EXPECT_LE(c, length(nearest) + 1e-9);
    if (rest.size() <= 12) {
      EXPECT_GE(c, by_every_subset(l, k, rest) - 1e-9);
    }
    const std::size_t n = path.size();
    for (std::size_t i = 1; i + 1 < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        std::vector<std::size_t> p = path;
        std::reverse(p.begin() + static_cast<std::ptrdiff_t>(i),
                     p.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        EXPECT_GE(length(p), c - 1e-9) << "2-opt " << i << ".." << j;
      }
    for (std::size_t len = 1; len <= 3; ++len)
      for (std::size_t i = 1; i + len <= n; ++i)
        for (std::size_t at = 1; at + len <= n; ++at)
          for (const bool turn : {false, true}) {
            std::vector<std::size_t> p = path;
            std::vector<std::size_t> stretch(p.begin() + static_cast<std::ptrdiff_t>(i),
                                             p.begin() + static_cast<std::ptrdiff_t>(i + len));
            if (turn) std::reverse(stretch.begin(), stretch.end());
            p.erase(p.begin() + static_cast<std::ptrdiff_t>(i),
                    p.begin() + static_cast<std::ptrdiff_t>(i + len));
            p.insert(p.begin() + static_cast<std::ptrdiff_t>(at), stretch.begin(), stretch.end());
            EXPECT_GE(length(p), c - 1e-9) << "Or-opt " << i << "+" << len << " to " << at;
          }
  }
}

// Points on a unit lattice, from a corner, ending anywhere: a path through all of them costs at
// least one per point (no two are nearer) and a row-by-row sweep costs exactly that.
TEST(ShortestPaths, FortyToAHundredLatticePointsFromACorner) {
  for (const std::size_t rows : {10, 16, 25}) {
    const std::size_t cols = 4, k = rows * cols - 1;  // the corner (0, 0) is the start
    Legs l{std::vector<std::vector<double>>(k + 1, std::vector<double>(k, 0.0)),
           std::vector<double>(k + 1, 0.0)};
    auto at = [&](std::size_t a) {  // point a is lattice cell a + 1; the start is cell 0
      const std::size_t cell = a == k ? 0 : a + 1;
      const std::size_t row = cell / cols;  // whole rows
      return std::pair<double, double>(static_cast<double>(cell % cols), static_cast<double>(row));
    };
    for (std::size_t a = 0; a <= k; ++a)
      for (std::size_t b = 0; b < k; ++b)
        l.leg[a][b] = std::hypot(at(a).first - at(b).first, at(a).second - at(b).second);
    ShortestPaths paths;
    ASSERT_TRUE(paths.reset(l.leg, l.to_end));
    PointSet all;
    for (std::size_t u = 0; u < k; ++u) all.set(u);
    EXPECT_NEAR(paths.cost(k, all), static_cast<double>(k), 1e-9) << rows << " rows";
    EXPECT_FALSE(paths.fits(k, all, static_cast<double>(k) - 1e-6));
    EXPECT_TRUE(paths.fits(k, all, static_cast<double>(k) + 1e-9));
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
