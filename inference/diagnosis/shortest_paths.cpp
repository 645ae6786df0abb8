#include "inference/diagnosis/shortest_paths.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace situate::diagnosis {

namespace {
// v when it is within the limit, else none.
double within(double v, double limit) {
  if (v <= limit) return v;
  return ShortestPaths::kNone;
}
}  // namespace

bool ShortestPaths::reset(std::vector<std::vector<double>> leg, std::vector<double> to_end) {
  for (const auto& row : leg)
    for (const double d : row)
      if (d < 0.0) return false;
  for (const double d : to_end)
    if (d < 0.0) return false;
  leg_ = std::move(leg);
  to_end_ = std::move(to_end);
  const std::size_t k = points();
  sym_.assign(k, std::vector<double>(k, 0.0));
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = 0; b < k; ++b) sym_[a][b] = std::min(leg_[a][b], leg_[b][a]);
  memo_.clear();
  pi_.assign(k + 1, 0.0);
  pi_end_ = 0.0;
  table_.assign((std::size_t{1} << kDense) * kDense, 0.0);
  return true;
}

double ShortestPaths::cost(std::size_t from, const PointSet& rest, double limit) {
  if (stop_ && stop_->stopped()) return kNone;
  if (rest.none()) return within(to_end_[from], limit);
  const Key key{.rest = rest, .from = from};
  if (const auto it = memo_.find(key); it != memo_.end()) {
    const Known& known = it->second;
    if (known.exact) return within(known.value, limit);
    if (known.value >= limit) return kNone;  // the cost is above known.value
  }
  const bool dense = rest.count() <= kDense;
  double v = kNone;
  if (limit != kNone && lower_bound(from, rest) > limit) {  // no limit: nothing to cut
    v = kNone;
  } else if (dense) {
    v = held_karp(from, rest);
  } else if (depth_ > 0) {
    v = branch(from, rest, limit);
  } else {
    // A question from outside: a good path first, so that the search only has to beat it, and
    // penalties that tighten the bound for this set (and its subsets, asked by the search).
    const double good = improved_path(from, rest);
    ascend(from, rest, std::min(limit, good));
    v = branch(from, rest, std::min(limit, good + kSlack * (1.0 + good)));
    if (v == kNone && good <= limit) v = good;  // rounding: the search missed the path itself
  }
  if (stop_ && stop_->reason() != StopReason::kNone) return kNone;  // v may be incomplete
  if (memo_.size() >= kMaxRemembered) memo_.clear();
  Known& known = memo_[key];
  if (v != kNone)
    known = Known{.value = v, .exact = true};
  else
    known.value = std::max(known.value, limit);  // nothing within the limit
  return within(v, limit);
}

// Held-Karp over the points q of `rest`: t[S][j], the cheapest way from q_j through the points
// S (j not in S) to the end; every subset of S is numerically smaller than S.
double ShortestPaths::held_karp(std::size_t from, const PointSet& rest) {
  std::array<std::size_t, kDense> q{};
  std::size_t m = 0;
  for (std::size_t u = 0; u < points(); ++u)
    if (rest.test(u)) q[m++] = u;
  const std::size_t full = (std::size_t{1} << m) - 1;
  auto t = [&](std::size_t S, std::size_t j) -> double& { return table_[S * m + j]; };
  for (std::size_t S = 0; S <= full; ++S)
    for (std::size_t j = 0; j < m; ++j) {
      if (S >> j & 1U) continue;
      double best = kNone;
      if (S == 0) best = to_end_[q[j]];
      for (std::size_t i = 0; i < m && S != 0; ++i)
        if (S >> i & 1U) best = std::min(best, leg_[q[j]][q[i]] + t(S & ~(std::size_t{1} << i), i));
      t(S, j) = best;
    }
  double best = kNone;
  for (std::size_t j = 0; j < m; ++j)
    best = std::min(best, leg_[from][q[j]] + t(full & ~(std::size_t{1} << j), j));
  return best;
}

