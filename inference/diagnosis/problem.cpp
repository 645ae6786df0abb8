#include "inference/diagnosis/problem.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <set>

#include "inference/stock.hpp"

namespace situate::diagnosis {

Problem::Problem(const Domain& d, const WorldState& s)
    : spec(d.diagnosis), state(s), seen_(d.diagnosis) {
  ctx_var = seen_.context_var();
  kb = static_facts(d, s);  // with the state's further units (soda.2)
  for (const auto& f : s.facts) kb.add(f);
  segments = spec.visit.has_value() && !spec.contexts.empty();
  for (std::size_t i = 0; i < s.report.size(); ++i)
    rank_.emplace(s.report[i].item, static_cast<int>(i));
}

bool Problem::build(StopCheck& stop) {
  started_ = StopCondition::Clock::now();
  if (segments)
    prepare_segments(stop);
  else
    prepare_free(stop);
  if (!error.empty() || stop.stopped_now()) return false;
  return annotate_explanations(stop) && !stop.stopped_now();
}

void Problem::held(StopCheck& stop, std::size_t more) {
  explanations_ += more;
  if (helds_++ % 16 == 0)
    build_reserve_ = std::chrono::duration_cast<StopCondition::Clock::duration>(
        (StopCondition::Clock::now() - started_) * kFreeShareOfBuild);
  const auto per_explanation =
      std::chrono::nanoseconds(static_cast<std::int64_t>(explanations_) * kFreeNsPerExplanation);
  stop.reserve(std::max<StopCondition::Clock::duration>(per_explanation, build_reserve_));
}

int Problem::rank_of(const std::string& item) const {
  const auto it = rank_.find(item);
  return it != rank_.end() ? it->second
                           : static_cast<int>(state.report.size());  // unreported come after
}

void Problem::prepare_segments(StopCheck& stop) {
  const std::size_t n = spec.contexts.size();
  observed.assign(n, false);
  facts.assign(n, {});
  fact_expl.assign(n, {});
  std::set<std::string> accounted;
  // The latest observation of a context counts; its items in report order.
  for (const auto& obs : state.observations) {
    if (!obs.at) continue;
    const int c = context_index(*obs.at);
    if (c < 0) continue;
    observed[c] = true;
    std::vector<std::pair<int, Term>> seen;
    for (const auto& t : obs.seen) {
      seen.emplace_back(spec.observes ? rank_of(t.str()) : 0, t);
      if (spec.observes) accounted.insert(t.str());
    }
    std::stable_sort(seen.begin(), seen.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : a.second < b.second;
    });
    facts[c].clear();
    fact_expl[c].clear();
    for (auto& [r, t] : seen) {
      if (stop.stopped()) return;
      Term f = seen_.at(t, spec.contexts[c]);
      auto ex = explain(spec, ctx_var, kb, f, spec.contexts[c]);
      held(stop, ex.size());
      if (ex.empty()) {
        error = "no rule explains " + f.str();
        return;
      }
      facts[c].push_back(f);
      fact_expl[c].push_back(std::move(ex));
    }
    current = c;
  }
  // Items expected somewhere but seen nowhere: the unaccounted ones, each to be placed.
  std::vector<std::string> expected;
  for (const auto& p : state.report) expected.push_back(p.item);
  for (const auto& p : state.beliefs) expected.push_back(p.item);
  for (const auto& i : expected) {
    if (accounted.count(i)) continue;
    if (std::find(unaccounted.begin(), unaccounted.end(), i) != unaccounted.end()) continue;
    unaccounted.push_back(i);
  }
  std::stable_sort(unaccounted.begin(), unaccounted.end(), [&](const auto& a, const auto& b) {
    const int ra = rank_of(a), rb = rank_of(b);
    return ra != rb ? ra < rb : a < b;
  });

