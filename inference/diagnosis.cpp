#include "inference/diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

namespace situate {

namespace {

struct Explanation {
  Term action;
  std::vector<Term> produces;
  double prior = 0.0;
  int support = 0;
};

// The explanations of `fact` seen in `context` (bound to the visit's variable, if any).
std::vector<Explanation> explain(const DiagnosisSpec& spec, const std::string& ctx_var,
                                 const FactBase& kb, const Term& fact, const std::string& context) {
  std::vector<Explanation> out;
  for (const auto& rule : spec.rules) {
    for (const auto& produced : rule.produces) {
      Bindings b;
      if (!ctx_var.empty() && !context.empty()) b.bind(ctx_var, Term(context));
      if (!match(produced, fact, b)) continue;
      kb.solve(rule.requires_, rule.unless, b, [&](const Bindings& s) {
        Explanation e;
        e.action = substitute(rule.action, s);
        if (!e.action.is_ground()) return true;
        for (const auto& p : rule.produces) {
          Term t = substitute(p, s);
          if (t.is_ground()) e.produces.push_back(std::move(t));
        }
        e.prior = rule.prior;
        for (const auto& f : rule.supported_by)
          if (kb.holds(f, s)) ++e.support;
        const bool dup = std::any_of(out.begin(), out.end(),
                                     [&](const Explanation& x) { return x.action == e.action; });
        if (!dup) out.push_back(std::move(e));
        return true;
      });
    }
  }
  return out;
}

// The variable a visit binds, e.g. N in move(N).
std::string context_variable(const DiagnosisSpec& spec) {
  if (!spec.visit) return {};
  const auto vars = variables_of(*spec.visit);
  return vars.empty() ? std::string{} : vars.front();
}

Term seen_fact(const DiagnosisSpec& spec, const std::string& ctx_var, const Term& seen,
               const std::string& context) {
  if (!spec.observes) return seen;
  // observes is e.g. on(I,N): the seen thing binds its first non-context variable.
  Bindings b;
  if (!ctx_var.empty()) b.bind(ctx_var, Term(context));
  for (const auto& v : variables_of(*spec.observes)) {
    if (v == ctx_var) continue;
    b.bind(v, seen);
    break;
  }
  return substitute(*spec.observes, b);
}

class DiagnosisSearch {
 public:
  DiagnosisSearch(const Domain& d, const WorldState& s, DiagnosisResult& out)
      : domain_(d), spec_(d.diagnosis), state_(s), out_(out) {
    ctx_var_ = context_variable(spec_);
    kb_ = d.static_facts();
    for (const auto& f : s.facts) kb_.add(f);
    for (const auto& h : spec_.heuristics) out_.heuristic_names.push_back(h.name);
    segments_ = spec_.visit.has_value() && !spec_.contexts.empty();
  }

  void run() {
    if (segments_)
      prepare_segments();
    else
      prepare_free();
    if (!error_.empty()) {
      out_.problem = error_;
      return;
    }
    expand(-1);
    out_.found = have_best_;
    if (best_node_ >= 0) out_.tree.chosen = out_.tree.path_to(best_node_);
  }

 private:
  struct Step {
    const Explanation* e = nullptr;  // null for a visit
    int context = -1;
    int item = -1;  // unaccounted item placed by this step, or -1
  };

  // ---- preparation ------------------------------------------------------------------
  int rank_of(const std::string& item) const {
    for (std::size_t i = 0; i < state_.report.size(); ++i)
      if (state_.report[i].item == item) return static_cast<int>(i);
    return static_cast<int>(state_.report.size());  // unreported items come after, by name
  }