// Nearest neighbour from `from`, then 2-opt (reversing a stretch) while it pays.
double ShortestPaths::improved_path(std::size_t from, const PointSet& rest) const {
  std::vector<std::size_t> path{from};
  PointSet left = rest;
  while (left.any()) {
    std::size_t next = points();
    for (std::size_t u = 0; u < points(); ++u)
      if (left.test(u) && (next == points() || leg_[path.back()][u] < leg_[path.back()][next]))
        next = u;
    path.push_back(next);
    left.reset(next);
  }
  auto length = [&](const std::vector<std::size_t>& p) {
    double c = 0.0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) c += leg_[p[i]][p[i + 1]];
    return c + to_end_[p.back()];
  };
  double best = length(path);
  for (bool better = true; better;) {
    better = false;
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      for (std::size_t j = i + 1; j < path.size(); ++j) {
        std::reverse(path.begin() + static_cast<std::ptrdiff_t>(i),
                     path.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        if (const double c = length(path); c < best - kSlack * (1.0 + best)) {
          best = c;
          better = true;
        } else {
          std::reverse(path.begin() + static_cast<std::ptrdiff_t>(i),
                       path.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        }
      }
  }
  return best;
}

// Branch and bound over the first point after `from`, nearest first; each rest by cost().
double ShortestPaths::branch(std::size_t from, const PointSet& rest, double limit) {
  ++depth_;
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t u = 0; u < points(); ++u)
    if (rest.test(u)) order.emplace_back(leg_[from][u], u);
  std::sort(order.begin(), order.end());
  double best = kNone;
  for (const auto& [a, u] : order) {
    const double cap = std::min(limit, best);
    if (a > cap) break;  // nearest first: no later one fits either
    PointSet after = rest;
    after.reset(u);
    const double c = cost(u, after, cap - a);
    if (c != kNone && a + c < best) best = a + c;
  }
  --depth_;
  return within(best, limit);
}

double ShortestPaths::lower_bound(std::size_t from, const PointSet& rest) const {
  std::array<std::size_t, kMaxRoutePoints> q;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  std::size_t m = 0;
  double in = kNone, out = kNone;
  for (std::size_t u = 0; u < points(); ++u)
    if (rest.test(u)) {
      q[m++] = u;
      in = std::min(in, leg_[from][u]);
      out = std::min(out, to_end_[u]);
    }
  if (m == 0) return to_end_[from];
  return std::max(in + mst(q.data(), m) + out, tree_bound(from, q.data(), m, nullptr));
}

// Held and Karp's bound: a path from `from` through q[0, m) to the end is a spanning tree of
// those m + 2 nodes in which the ends have degree 1 and the rest degree 2. With a penalty pi_v
// added to every leg at v, every such path costs its cost + sum of pi_v x its degree, so the
// cheapest spanning tree under the penalised legs, less those sums, is a lower bound for any
// penalties. `degree` (when given) receives the tree's degrees, for the ascent.
double ShortestPaths::tree_bound(std::size_t from, const std::size_t* q, std::size_t m,
                                 std::vector<int>* degree) const {
  const std::size_t n = m + 2, end = m + 1;  // node 0: from; 1..m: q; m + 1: the end
  auto pi = [&](std::size_t i) { return i == 0 ? pi_[from] : i == end ? pi_end_ : pi_[q[i - 1]]; };
  auto leg = [&](std::size_t i, std::size_t j) -> double {  // i < j
    if (i == 0 && j == end) return kNone;                   // not a leg of a path through something
    if (i == 0) return leg_[from][q[j - 1]] + pi(0) + pi(j);
    if (j == end) return to_end_[q[i - 1]] + pi(i) + pi(end);
    return sym_[q[i - 1]][q[j - 1]] + pi(i) + pi(j);
  };
  // Written before they are read (the first loop), so left uninitialised: a call costs a node.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-member-init)
  std::array<double, kMaxRoutePoints + 2> reach;
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-member-init)
  std::array<std::size_t, kMaxRoutePoints + 2> via;
  std::array<bool, kMaxRoutePoints + 2> in_tree{};
  for (std::size_t j = 1; j < n; ++j) {
    reach[j] = leg(0, j);
    via[j] = 0;
  }
  in_tree[0] = true;
  if (degree) degree->assign(n, 0);
  double total = 0.0;
  for (std::size_t added = 1; added < n; ++added) {
    std::size_t next = n;
    for (std::size_t j = 1; j < n; ++j)
      if (!in_tree[j] && (next == n || reach[j] < reach[next])) next = j;
    in_tree[next] = true;
    total += reach[next];
    if (degree) {
      ++(*degree)[next];
      ++(*degree)[via[next]];
    }
    for (std::size_t j = 1; j < n; ++j)
      if (!in_tree[j]) {
        const double d = next < j ? leg(next, j) : leg(j, next);
        if (d < reach[j]) {
          reach[j] = d;
          via[j] = next;
        }
      }
  }
  double penalties = pi(0) + pi(end);
  for (std::size_t i = 1; i <= m; ++i) penalties += 2.0 * pi(i);
  return total - penalties;
}

