#include "inference/diagnosis/routes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "inference/diagnosis/ranking.hpp"

namespace situate::diagnosis {

bool Routes::build(const Domain& domain, const Problem& p) {
  const DiagnosisSpec& spec = p.spec;
  const std::size_t n = spec.contexts.size();
  visit_token_.assign(n, {});
  for (std::size_t c = 0; c < n; ++c)
    visit_token_[c] = p.visit_action(static_cast<int>(c)).str() + "@" + spec.contexts[c] + " ";
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b && visit_token_[b].compare(0, visit_token_[a].size(), visit_token_[a]) == 0)
        return false;
  // The route's points: every context that can be visited, the current one as the fixed end.
  end_ = (p.current >= 0 && !p.facts[static_cast<std::size_t>(p.current)].empty()) ? p.current : -1;
  point_of_.assign(n, -1);
  context_of_.clear();
  for (std::size_t c = 0; c < n; ++c) {
    if (static_cast<int>(c) == end_ || (p.observed[c] && p.facts[c].empty())) continue;
    point_of_[c] = static_cast<int>(context_of_.size());
    context_of_.push_back(static_cast<int>(c));
  }
  if (context_of_.size() > kMaxPoints) return false;
  const std::size_t k = context_of_.size();
  const std::string origin = spec.origin.value_or("");
  auto travel = [&](const std::string& a, int c) {
    return domain.travel(a, spec.contexts[static_cast<std::size_t>(c)]);
  };
  leg_.assign(k, std::vector<double>(k, 0.0));
  first_.assign(k, 0.0);
  last_.assign(k, 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    const std::string& ci = spec.contexts[static_cast<std::size_t>(context_of_[i])];
    for (std::size_t j = 0; j < k; ++j) leg_[i][j] = travel(ci, context_of_[j]);
    if (!origin.empty()) first_[i] = travel(origin, context_of_[i]);
    if (end_ >= 0) last_[i] = travel(ci, end_);
  }
  origin_end_ = (end_ >= 0 && !origin.empty()) ? travel(origin, end_) : 0.0;
  metric_ = travel_is_metric(!origin.empty());
  to_end_memo_.assign(k << k, std::numeric_limits<double>::quiet_NaN());
  return true;
}

bool Routes::travel_is_metric(bool has_origin) const {
  const std::size_t k = context_of_.size();
  // Points: 0..k-1 the contexts, k the origin (as a start), k+1 the end (as a finish).
  auto d = [&](std::size_t a, std::size_t b) -> double {
    if (a == k) return b == k + 1 ? origin_end_ : (has_origin ? first_[b] : 0.0);
    if (b == k + 1) return end_ >= 0 ? last_[a] : 0.0;
    return leg_[a][b];
  };
  for (std::size_t a = 0; a <= k; ++a)
    for (std::size_t c = 0; c < k + 2; ++c) {
      if (c == k || a == c) continue;
      if (d(a, c) < 0.0) return false;
      for (std::size_t b = 0; b < k; ++b)
        if (b != a && b != c && d(a, c) > d(a, b) + d(b, c) + kTie) return false;
    }
  return true;
}

// Held-Karp, backwards: the cheapest way from route point v through every point of R to the
// end (or to nowhere when the current observation explains nothing).
double Routes::to_end(std::uint64_t R, std::size_t v) {
  double& memo = to_end_memo_[R * context_of_.size() + v];
  if (!std::isnan(memo)) return memo;
  double best = std::numeric_limits<double>::infinity();
  if (R == 0) {
    best = end_ >= 0 ? last_[v] : 0.0;
  } else {
    for (std::size_t u = 0; u < context_of_.size(); ++u)
      if (R >> u & 1U) best = std::min(best, leg_[v][u] + to_end(R & ~(std::uint64_t{1} << u), u));
  }
  memo = best;
  return best;
}

double Routes::min_route(std::uint64_t W) {
  if (W == 0) return origin_end_;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t u = 0; u < context_of_.size(); ++u)
    if (W >> u & 1U) best = std::min(best, first_[u] + to_end(W & ~(std::uint64_t{1} << u), u));
  return best;
}

std::pair<std::vector<int>, std::string> Routes::smallest_key(
    const std::vector<std::string>& segment, std::uint64_t W, double route_min) {
  std::vector<int> order;
  std::string key;
  double acc = 0.0;
  int at = -1;  // the origin
  auto segment_of = [&](std::size_t point) -> const std::string& {
    return segment[static_cast<std::size_t>(context_of_[point])];
  };
  while (W != 0) {
    int pick = -1;
    double pick_leg = 0.0;
    for (std::size_t u = 0; u < context_of_.size(); ++u) {
      if (!(W >> u & 1U)) continue;
      const double leg = at < 0 ? first_[u] : leg_[static_cast<std::size_t>(at)][u];
      if (acc + leg + to_end(W & ~(std::uint64_t{1} << u), u) > route_min + kTie) continue;
      if (pick < 0 || segment_of(u) < segment_of(static_cast<std::size_t>(pick))) {
        pick = static_cast<int>(u);
        pick_leg = leg;
      }
    }
    if (pick < 0) throw std::logic_error("diagnosis: no ordering attains the minimum route");
    acc += pick_leg;
    at = pick;
    W &= ~(std::uint64_t{1} << pick);
    order.push_back(pick);
    key += segment_of(static_cast<std::size_t>(pick));
  }
  if (end_ >= 0) key += segment[static_cast<std::size_t>(end_)];
  return {std::move(order), std::move(key)};
}

}  // namespace situate::diagnosis
