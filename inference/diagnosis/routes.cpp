#include "inference/diagnosis/routes.hpp"

#include <algorithm>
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
  if (context_of_.size() > kMaxRoutePoints) return false;
  const std::size_t k = context_of_.size();
  const std::string origin = spec.origin.value_or("");
  auto travel = [&](const std::string& a, int c) {
    return domain.travel(a, spec.contexts[static_cast<std::size_t>(c)]);
  };
  // Legs from every point and from the origin (row k; nothing when there is none) to every
  // point, and from each to the end (nothing when routes end anywhere).
  std::vector<std::vector<double>> leg(k + 1, std::vector<double>(k, 0.0));
  std::vector<double> to_end(k + 1, 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    const std::string& ci = spec.contexts[static_cast<std::size_t>(context_of_[i])];
    for (std::size_t j = 0; j < k; ++j) leg[i][j] = travel(ci, context_of_[j]);
    if (!origin.empty()) leg[k][i] = travel(origin, context_of_[i]);
    if (end_ >= 0) to_end[i] = travel(ci, end_);
  }
  if (end_ >= 0 && !origin.empty()) to_end[k] = travel(origin, end_);
  metric_ = travel_is_metric(leg, to_end);
  return paths_.reset(std::move(leg), std::move(to_end));
}

bool Routes::travel_is_metric(const std::vector<std::vector<double>>& leg,
                              const std::vector<double>& to_end) const {
  const std::size_t k = context_of_.size();
  // Points: 0..k-1 the contexts, k the origin (as a start), k+1 the end (as a finish).
  auto d = [&](std::size_t a, std::size_t b) { return b == k + 1 ? to_end[a] : leg[a][b]; };
  for (std::size_t a = 0; a <= k; ++a)
    for (std::size_t c = 0; c < k + 2; ++c) {
      if (c == k || a == c) continue;
      for (std::size_t b = 0; b < k; ++b)
        if (b != a && b != c && d(a, c) > d(a, b) + d(b, c) + kTie) return false;
    }
  return true;
}

double Routes::min_route(const PointSet& W, double limit) {
  return paths_.cost(paths_.start(), W, limit);
}

std::vector<int> Routes::good_order(const PointSet& W) const {
  std::vector<int> order;
  if (W.none()) return order;
  const std::vector<std::size_t> path = paths_.good_path(paths_.start(), W);
  for (std::size_t i = 1; i < path.size(); ++i) order.push_back(static_cast<int>(path[i]));
  return order;
}

std::pair<std::vector<int>, std::string> Routes::smallest_key(
    const std::vector<std::string>& segment, PointSet W, double route_min) {
  std::vector<int> order;
  std::string key;
  double acc = 0.0;
  std::size_t at = paths_.start();
  auto segment_of = [&](std::size_t point) -> const std::string& {
    return segment[static_cast<std::size_t>(context_of_[point])];
  };
  std::vector<std::size_t> next;
  while (W.any()) {
    // The candidates in key order: the first that can still finish within the minimum.
    next.clear();
    for (std::size_t u = 0; u < points(); ++u)
      if (W.test(u)) next.push_back(u);
    std::sort(next.begin(), next.end(),
              [&](std::size_t a, std::size_t b) { return segment_of(a) < segment_of(b); });
    int pick = -1;
    double pick_leg = 0.0;
    // What going to u first costs at least: most candidates cannot finish within the minimum.
    const double left = route_min + kTie - acc;
    const std::vector<double> first = paths_.first_legs(at, W, left);
    for (const std::size_t u : next) {
      if (first[u] > left) continue;
      const double leg = paths_.leg(at, u);
      PointSet after = W;
      after.reset(u);
      if (paths_.fits(u, after, route_min + kTie - acc - leg)) {
        pick = static_cast<int>(u);
        pick_leg = leg;
        break;
      }
    }
    if (pick < 0) {
      if (paths_.stopped()) return {};
      throw std::logic_error("diagnosis: no ordering attains the minimum route");
    }
    acc += pick_leg;
    at = static_cast<std::size_t>(pick);
    W.reset(at);
    order.push_back(pick);
    key += segment_of(at);
  }
  if (end_ >= 0) key += segment[static_cast<std::size_t>(end_)];
  return {std::move(order), std::move(key)};
}

}  // namespace situate::diagnosis