  void prepare_segments() {
    const std::size_t n = spec_.contexts.size();
    observed_.assign(n, false);
    facts_.assign(n, {});
    fact_expl_.assign(n, {});
    std::set<std::string> accounted;
    // The latest observation of a context counts; its items in report order.
    for (const auto& obs : state_.observations) {
      if (!obs.at) continue;
      const int c = context_index(*obs.at);
      if (c < 0) continue;
      observed_[c] = true;
      std::vector<std::pair<int, Term>> seen;
      for (const auto& t : obs.seen) {
        seen.emplace_back(spec_.observes ? rank_of(t.str()) : 0, t);
        if (spec_.observes) accounted.insert(t.str());
      }
      std::stable_sort(seen.begin(), seen.end(), [](const auto& a, const auto& b) {
        return a.first != b.first ? a.first < b.first : a.second < b.second;
      });
      facts_[c].clear();
      fact_expl_[c].clear();
      for (auto& [r, t] : seen) {
        Term f = seen_fact(spec_, ctx_var_, t, spec_.contexts[c]);
        auto ex = explain(spec_, ctx_var_, kb_, f, spec_.contexts[c]);
        if (ex.empty()) {
          error_ = "no rule explains " + f.str();
          return;
        }
        facts_[c].push_back(f);
        fact_expl_[c].push_back(std::move(ex));
      }
      current_ = c;
    }
    // Items expected somewhere but seen nowhere: the unaccounted ones, each to be placed.
    std::vector<std::string> expected;
    for (const auto& p : state_.report) expected.push_back(p.item);
    for (const auto& p : state_.beliefs) expected.push_back(p.item);
    for (const auto& i : expected) {
      if (accounted.count(i)) continue;
      if (std::find(unaccounted_.begin(), unaccounted_.end(), i) != unaccounted_.end()) continue;
      unaccounted_.push_back(i);
    }
    std::stable_sort(unaccounted_.begin(), unaccounted_.end(), [&](const auto& a, const auto& b) {
      const int ra = rank_of(a), rb = rank_of(b);
      return ra != rb ? ra < rb : a < b;
    });
    out_.unaccounted = unaccounted_;
    item_expl_.assign(unaccounted_.size(), std::vector<std::vector<Explanation>>(n));
    for (std::size_t c = 0; c < n; ++c) {
      if (observed_[c]) continue;
      out_.candidates.push_back(substitute(*spec_.visit, context_binding(static_cast<int>(c))).str());
    }
    for (std::size_t u = 0; u < unaccounted_.size(); ++u) {
      for (std::size_t c = 0; c < n; ++c) {
        if (observed_[c]) continue;
        Term f = seen_fact(spec_, ctx_var_, Term(unaccounted_[u]), spec_.contexts[c]);
        item_expl_[u][c] = explain(spec_, ctx_var_, kb_, f, spec_.contexts[c]);
        for (const auto& e : item_expl_[u][c])
          out_.candidates.push_back(e.action.str() + "@" + spec_.contexts[c]);
      }
    }
    visited_.assign(n, false);
    for (std::size_t c = 0; c < n; ++c)
      if (observed_[c] && facts_[c].empty()) visited_[c] = true;  // seen empty: never visited
    placed_.assign(unaccounted_.size(), -1);
  }

  void prepare_free() {
    for (const auto& obs : state_.observations)
      for (const auto& t : obs.seen) {
        auto ex = explain(spec_, ctx_var_, kb_, t, "");
        if (ex.empty()) {
          error_ = "no rule explains " + t.str();
          return;
        }
        free_facts_.push_back(t);
        free_expl_.push_back(std::move(ex));
      }
  }

  int context_index(const std::string& id) const {
    for (std::size_t i = 0; i < spec_.contexts.size(); ++i)
      if (spec_.contexts[i] == id) return static_cast<int>(i);
    return -1;
  }

  Bindings context_binding(int c) const {
    Bindings b;
    if (!ctx_var_.empty()) b.bind(ctx_var_, Term(spec_.contexts[static_cast<std::size_t>(c)]));
    return b;
  }

  // ---- the tree ---------------------------------------------------------------------
  bool budget_left() {
    if (out_.tree.nodes.size() < spec_.max_tree_nodes) return true;
    out_.tree.truncated = true;
    out_.stats.exhausted = false;
    return false;
  }

  std::int32_t add_node(std::int32_t parent, const Step& s) {
    TreeNode n;
    n.parent = parent;
    if (s.e) {
      n.label = s.e->action.str();
      if (s.context >= 0) n.note = "at " + spec_.contexts[static_cast<std::size_t>(s.context)];
    } else {
      n.label = substitute(*spec_.visit, context_binding(s.context)).str();
    }
    ++out_.stats.generated;
    return out_.tree.add(std::move(n));
  }

  // Pushes a step, expands below it, pops it.
  void descend(std::int32_t parent, const Step& s) {
    if (!budget_left()) return;
    const std::int32_t id = add_node(parent, s);
    path_.push_back(s);
    const int saved_open = open_, saved_pos = open_pos_, saved_rank = last_rank_;
    if (!s.e) {  // a visit closes the segment
      visited_[static_cast<std::size_t>(s.context)] = true;
      open_ = -1;
    } else {
      if (open_ != s.context) open_pos_ = 0;
      open_ = s.context;
      ++open_pos_;
      if (s.item >= 0) {
        placed_[static_cast<std::size_t>(s.item)] = s.context;
        last_rank_ = rank_of(unaccounted_[static_cast<std::size_t>(s.item)]);
      }
    }
    expand(id);
    if (!s.e) visited_[static_cast<std::size_t>(s.context)] = false;
    if (s.item >= 0) placed_[static_cast<std::size_t>(s.item)] = -1;
    open_ = saved_open;
    open_pos_ = saved_pos;
    last_rank_ = saved_rank;
    path_.pop_back();
  }

