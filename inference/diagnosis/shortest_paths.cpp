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
  nodes_ = 0;
  return true;
}

double ShortestPaths::shorter(double c) {
  return c - kSlack * (1.0 + c);
}

double ShortestPaths::cost(std::size_t from, const PointSet& rest, double limit) {
  return ask(from, rest, limit, false);
}

bool ShortestPaths::fits(std::size_t from, const PointSet& rest, double limit) {
  return ask(from, rest, limit, true) != kNone;
}

double ShortestPaths::ask(std::size_t from, const PointSet& rest, double limit, bool any) {
  const bool outer = any_;
  any_ = any;
  const double v = remembered(from, rest, limit);
  any_ = outer;
  return v;
}

// The memo around one question: what is known answers it when it can.
double ShortestPaths::remembered(std::size_t from, const PointSet& rest, double limit) {
  if (stop_ && stop_->stopped()) return kNone;
  if (rest.none()) return within(to_end_[from], limit);
  const Key key{.rest = rest, .from = from};
  const std::string_view k = key_bytes(key);
  if (const Known* found = memo_.find(k)) {
    const Known& known = *found;
    if (known.exact) return within(known.value, limit);
    if (known.value >= limit) return kNone;              // the cost is above known.value
    if (any_ && known.path <= limit) return known.path;  // a path within the limit
  }
  double v = kNone;
  if (rest.count() <= kDense) {
    if (limit == kNone || lower_bound(from, rest) <= limit) v = held_karp(from, rest);
  } else {
    v = solve(from, rest, limit);
  }
  if (stop_ && stop_->reason() != StopReason::kNone) return kNone;  // v may be incomplete
  Known* kept = memo_.find(k);  // the questions v asked may have moved or emptied the memo
  Known& known = kept ? *kept : memo_.insert(k, Known{});
  if (v == kNone)
    known.value = std::max(known.value, limit);  // nothing within the limit
  else if (any_ && rest.count() > kDense)
    known.path = std::min(known.path, v);  // a path, not necessarily the shortest
  else
    known = Known{.value = v, .path = v, .exact = true};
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

// One node of the search for a set beyond the dense size: a good path first (so that the search
// only has to beat it), then Held and Karp's bound with its penalties raised for this set; when
// the bound reaches the path, the path is the shortest and nothing is branched.
double ShortestPaths::solve(std::size_t from, const PointSet& rest, double limit) {
  ++nodes_;
  std::vector<std::size_t> q;
  for (std::size_t u = 0; u < points(); ++u)
    if (rest.test(u)) q.push_back(u);
  double upper = path_cost(good_path(from, rest));
  if (any_ && upper <= limit) return upper;
  // The plain bound first (a path through the rest spans it): it settles some questions the
  // penalties would take long to (legs of nothing to an end anywhere make a cheap tree).
  double in = kNone, out = kNone;
  for (const std::size_t u : q) {
    in = std::min(in, leg_[from][u]);
    out = std::min(out, to_end_[u]);
  }
  const double spanning = mst(q.data(), q.size()) + out;
  const double plain = in + spanning;
  if (plain > limit) return kNone;
  if (plain >= shorter(upper)) return within(upper, limit);
  Ascent a = ascend(from, q, std::min(limit, upper), depth_ == 0 ? kAscent : kNodeAscent);
  if (stopped()) return kNone;
  a.bound = std::max(a.bound, plain);
  upper = std::min(upper, a.path);
  if (any_ && upper <= limit) return upper;
  if (a.bound > limit) return kNone;
  if (a.bound >= shorter(upper)) return within(upper, limit);  // nothing is shorter than it
  std::vector<std::pair<double, std::size_t>> first;
  first_leg_bounds(from, q, tree_bound(from, q.data(), q.size(), &tree_), spanning, first);
  const double v = branch(from, rest, std::min(limit, shorter(upper)), first);
  return v != kNone ? v : within(upper, limit);
}

// Branch and bound over the first point after `from`, the one whose bound is cheapest first; each
// rest by cost(), asked only for a path shorter than the best so far.
double ShortestPaths::branch(std::size_t from, const PointSet& rest, double limit,
                             const std::vector<std::pair<double, std::size_t>>& first) {
  ++depth_;
  double best = kNone;
  for (const auto& [bound, u] : first) {
    const double cap = best == kNone ? limit : std::min(limit, shorter(best));
    if (bound > cap) break;  // cheapest bound first: no later one fits either
    const double a = leg_[from][u];
    if (a > cap) continue;
    PointSet after = rest;
    after.reset(u);
    const double c = remembered(u, after, cap - a);
    if (c != kNone && a + c < best) best = a + c;
    if (any_ && best != kNone) break;  // one path within the limit will do
  }
  --depth_;
  return within(best, limit);
}

std::vector<double> ShortestPaths::first_legs(std::size_t from, const PointSet& rest,
                                              double target) {
  std::vector<double> out(points(), kNone);
  std::vector<std::size_t> q;
  for (std::size_t u = 0; u < points(); ++u)
    if (rest.test(u)) q.push_back(u);
  if (q.empty()) return out;
  ascend(from, q, target, kNodeAscent);
  double out_min = kNone;
  for (const std::size_t u : q) out_min = std::min(out_min, to_end_[u]);
  std::vector<std::pair<double, std::size_t>> first;
  first_leg_bounds(from, q, tree_bound(from, q.data(), q.size(), &tree_),
                   mst(q.data(), q.size()) + out_min, first);
  for (const auto& [bound, u] : first) out[u] = bound;
  return out;
}

// Per point u of q, a lower bound on the paths that go from `from` to u first: the cheapest
// spanning tree that holds the leg from `from` to u (from tree_, built under the current
// penalties, whose bound is `bound`: that leg added and the dearest leg on the cycle it closes
// taken out), less the penalties; or the leg to u and `spanning` (a bound on any path from a
// point of q through q to the end), when that is more. Cheapest first.
void ShortestPaths::first_leg_bounds(std::size_t from, const std::vector<std::size_t>& q,
                                     double bound, double spanning,
                                     std::vector<std::pair<double, std::size_t>>& out) const {
  const Tree& t = tree_;
  std::vector<double> dearest(q.size() + 2, -kNone);  // on the tree's path from node 0
  for (const std::size_t j : t.added) {
    // (an if: clang-tidy 14 reads a ternary with the infinite constant as a narrowing)
    double above = -kNone;
    if (t.via[j] != 0) above = dearest[t.via[j]];
    dearest[j] = std::max(above, t.weight[j]);
  }
  out.clear();
  for (std::size_t j = 1; j <= q.size(); ++j) {
    const std::size_t u = q[j - 1];
    const double forced = leg_[from][u] + pi_[from] + pi_[u];
    const double swapped = t.via[j] == 0 ? bound : bound + forced - dearest[j];
    out.emplace_back(std::max(swapped, leg_[from][u] + spanning), u);
  }
  std::sort(out.begin(), out.end());
}

// The path's length: `path` starts at its first point, the end follows its last.
double ShortestPaths::path_cost(const std::vector<std::size_t>& path) const {
  double c = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) c += leg_[path[i]][path[i + 1]];
  return c + to_end_[path.back()];
}