  for (const auto& u : unaccounted) unaccounted_rank.push_back(rank_of(u));
  item_expl.assign(unaccounted.size(), std::vector<std::vector<Explanation>>(n));
  for (std::size_t c = 0; c < n; ++c) {
    if (observed[c]) continue;
    candidates.push_back(visit_action(static_cast<int>(c)).str());
  }
  for (std::size_t u = 0; u < unaccounted.size(); ++u) {
    for (std::size_t c = 0; c < n; ++c) {
      if (observed[c]) continue;
      if (stop.stopped()) return;
      Term f = seen_.at(Term(unaccounted[u]), spec.contexts[c]);
      item_expl[u][c] = explain(spec, ctx_var, kb, f, spec.contexts[c]);
      held(stop, item_expl[u][c].size());
      for (const auto& e : item_expl[u][c])
        candidates.push_back(e.action.str() + "@" + spec.contexts[c]);
    }
  }
  initially_visited.assign(n, false);
  for (std::size_t c = 0; c < n; ++c)
    if (observed[c] && facts[c].empty()) initially_visited[c] = true;  // seen empty: never visited
}

void Problem::prepare_free(StopCheck& stop) {
  for (const auto& obs : state.observations)
    for (const auto& t : obs.seen) {
      if (stop.stopped()) return;
      auto ex = explain(spec, ctx_var, kb, t, "");
      held(stop, ex.size());
      if (ex.empty()) {
        error = "no rule explains " + t.str();
        return;
      }
      free_facts.push_back(t);
      free_expl.push_back(std::move(ex));
    }
}

int Problem::context_index(const std::string& id) const {
  for (std::size_t i = 0; i < spec.contexts.size(); ++i)
    if (spec.contexts[i] == id) return static_cast<int>(i);
  return -1;
}

Bindings Problem::context_binding(int c) const {
  Bindings b;
  if (!ctx_var.empty()) b.bind(ctx_var, Term(spec.contexts[static_cast<std::size_t>(c)]));
  return b;
}

Term Problem::visit_action(int c) const {
  return substitute(*spec.visit, context_binding(c));
}

std::string Problem::GroupPattern::key(const Term& fact) const {
  Bindings b;
  if (!match(pattern, fact, b)) return {};
  if (var.empty()) return "*";
  const Term* v = b.find(var);
  return v ? v->str() : std::string{};
}

void Problem::annotate(Explanation& e) {
  const std::size_t nh = spec.scoring.size();
  e.matches.assign(nh, 0);
  e.groups.assign(nh, {});
  for (std::size_t h = 0; h < nh; ++h) {
    const ScoringFeature& feature = spec.scoring[h];
    if (feature.kind == ScoringFeature::Kind::kCount) {
      for (const auto& p : feature.patterns) {
        Bindings b;
        if (match(p, e.action, b)) {
          e.matches[h] = 1;
          break;
        }
      }
    } else if (feature.kind == ScoringFeature::Kind::kDistribution) {
      for (const auto& f : e.produces)
        if (auto k = groups_[h].key(f); !k.empty()) e.groups[h].push_back(dist_group(h, k));
    }
  }
}

int Problem::dist_group(std::size_t h, const std::string& key) {
  auto [it, fresh] = dist_index_[h].try_emplace(key, static_cast<int>(dist_rep[h].size()));
  if (fresh) dist_rep[h].push_back(0.0);
  return it->second;
}

bool Problem::annotate_explanations(StopCheck& stop) {
  const std::size_t nh = spec.scoring.size();
  dist_index_.assign(nh, {});
  dist_rep.assign(nh, {});
  groups_.assign(nh, {});
  for (std::size_t h = 0; h < nh; ++h) {
    if (spec.scoring[h].kind != ScoringFeature::Kind::kDistribution) continue;
    GroupPattern& g = groups_[h];
    g.pattern = spec.scoring[h].patterns.front();
    const auto vars = variables_of(g.pattern);
    if (!vars.empty()) g.var = vars.front();
    // The reported distribution (group -> count of reported items), its groups in order.
    std::map<std::string, double> rep;
    for (const auto& p : state.report)
      if (auto k = g.key(seen_.at(Term(p.item), p.location)); !k.empty()) rep[k] += 1.0;
    for (const auto& [k, v] : rep) dist_rep[h][static_cast<std::size_t>(dist_group(h, k))] = v;
  }
  for (auto& per_ctx : fact_expl)
    for (auto& per_fact : per_ctx)
      for (auto& e : per_fact) annotate(e);
  for (auto& per_item : item_expl)
    for (auto& per_ctx : per_item) {
      if (stop.stopped()) return false;
      for (auto& e : per_ctx) annotate(e);
    }
  for (auto& per_fact : free_expl) {
    if (stop.stopped()) return false;
    for (auto& e : per_fact) annotate(e);
  }
  return true;
}

}  // namespace situate::diagnosis