  void open_segment(std::int32_t parent, int c) {
    const auto uc = static_cast<std::size_t>(c);
    if (observed_[uc]) {
      const std::size_t last = facts_[uc].size() - 1;  // backwards: the latest first
      open_pos_ = 0;
      for (const auto& e : fact_expl_[uc][last]) descend(parent, Step{&e, c, -1});
      return;
    }
    last_rank_ = std::numeric_limits<int>::max();
    for (std::size_t u = 0; u < unaccounted_.size(); ++u) {
      if (placed_[u] >= 0) continue;
      for (const auto& e : item_expl_[u][uc]) descend(parent, Step{&e, c, static_cast<int>(u)});
    }
  }

  void expand(std::int32_t id) {
    ++out_.stats.expanded;
    if (!segments_) return expand_free(id);
    if (open_ >= 0) {
      const auto uc = static_cast<std::size_t>(open_);
      if (observed_[uc]) {
        const auto emitted = static_cast<std::size_t>(open_pos_);
        if (emitted < facts_[uc].size()) {
          const std::size_t next = facts_[uc].size() - 1 - emitted;
          for (const auto& e : fact_expl_[uc][next]) descend(id, Step{&e, open_, -1});
          return;
        }
      } else {
        for (std::size_t u = 0; u < unaccounted_.size(); ++u) {
          if (placed_[u] >= 0) continue;
          if (rank_of(unaccounted_[u]) >= last_rank_) continue;  // report order within a visit
          for (const auto& e : item_expl_[u][uc]) descend(id, Step{&e, open_, static_cast<int>(u)});
        }
      }
      descend(id, Step{nullptr, open_, -1});  // the visit that opened this context
      return;
    }
    // Closed: the earliest action so far is a visit (or nothing yet).
    if (all_observed_explained()) evaluate(id);
    if (path_.empty() && current_ >= 0 && !facts_[static_cast<std::size_t>(current_)].empty()) {
      open_segment(id, current_);  // the current observation is explained first
      return;
    }
    for (std::size_t c = 0; c < spec_.contexts.size(); ++c)
      if (!visited_[c]) open_segment(id, static_cast<int>(c));
  }

  void expand_free(std::int32_t id) {
    std::set<Term> covered;
    for (const auto& s : path_)
      covered.insert(s.e->produces.begin(), s.e->produces.end());
    for (std::size_t i = 0; i < free_facts_.size(); ++i) {
      if (covered.count(free_facts_[i])) continue;
      for (const auto& e : free_expl_[i]) descend(id, Step{&e, -1, -1});
      return;
    }
    evaluate(id);
  }

  bool all_observed_explained() const {
    for (std::size_t c = 0; c < spec_.contexts.size(); ++c)
      if (observed_[c] && !facts_[c].empty() && !visited_[c]) return false;
    return true;
  }

  // ---- ranking ------------------------------------------------------------------------
  static std::string group_key(const Term& pattern, const Term& fact) {
    Bindings b;
    if (!match(pattern, fact, b)) return {};
    const auto vars = variables_of(pattern);
    if (vars.empty()) return "*";
    const Term* v = b.find(vars.front());
    return v ? v->str() : std::string{};
  }

  void evaluate(std::int32_t id) {
    ++out_.hypotheses;
    Hypothesis h;
    for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
      DiagnosedAction a;
      a.context = it->context >= 0 ? spec_.contexts[static_cast<std::size_t>(it->context)] : "";
      if (it->e) {
        a.action = it->e->action;
        a.produces = it->e->produces;
      } else {
        a.action = substitute(*spec_.visit, context_binding(it->context));
      }
      h.actions.push_back(std::move(a));
    }
    for (std::size_t u = 0; u < unaccounted_.size(); ++u) {
      if (placed_[u] >= 0)
        h.placed[unaccounted_[u]] = spec_.contexts[static_cast<std::size_t>(placed_[u])];
      else
        h.lost.push_back(unaccounted_[u]);
    }
    for (const auto& heur : spec_.heuristics) {
      double f = 0.0;
      switch (heur.kind) {
        case Heuristic::Kind::kCount:
          for (const auto& s : path_) {
            if (!s.e) continue;
            for (const auto& p : heur.patterns) {
              Bindings b;
              if (match(p, s.e->action, b)) {
                f += 1.0;
                break;
              }
            }
          }
          break;
        case Heuristic::Kind::kDistribution: f = distribution_distance(heur.patterns.front()); break;
        case Heuristic::Kind::kPrior:
          for (const auto& s : path_)
            if (s.e) f += s.e->prior;
          break;
        case Heuristic::Kind::kSupport:
          for (const auto& s : path_)
            if (s.e) f += s.e->support;
          break;
      }
      h.features.push_back(f);
      h.score += heur.weight * f;
    }
    h.route = route();
    TreeNode* node = id >= 0 ? &out_.tree.nodes[static_cast<std::size_t>(id)] : nullptr;
    if (node) {
      node->complete = true;
      node->score = h.score;
      for (std::size_t i = 0; i < h.features.size(); ++i) node->values[spec_.heuristics[i].name] = h.features[i];
      node->values["route"] = h.route;
    }
    if (better(h)) {
      best_node_ = id;
      best_key_ = sequence_key(h);
      out_.best = std::move(h);
      have_best_ = true;
    }
  }