std::vector<std::size_t> ShortestPaths::good_path(std::size_t from, const PointSet& rest) const {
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
  improve(path);
  return path;
}

// Local search on a path whose first point stays first and whose end is fixed: 2-opt (reversing
// a stretch) and Or-opt (moving a stretch of one to three points elsewhere, either way round),
// every move that shortens it taken as it is met, in passes until one changes nothing. Each move
// is priced in constant time from the path's sums of legs in both directions.
void ShortestPaths::improve(std::vector<std::size_t>& p) const {
  const std::size_t n = p.size();  // p[0] is the start; position n stands for the end
  if (n < 3) return;
  auto d = [&](std::size_t i, std::size_t j) { return j == n ? to_end_[p[i]] : leg_[p[i]][p[j]]; };
  std::vector<double> fwd(n, 0.0), bwd(n, 0.0);  // sums of the legs up to each position
  auto sums = [&] {
    for (std::size_t t = 1; t < n; ++t) {
      fwd[t] = fwd[t - 1] + leg_[p[t - 1]][p[t]];
      // No leg leads back into the start (p[0]): backwards, the sums begin at p[1].
      bwd[t] = t == 1 ? 0.0 : bwd[t - 1] + leg_[p[t]][p[t - 1]];
    }
  };
  sums();
  const double eps = kSlack * (1.0 + fwd[n - 1] + to_end_[p[n - 1]]);
  std::vector<std::size_t> stretch;
  for (bool better = true; better;) {
    better = false;
    for (std::size_t i = 1; i + 1 < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double delta = d(i - 1, j) + d(i, j + 1) - d(i - 1, i) - d(j, j + 1) +
                             (bwd[j] - bwd[i]) - (fwd[j] - fwd[i]);
        if (delta >= -eps) continue;
        std::reverse(p.begin() + static_cast<std::ptrdiff_t>(i),
                     p.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        sums();
        better = true;
      }
    for (std::size_t len = 1; len <= 3; ++len)
      for (std::size_t i = 1; i + len <= n; ++i) {
        const std::size_t j = i + len - 1;
        const double removed = d(i - 1, i) + d(j, j + 1) - d(i - 1, j + 1);
        const double turned = (bwd[j] - bwd[i]) - (fwd[j] - fwd[i]);
        for (std::size_t k = 0; k < n; ++k) {
          if (k + 1 >= i && k <= j) continue;  // next to or inside the stretch
          const double gap = d(k, k + 1);
          const double ahead = d(k, i) + d(j, k + 1) - gap;
          const double back = d(k, j) + d(i, k + 1) - gap + turned;
          if (std::min(ahead, back) - removed >= -eps) continue;
          stretch.assign(p.begin() + static_cast<std::ptrdiff_t>(i),
                         p.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          if (back < ahead) std::reverse(stretch.begin(), stretch.end());
          p.erase(p.begin() + static_cast<std::ptrdiff_t>(i),
                  p.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          const std::size_t at = k < i ? k + 1 : k + 1 - len;
          p.insert(p.begin() + static_cast<std::ptrdiff_t>(at), stretch.begin(), stretch.end());
          sums();
          better = true;
          break;  // the stretch at i is another one now
        }
      }
  }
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
// penalties. `tree` (when given) receives the tree itself, for the ascent and the first legs.
double ShortestPaths::tree_bound(std::size_t from, const std::size_t* q, std::size_t m,
                                 Tree* tree) const {
  const std::size_t n = m + 2, end = m + 1;  // node 0: from; 1..m: q; m + 1: the end
  // Each node's penalty, and the nodes not yet in the tree (Prim's: the one nearest the tree
  // joins, the lowest node of equal reach first). Written before they are read, so left
  // uninitialised: a call costs a node of the search.
  // NOLINTBEGIN(cppcoreguidelines-pro-type-member-init)
  std::array<double, kMaxRoutePoints + 2> pi, reach;
  std::array<std::size_t, kMaxRoutePoints + 2> parent, left;
  // NOLINTEND(cppcoreguidelines-pro-type-member-init)
  pi[0] = pi_[from];
  for (std::size_t i = 1; i <= m; ++i) pi[i] = pi_[q[i - 1]];
  pi[end] = pi_end_;
  std::size_t lefts = 0;
  for (std::size_t j = 1; j < n; ++j) {
    reach[j] = j == end ? kNone : leg_[from][q[j - 1]] + pi[0] + pi[j];  // none: from -> end
    parent[j] = 0;
    left[lefts++] = j;
  }
  if (tree) {
    tree->degree.assign(n, 0);
    tree->via.assign(n, 0);
    tree->weight.assign(n, 0.0);
    tree->added.clear();
  }
  double total = 0.0;
  while (lefts > 0) {
    std::size_t at = 0;
    for (std::size_t k = 1; k < lefts; ++k) {
      const std::size_t j = left[k], best = left[at];
      if (reach[j] < reach[best] || (reach[j] == reach[best] && j < best)) at = k;
    }
    const std::size_t next = left[at];
    left[at] = left[--lefts];
    total += reach[next];
    if (tree) {
      ++tree->degree[next];
      ++tree->degree[parent[next]];
      tree->via[next] = parent[next];
      tree->weight[next] = reach[next];
      tree->added.push_back(next);
    }
    const double pn = pi[next];
    auto relax = [&](std::size_t j, double d) {
      if (d < reach[j]) {
        reach[j] = d;
        parent[j] = next;
      }
    };
    if (next == end) {
      for (std::size_t k = 0; k < lefts; ++k) {
        const std::size_t j = left[k];
        relax(j, to_end_[q[j - 1]] + pn + pi[j]);
      }
      continue;
    }
    const std::vector<double>& row = sym_[q[next - 1]];
    const double out = to_end_[q[next - 1]];
    for (std::size_t k = 0; k < lefts; ++k) {
      const std::size_t j = left[k];
      relax(j, (j == end ? out : row[q[j - 1]]) + pn + pi[j]);
    }
  }
  double penalties = pi[0] + pi[end];
  for (std::size_t i = 1; i <= m; ++i) penalties += 2.0 * pi[i];
  return total - penalties;
}

// A tree with the degrees of a path is one: its length with the legs taken the way it goes.
double ShortestPaths::tree_path(std::size_t from, const std::vector<std::size_t>& q,
                                const std::vector<std::size_t>& via) const {
  const std::size_t n = q.size() + 2, end = n - 1;
  std::vector<std::array<std::size_t, 2>> next(n, {n, n});
  auto link = [&](std::size_t a, std::size_t b) { next[a][next[a][0] == n ? 0 : 1] = b; };
  for (std::size_t j = 1; j < n; ++j) {
    link(j, via[j]);
    link(via[j], j);
  }
  auto point = [&](std::size_t i) { return i == 0 ? from : q[i - 1]; };
  double c = 0.0;
  for (std::size_t at = 0, prev = n; at != end;) {
    const std::size_t go = next[at][0] != prev ? next[at][0] : next[at][1];
    c += go == end ? to_end_[point(at)] : leg_[point(at)][point(go)];
    prev = at;
    at = go;
  }
  return c;
}

// Subgradient ascent on the penalties, from where they are (the last question's, which is
// usually a near one): raise them where the tree has too many legs, lower them where it has too
// few, by steps that shrink, toward `target`; the best penalties found are kept. Stops once the
// bound reaches the target, or the tree is a path (then its length is an upper bound, and the
// shortest when the legs are symmetric).
ShortestPaths::Ascent ShortestPaths::ascend(std::size_t from, const std::vector<std::size_t>& q,
                                            double target, int rounds) {
  const std::size_t m = q.size(), end = m + 1;
  auto pi = [&](std::size_t i) -> double& {
    return i == 0 ? pi_[from] : i == end ? pi_end_ : pi_[q[i - 1]];
  };
  Ascent out;
  std::vector<double> best_pi(m + 2, 0.0);
  double step_scale = depth_ == 0 ? 2.0 : 1.0;
  int since = 0;  // rounds since the bound last rose
  for (int round = 0; round < rounds; ++round) {
    if (poll()) break;
    const double bound = tree_bound(from, q.data(), m, &tree_);
    if (bound > out.bound) {
      out.bound = bound;
      for (std::size_t i = 0; i <= end; ++i) best_pi[i] = pi(i);
      since = 0;
    } else if (++since >= kPatience) {
      step_scale *= 0.7;
      since = 0;
      if (step_scale < 1e-4) break;
    }
    double norm = 0.0;
    for (std::size_t i = 0; i <= end; ++i) {
      const int target_degree = (i == 0 || i == end) ? 1 : 2;
      norm += (tree_.degree[i] - target_degree) * (tree_.degree[i] - target_degree);
    }
    if (norm == 0.0) {  // the tree is a path
      out.path = std::min(out.path, tree_path(from, q, tree_.via));
      break;
    }
    if (bound >= shorter(target) || target == kNone) break;
    const double step = step_scale * (target - bound) / norm;
    for (std::size_t i = 0; i <= end; ++i)
      pi(i) += step * (tree_.degree[i] - ((i == 0 || i == end) ? 1 : 2));
  }
  for (std::size_t i = 0; i <= end; ++i) pi(i) = best_pi[i];
  return out;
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
  return memo_.memory_bytes() + table_.capacity() * sizeof(double);
}

}  // namespace situate::diagnosis