// Subgradient ascent on the penalties: raise them where the tree has too many legs, lower them
// where it has too few, by steps that shrink; the best penalties found are kept.
void ShortestPaths::ascend(std::size_t from, const PointSet& rest, double upper) {
  std::vector<std::size_t> q;
  for (std::size_t u = 0; u < points(); ++u)
    if (rest.test(u)) q.push_back(u);
  const std::size_t m = q.size(), end = m + 1;
  std::fill(pi_.begin(), pi_.end(), 0.0);
  pi_end_ = 0.0;
  std::vector<double> best_pi = pi_;
  double best_end = 0.0, best = -kNone, step_scale = 2.0;
  std::vector<int> degree;
  for (int round = 0; round < kAscent; ++round, step_scale *= 0.95) {
    const double bound = tree_bound(from, q.data(), m, &degree);
    if (bound > best) {
      best = bound;
      best_pi = pi_;
      best_end = pi_end_;
    }
    double norm = 0.0;
    for (std::size_t i = 0; i <= end; ++i) {
      const int target = (i == 0 || i == end) ? 1 : 2;
      norm += (degree[i] - target) * (degree[i] - target);
    }
    if (norm == 0.0 || bound >= upper) break;  // the tree is a path, or the bound suffices
    const double step = step_scale * (upper - bound) / norm;
    for (std::size_t i = 0; i <= end; ++i) {
      const double g = degree[i] - ((i == 0 || i == end) ? 1 : 2);
      if (i == 0)
        pi_[from] += step * g;
      else if (i == end)
        pi_end_ += step * g;
      else
        pi_[q[i - 1]] += step * g;
    }
  }
  pi_ = std::move(best_pi);
  pi_end_ = best_end;
}

// Prim's algorithm on the points q[0, m), legs in their cheaper direction.
double ShortestPaths::mst(const std::size_t* q, std::size_t m) const {
  std::array<double, kMaxRoutePoints> reach;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  std::array<bool, kMaxRoutePoints> in_tree{};
  for (std::size_t i = 0; i < m; ++i) reach[i] = sym_[q[0]][q[i]];
  in_tree[0] = true;
  double total = 0.0;
  for (std::size_t added = 1; added < m; ++added) {
    std::size_t next = m;
    for (std::size_t i = 0; i < m; ++i)
      if (!in_tree[i] && (next == m || reach[i] < reach[next])) next = i;
    in_tree[next] = true;
    total += reach[next];
    for (std::size_t i = 0; i < m; ++i)
      if (!in_tree[i]) reach[i] = std::min(reach[i], sym_[q[next]][q[i]]);
  }
  return total;
}

std::size_t ShortestPaths::memory_bytes() const {
  return memo_.size() * (sizeof(Key) + sizeof(Known) + 2 * sizeof(void*)) +
         table_.capacity() * sizeof(double);
}

}  // namespace situate::diagnosis