  // The reported distribution for a pattern, computed once per pattern.
  const std::map<std::string, double>& reported(const Term& pattern) {
    auto it = reported_.find(pattern);
    if (it != reported_.end()) return it->second;
    std::map<std::string, double> rep;
    for (const auto& p : state_.report) {
      Term f = seen_fact(spec_, ctx_var_, Term(p.item), p.location);
      if (auto k = group_key(pattern, f); !k.empty()) rep[k] += 1.0;
    }
    return reported_.emplace(pattern, std::move(rep)).first->second;
  }

  double distribution_distance(const Term& pattern) {
    std::map<std::string, double> hyp;
    for (const auto& s : path_)
      if (s.e)
        for (const auto& f : s.e->produces)
          if (auto k = group_key(pattern, f); !k.empty()) hyp[k] += 1.0;
    const auto& rep = reported(pattern);
    double d = 0.0;
    for (const auto& [k, v] : hyp) d += std::abs(v - (rep.count(k) ? rep.at(k) : 0.0));
    for (const auto& [k, v] : rep)
      if (!hyp.count(k)) d += v;
    return d;
  }

  double route() const {
    std::string at = spec_.origin.value_or("");
    double r = 0.0;
    for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
      if (it->e) continue;
      const std::string& next = spec_.contexts[static_cast<std::size_t>(it->context)];
      if (!at.empty()) r += domain_.travel(at, next);
      at = next;
    }
    return r;
  }

  static std::string sequence_key(const Hypothesis& h) {
    std::string k;
    for (const auto& a : h.actions) k += a.action.str() + "@" + a.context + " ";
    return k;
  }

  bool better(const Hypothesis& h) const {
    if (!have_best_) return true;
    constexpr double kEps = 1e-9;
    if (h.score > out_.best.score + kEps) return true;
    if (h.score < out_.best.score - kEps) return false;
    if (h.route < out_.best.route - kEps) return true;
    if (h.route > out_.best.route + kEps) return false;
    return sequence_key(h) < best_key_;
  }

 public:
  std::string error_;

 private:
  const Domain& domain_;
  const DiagnosisSpec& spec_;
  const WorldState& state_;
  DiagnosisResult& out_;
  FactBase kb_;
  std::string ctx_var_;
  bool segments_ = false;

  std::vector<bool> observed_;
  std::vector<std::vector<Term>> facts_;                     // per context, in time order
  std::vector<std::vector<std::vector<Explanation>>> fact_expl_;
  int current_ = -1;
  std::vector<std::string> unaccounted_;
  std::vector<std::vector<std::vector<Explanation>>> item_expl_;  // [item][context]
  std::vector<Term> free_facts_;
  std::vector<std::vector<Explanation>> free_expl_;

  std::vector<Step> path_;  // backwards in time
  std::vector<bool> visited_;
  std::vector<int> placed_;
  int open_ = -1, open_pos_ = 0, last_rank_ = 0;

  std::map<Term, std::map<std::string, double>> reported_;
  bool have_best_ = false;
  std::int32_t best_node_ = -1;
  std::string best_key_;
};

}  // namespace

DiagnosisResult diagnose(const Domain& domain, const WorldState& state) {
  const auto t0 = std::chrono::steady_clock::now();
  DiagnosisResult out;
  DiagnosisSearch search(domain, state, out);
  search.run();
  out.stats.memory_bytes = out.tree.nodes.capacity() * sizeof(TreeNode);
  out.stats.microseconds =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::map<std::string, std::string> hypothesized_world(const Domain& domain, const WorldState& state,
                                                      const DiagnosisResult& diagnosis) {
  std::map<std::string, std::string> world;
  const auto& base = state.beliefs.empty() ? state.report : state.beliefs;
  for (const auto& p : base) world[p.item] = p.location;
  if (state.beliefs.empty() && domain.diagnosis.observes) {
    for (const auto& obs : state.observations)
      if (obs.at)
        for (const auto& t : obs.seen) world[t.str()] = *obs.at;
  }
  for (const auto& i : diagnosis.unaccounted) world.erase(i);
  for (const auto& [item, ctx] : diagnosis.best.placed) world[item] = ctx;
  for (const auto& [arm, item] : state.holding) world.erase(item);
  return world;
}

}  // namespace situate
