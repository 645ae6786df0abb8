#include "inference/diagnosis/ranking.hpp"

#include <cmath>

namespace situate::diagnosis {

namespace {

// sum over groups |hypothesized - reported| for distribution feature `h`, over the groups
// precomputed per explanation (whole counts: exact in any order).
double distribution_distance(const Problem& p, const Path& path, std::size_t h,
                             std::vector<double>& count) {
  const auto& rep = p.dist_rep[h];
  count.assign(rep.size(), 0.0);
  for (const auto& s : path)
    if (s.e)
      for (const int g : s.e->groups[h]) count[static_cast<std::size_t>(g)] += 1.0;
  double d = 0.0;
  for (std::size_t g = 0; g < rep.size(); ++g) d += std::abs(count[g] - rep[g]);
  return d;
}

double feature_value(const Problem& p, const Path& path, std::size_t hi,
                     std::vector<double>& counts) {
  const ScoringFeature& feature = p.spec.scoring[hi];
  double f = 0.0;
  switch (feature.kind) {
    case ScoringFeature::Kind::kCount:
      for (const auto& s : path)
        if (s.e && s.e->matches[hi]) f += 1.0;
      break;
    case ScoringFeature::Kind::kDistribution:
      f = distribution_distance(p, path, hi, counts);
      break;
    case ScoringFeature::Kind::kPrior:
      for (const auto& s : path)
        if (s.e) f += s.e->prior;
      break;
    case ScoringFeature::Kind::kSupport:
      for (const auto& s : path)
        if (s.e) f += s.e->support;
      break;
  }
  return f;
}

// The agent's route: from its origin through the visits in time order.
double path_route(const Domain& domain, const Path& path) {
  const DiagnosisSpec& spec = domain.diagnosis;
  std::string at = spec.origin.value_or("");
  double r = 0.0;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    if (it->e) continue;
    const std::string& next = spec.contexts[static_cast<std::size_t>(it->context)];
    if (!at.empty()) r += domain.travel(at, next);
    at = next;
  }
  return r;
}

}  // namespace

std::string sequence_key(const Hypothesis& h) {
  std::string k;
  for (const auto& a : h.actions) k += a.action.str() + "@" + a.context + " ";
  return k;
}

bool ranks_before(const Hypothesis& h, const Hypothesis& best, const std::string& best_key) {
  if (h.score > best.score + kTie) return true;
  if (h.score < best.score - kTie) return false;
  if (h.route < best.route - kTie) return true;
  if (h.route > best.route + kTie) return false;
  return sequence_key(h) < best_key;
}

Hypothesis hypothesis_of(const Domain& domain, const Problem& p, const Path& path,
                         const std::vector<int>& placed, bool with_actions) {
  std::vector<double> counts;
  return hypothesis_of(domain, p, path, placed, with_actions, counts);
}

Hypothesis hypothesis_of(const Domain& domain, const Problem& p, const Path& path,
                         const std::vector<int>& placed, bool with_actions,
                         std::vector<double>& counts) {
  const DiagnosisSpec& spec = domain.diagnosis;
  Hypothesis h;
  if (with_actions) {
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      DiagnosedAction a;
      a.context = it->context >= 0 ? spec.contexts[static_cast<std::size_t>(it->context)] : "";
      if (it->e) {
        a.action = it->e->action;
        a.produces = it->e->produces;
      } else {
        a.action = p.visit_action(it->context);
      }
      h.actions.push_back(std::move(a));
    }
    for (std::size_t u = 0; u < p.unaccounted.size(); ++u) {
      if (placed[u] >= 0)
        h.placed[p.unaccounted[u]] = spec.contexts[static_cast<std::size_t>(placed[u])];
      else
        h.lost.push_back(p.unaccounted[u]);
    }
  }
  for (std::size_t hi = 0; hi < spec.scoring.size(); ++hi) {
    const double f = feature_value(p, path, hi, counts);
    h.features.push_back(f);
    h.score += spec.scoring[hi].weight * f;
  }
  h.route = path_route(domain, path);
  return h;
}

}  // namespace situate::diagnosis
