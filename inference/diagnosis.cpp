#include "inference/diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>

#include "inference/diagnosis/explanation.hpp"
#include "inference/diagnosis/problem.hpp"

namespace situate {

using namespace diagnosis;  // this file's own parts

namespace {

class DiagnosisSearch {
 public:
  DiagnosisSearch(const Domain& d, const WorldState& s, DiagnosisResult& out)
      : domain_(d), spec_(d.diagnosis), out_(out), p_(d, s) {
    for (const auto& h : spec_.scoring) out_.feature_names.push_back(h.name);
  }

  // The problem, built once, and the tree's starting point.
  bool prepare() {
    if (!p_.build()) {
      out_.problem = p_.error;
      return false;
    }
    out_.unaccounted = p_.unaccounted;
    out_.candidates = p_.candidates;
    visited_ = p_.initially_visited;
    placed_.assign(p_.unaccounted.size(), -1);
    return true;
  }

  // The paper's whole tree, up to the spec's budget: the reference method.
  void run_full_tree() {
    budget_ = spec_.max_tree_nodes;
    display_ = false;
    expand(-1);
    if (stopped()) return;
    out_.found = have_best_;
    if (best_node_ >= 0) out_.tree.chosen = out_.tree.path_to(best_node_);
  }

  void run(const DiagnosisOptions& options) {
    stop_ = StopCheck(options.stop);
    if (stop_.stopped_now()) return (void)stopped();
    if (!prepare()) return;
    if (options.method == DiagnosisMethod::kFullTree || !prepare_exact()) return run_full_tree();
    run_exact(options.display_nodes);
  }

 private:
  struct Step {
    const Explanation* e = nullptr;  // null for a visit
    int context = -1;
    int item = -1;  // unaccounted item placed by this step, or -1
  };

  // ---- the tree ---------------------------------------------------------------------
  // Stopped from outside: no answer, and why. The display tree is not polled (it is bounded
  // by display_nodes and the answer is known by then).
  bool stopped() {
    if (stop_.reason() == StopReason::kNone) return false;
    out_.found = false;
    out_.problem = to_string(stop_.reason());
    out_.stopped = stop_.reason();
    out_.stats.exhausted = false;
    return true;
  }

  bool budget_left() {
    if (!display_ && stop_.stopped()) return false;
    if (out_.tree.nodes.size() < budget_) return true;
    out_.tree.truncated = true;
    if (!display_) out_.stats.exhausted = false;  // a display tree's cut costs no exactness
    return false;
  }

  TreeNode step_node(std::int32_t parent, const Step& s) const {
    TreeNode n;
    n.parent = parent;
    if (s.e) {
      n.label = s.e->action.str();
      if (s.context >= 0) n.note = "at " + spec_.contexts[static_cast<std::size_t>(s.context)];
    } else {
      n.label = substitute(*spec_.visit, p_.context_binding(s.context)).str();
    }
    return n;
  }

  std::int32_t add_node(std::int32_t parent, const Step& s) {
    ++out_.stats.generated;
    return out_.tree.add(step_node(parent, s));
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
        last_rank_ = p_.unaccounted_rank[static_cast<std::size_t>(s.item)];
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
    if (p_.observed[uc]) {
      const std::size_t last = p_.facts[uc].size() - 1;  // backwards: the latest first
      open_pos_ = 0;
      for (const auto& e : p_.fact_expl[uc][last]) descend(parent, Step{&e, c, -1});
      return;
    }
    last_rank_ = std::numeric_limits<int>::max();
    for (std::size_t u = 0; u < p_.unaccounted.size(); ++u) {
      if (placed_[u] >= 0) continue;
      for (const auto& e : p_.item_expl[u][uc]) descend(parent, Step{&e, c, static_cast<int>(u)});
    }
  }

  void expand(std::int32_t id) {
    ++out_.stats.expanded;
    if (!p_.segments) return expand_free(id);
    if (open_ >= 0) {
      const auto uc = static_cast<std::size_t>(open_);
      if (p_.observed[uc]) {
        const auto emitted = static_cast<std::size_t>(open_pos_);
        if (emitted < p_.facts[uc].size()) {
          const std::size_t next = p_.facts[uc].size() - 1 - emitted;
          for (const auto& e : p_.fact_expl[uc][next]) descend(id, Step{&e, open_, -1});
          return;
        }
      } else {
        for (std::size_t u = 0; u < p_.unaccounted.size(); ++u) {
          if (placed_[u] >= 0) continue;
          if (p_.unaccounted_rank[u] >= last_rank_) continue;  // report order within a visit
          for (const auto& e : p_.item_expl[u][uc])
            descend(id, Step{&e, open_, static_cast<int>(u)});
        }
      }
      descend(id, Step{nullptr, open_, -1});  // the visit that opened this context
      return;
    }
    // Closed: the earliest action so far is a visit (or nothing yet).
    if (all_observed_explained()) evaluate(id);
    if (path_.empty() && p_.current >= 0 &&
        !p_.facts[static_cast<std::size_t>(p_.current)].empty()) {
      open_segment(id, p_.current);  // the current observation is explained first
      return;
    }
    for (std::size_t c = 0; c < spec_.contexts.size(); ++c)
      if (!visited_[c]) open_segment(id, static_cast<int>(c));
  }

  void expand_free(std::int32_t id) {
    std::set<Term> covered;
    for (const auto& s : path_) covered.insert(s.e->produces.begin(), s.e->produces.end());
    for (std::size_t i = 0; i < p_.free_facts.size(); ++i) {
      if (covered.count(p_.free_facts[i])) continue;
      for (const auto& e : p_.free_expl[i]) descend(id, Step{&e, -1, -1});
      return;
    }
    evaluate(id);
  }

  bool all_observed_explained() const {
    for (std::size_t c = 0; c < spec_.contexts.size(); ++c)
      if (p_.observed[c] && !p_.facts[c].empty() && !visited_[c]) return false;
    return true;
  }

  // ---- ranking ------------------------------------------------------------------------

  // The hypothesis of the current path: actions (if asked), placements, features, route.
  Hypothesis path_hypothesis(bool with_actions) {
    Hypothesis h;
    if (with_actions) {
      for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
        DiagnosedAction a;
        a.context = it->context >= 0 ? spec_.contexts[static_cast<std::size_t>(it->context)] : "";
        if (it->e) {
          a.action = it->e->action;
          a.produces = it->e->produces;
        } else {
          a.action = substitute(*spec_.visit, p_.context_binding(it->context));
        }
        h.actions.push_back(std::move(a));
      }
      for (std::size_t u = 0; u < p_.unaccounted.size(); ++u) {
        if (placed_[u] >= 0)
          h.placed[p_.unaccounted[u]] = spec_.contexts[static_cast<std::size_t>(placed_[u])];
        else
          h.lost.push_back(p_.unaccounted[u]);
      }
    }
    for (std::size_t hi = 0; hi < spec_.scoring.size(); ++hi) {
      const ScoringFeature& feature = spec_.scoring[hi];
      double f = 0.0;
      switch (feature.kind) {
        case ScoringFeature::Kind::kCount:
          for (const auto& s : path_)
            if (s.e && s.e->matches[hi]) f += 1.0;
          break;
        case ScoringFeature::Kind::kDistribution:
          f = distribution_distance(hi);
          break;
        case ScoringFeature::Kind::kPrior:
          for (const auto& s : path_)
            if (s.e) f += s.e->prior;
          break;
        case ScoringFeature::Kind::kSupport:
          for (const auto& s : path_)
            if (s.e) f += s.e->support;
          break;
      }
      h.features.push_back(f);
      h.score += feature.weight * f;
    }
    h.route = route();
    return h;
  }

  void mark_complete(std::int32_t id, const Hypothesis& h) {
    if (id < 0) return;
    TreeNode& node = out_.tree.nodes[static_cast<std::size_t>(id)];
    node.complete = true;
    node.score = h.score;
    for (std::size_t i = 0; i < h.features.size(); ++i)
      node.values[spec_.scoring[i].name] = h.features[i];
    node.values["route"] = h.route;
  }

  void evaluate(std::int32_t id) {
    ++out_.hypotheses;
    Hypothesis h = path_hypothesis(!display_);
    mark_complete(id, h);
    if (display_) return;  // the display tree only shows; the exact search chose already
    if (better(h)) {
      best_node_ = id;
      best_key_ = sequence_key(h);
      out_.best = std::move(h);
      have_best_ = true;
    }
  }

  // sum over groups |hypothesized - reported|, over the groups precomputed per explanation
  // (whole counts: exact in any order).
  double distribution_distance(std::size_t h) {
    const auto& rep = p_.dist_rep[h];
    dist_count_.assign(rep.size(), 0.0);
    for (const auto& s : path_)
      if (s.e)
        for (const int g : s.e->groups[h]) dist_count_[static_cast<std::size_t>(g)] += 1.0;
    double d = 0.0;
    for (std::size_t g = 0; g < rep.size(); ++g) d += std::abs(dist_count_[g] - rep[g]);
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
    if (h.score > out_.best.score + kEps) return true;
    if (h.score < out_.best.score - kEps) return false;
    if (h.route < out_.best.route - kEps) return true;
    if (h.route > out_.best.route + kEps) return false;
    return sequence_key(h) < best_key_;
  }

  // ---- the exact method -----------------------------------------------------------------
  static constexpr double kEps = 1e-9;
  static constexpr std::size_t kMaxRouteContexts = 16;  // Held-Karp table: 2^16 x 16 routes

  struct Option {
    int context = -1;                       // -1: the item is lost
    const Explanation* e = nullptr;         // null when lost
    double value = 0.0;                     // weighted count, prior and support features
    std::vector<std::pair<int, int>> incs;  // (distribution slot, group) per produced fact
    std::string token;                      // "action@context " in the sequence key
    int group = -1;                         // the one group it adds to (refined bound only)
  };
  struct Choice {
    int item = -1;  // unaccounted item, or -1 for an observed fact
    int dup = -1;   // for items sharing their report rank: the rank's index, else -1
    std::vector<Option> options;
    double base = 0.0;                          // refined bound: best value not closing a deficit
    std::vector<std::pair<int, double>> gains;  // and per group, the gain of closing one there
  };
  struct DistSlot {
    Term pattern;
    double weight = 0.0;
    std::map<std::string, int> index;
    std::vector<int> reported;  // per group
  };
  struct Incumbent {
    double score = 0.0;
    std::vector<int> choice;
    std::uint64_t mask = 0;
    double route = 0.0;
    bool route_known = false;
    std::string key;
    std::vector<int> order;  // visited route indices in time order (the current one excluded)
    bool key_known = false;
  };

  int slot_group(DistSlot& d, const std::string& key) {
    auto [it, fresh] = d.index.emplace(key, static_cast<int>(d.reported.size()));
    if (fresh) d.reported.push_back(0);
    return it->second;
  }

  Option make_option(int c, const Explanation* e) {
    Option o;
    o.context = c;
    o.e = e;
    if (!e) return o;
    o.token = e->action.str() + "@" + spec_.contexts[static_cast<std::size_t>(c)] + " ";
    int slot = 0;
    for (const auto& heur : spec_.scoring) {
      switch (heur.kind) {
        case ScoringFeature::Kind::kCount:
          for (const auto& p : heur.patterns) {
            Bindings b;
            if (match(p, e->action, b)) {
              o.value += heur.weight;
              break;
            }
          }
          break;
        case ScoringFeature::Kind::kPrior:
          o.value += heur.weight * e->prior;
          break;
        case ScoringFeature::Kind::kSupport:
          o.value += heur.weight * e->support;
          break;
        case ScoringFeature::Kind::kDistribution: {
          DistSlot& d = slots_[static_cast<std::size_t>(slot++)];
          for (const auto& f : e->produces)
            if (auto k = Problem::group_key(d.pattern, f); !k.empty())
              o.incs.emplace_back(slot - 1, slot_group(d, k));
          break;
        }
      }
    }
    return o;
  }

  // Sets up the choices and the route table; false when the exact method does not apply.
  bool prepare_exact() {
    if (!p_.segments) return false;
    const std::size_t n = spec_.contexts.size();
    // Visit strings must not be prefixes of one another (keys compare segment by segment).
    visit_token_.assign(n, {});
    for (std::size_t c = 0; c < n; ++c)
      visit_token_[c] = substitute(*spec_.visit, p_.context_binding(static_cast<int>(c))).str() +
                        "@" + spec_.contexts[c] + " ";
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        if (a != b && visit_token_[b].compare(0, visit_token_[a].size(), visit_token_[a]) == 0)
          return false;
    // The route's points: every context that can be visited, the current one as the fixed end.
    end_ = (p_.current >= 0 && !p_.facts[static_cast<std::size_t>(p_.current)].empty()) ? p_.current
                                                                                        : -1;
    route_index_.assign(n, -1);
    route_context_.clear();
    for (std::size_t c = 0; c < n; ++c) {
      if (static_cast<int>(c) == end_ || (p_.observed[c] && p_.facts[c].empty())) continue;
      route_index_[c] = static_cast<int>(route_context_.size());
      route_context_.push_back(static_cast<int>(c));
    }
    if (route_context_.size() > kMaxRouteContexts) return false;
    const std::size_t k = route_context_.size();
    const std::string origin = spec_.origin.value_or("");
    auto travel = [&](const std::string& a, int c) {
      return domain_.travel(a, spec_.contexts[static_cast<std::size_t>(c)]);
    };
    leg_.assign(k, std::vector<double>(k, 0.0));
    first_.assign(k, 0.0);
    last_.assign(k, 0.0);
    for (std::size_t i = 0; i < k; ++i) {
      const std::string& ci = spec_.contexts[static_cast<std::size_t>(route_context_[i])];
      for (std::size_t j = 0; j < k; ++j) leg_[i][j] = travel(ci, route_context_[j]);
      if (!origin.empty()) first_[i] = travel(origin, route_context_[i]);
      if (end_ >= 0) last_[i] = travel(ci, end_);
    }
    origin_end_ = (end_ >= 0 && !origin.empty()) ? travel(origin, end_) : 0.0;
    metric_ = travel_is_metric(origin);
    to_end_memo_.assign(k << k, std::numeric_limits<double>::quiet_NaN());

    // ScoringFeature slots for the distribution features, with the reported counts.
    for (const auto& heur : spec_.scoring) {
      if (heur.kind != ScoringFeature::Kind::kDistribution) continue;
      DistSlot d;
      d.pattern = heur.patterns.front();
      d.weight = heur.weight;
      for (const auto& [g, v] : p_.reported(d.pattern))
        d.reported[static_cast<std::size_t>(slot_group(d, g))] = static_cast<int>(v);
      slots_.push_back(std::move(d));
    }
    // The choices: observed facts (context by context, in the order seen), then the items.
    base_mask_ = 0;
    for (std::size_t c = 0; c < n; ++c) {
      if (!p_.observed[c] || p_.facts[c].empty()) continue;
      if (route_index_[c] >= 0) base_mask_ |= std::uint64_t{1} << route_index_[c];
      for (const auto& ex : p_.fact_expl[c]) {
        Choice ch;
        for (const auto& e : ex) ch.options.push_back(make_option(static_cast<int>(c), &e));
        choices_.push_back(std::move(ch));
      }
    }
    std::map<int, int> rank_count;
    for (const auto& u : p_.unaccounted) ++rank_count[p_.rank_of(u)];
    std::map<int, int> dup_index;
    for (std::size_t u = 0; u < p_.unaccounted.size(); ++u) {
      Choice ch;
      ch.item = static_cast<int>(u);
      const int r = p_.rank_of(p_.unaccounted[u]);
      if (rank_count[r] > 1)
        ch.dup = dup_index.emplace(r, static_cast<int>(dup_index.size())).first->second;
      for (std::size_t c = 0; c < n; ++c) {
        if (p_.observed[c]) continue;
        for (const auto& e : p_.item_expl[u][c])
          ch.options.push_back(make_option(static_cast<int>(c), &e));
      }
      ch.options.push_back(make_option(-1, nullptr));
      choices_.push_back(std::move(ch));
    }
    // The refined bound needs one distribution feature, penalised, and at most one fact per option.
    refined_ = slots_.size() == 1 && slots_.front().weight < 0.0;
    for (auto& ch : choices_)
      for (auto& o : ch.options) {
        if (o.incs.size() > 1) refined_ = false;
        if (o.incs.size() == 1) o.group = o.incs.front().second;
      }
    if (refined_) {
      const double w = slots_.front().weight;
      group_gains_.assign(slots_.front().reported.size(), {});
      suffix_base_.assign(choices_.size() + 1, 0.0);
      for (std::size_t i = choices_.size(); i-- > 0;) {
        Choice& ch = choices_[i];
        ch.base = -std::numeric_limits<double>::infinity();
        for (const auto& o : ch.options)
          ch.base = std::max(ch.base, o.group < 0 ? o.value : o.value + w);
        std::map<int, double> best;
        for (const auto& o : ch.options)
          if (o.group >= 0 && o.value - w > ch.base)
            best[o.group] =
                std::max(best.count(o.group) ? best[o.group] : 0.0, o.value - w - ch.base);
        ch.gains.assign(best.begin(), best.end());
        suffix_base_[i] = suffix_base_[i + 1] + ch.base;
      }
    }
    dup_used_.assign(n * dup_index.size(), 0);
    dup_groups_ = dup_index.size();
    // Suffix bounds: best value and most facts still to come, from each choice on.
    const std::size_t m = choices_.size();
    suffix_value_.assign(m + 1, 0.0);
    suffix_facts_.assign(slots_.size(), std::vector<int>(m + 1, 0));
    for (std::size_t i = m; i-- > 0;) {
      double best = -std::numeric_limits<double>::infinity();
      std::vector<int> most(slots_.size(), 0);
      for (const auto& o : choices_[i].options) {
        best = std::max(best, o.value);
        std::vector<int> cnt(slots_.size(), 0);
        for (const auto& [sl, g] : o.incs) ++cnt[static_cast<std::size_t>(sl)];
        for (std::size_t sl = 0; sl < slots_.size(); ++sl) most[sl] = std::max(most[sl], cnt[sl]);
      }
      suffix_value_[i] = suffix_value_[i + 1] + best;
      for (std::size_t sl = 0; sl < slots_.size(); ++sl)
        suffix_facts_[sl][i] = suffix_facts_[sl][i + 1] + most[sl];
    }
    counts_.clear();
    excess_.assign(slots_.size(), 0);
    deficit_.assign(slots_.size(), 0);
    for (std::size_t sl = 0; sl < slots_.size(); ++sl) {
      counts_.emplace_back(slots_[sl].reported.size(), 0);
      deficit_[sl] = std::accumulate(slots_[sl].reported.begin(), slots_[sl].reported.end(), 0);
    }
    ctx_items_.assign(n, 0);
    choice_.assign(m, -1);
    order_.assign(m, {});
    return true;
  }

  // Non-negative legs and the triangle inequality over the route's points: then visiting more
  // contexts never shortens the route, and a tie-only subtree can be cut by its route.
  bool travel_is_metric(const std::string& origin) const {
    const std::size_t k = route_context_.size();
    // Points: 0..k-1 the contexts, k the origin (as a start), k+1 the end (as a finish).
    auto d = [&](std::size_t a, std::size_t b) -> double {
      if (a == k) return b == k + 1 ? origin_end_ : (origin.empty() ? 0.0 : first_[b]);
      if (b == k + 1) return end_ >= 0 ? last_[a] : 0.0;
      return leg_[a][b];
    };
    for (std::size_t a = 0; a <= k; ++a)
      for (std::size_t c = 0; c < k + 2; ++c) {
        if (c == k || a == c) continue;
        if (d(a, c) < 0.0) return false;
        for (std::size_t b = 0; b < k; ++b)
          if (b != a && b != c && d(a, c) > d(a, b) + d(b, c) + kEps) return false;
      }
    return true;
  }

  // Held-Karp, backwards: the cheapest way from route point v through every point of R to the
  // end (or to nowhere when the current observation explains nothing).
  double to_end(std::uint64_t R, std::size_t v) {
    double& memo = to_end_memo_[R * route_context_.size() + v];
    if (!std::isnan(memo)) return memo;
    double best = std::numeric_limits<double>::infinity();
    if (R == 0) {
      best = end_ >= 0 ? last_[v] : 0.0;
    } else {
      for (std::size_t u = 0; u < route_context_.size(); ++u)
        if (R >> u & 1U)
          best = std::min(best, leg_[v][u] + to_end(R & ~(std::uint64_t{1} << u), u));
    }
    memo = best;
    return best;
  }

  // The minimum route through the visited points W (the end last).
  double min_route(std::uint64_t W) {
    if (W == 0) return origin_end_;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t u = 0; u < route_context_.size(); ++u)
      if (W >> u & 1U) best = std::min(best, first_[u] + to_end(W & ~(std::uint64_t{1} << u), u));
    return best;
  }

  // The lexicographically smallest key among the minimum routes of a choice: the order (route
  // indices in time order, the end excluded) and the key itself.
  std::pair<std::vector<int>, std::string> smallest_key(const std::vector<int>& choice,
                                                        std::uint64_t W, double route_min) {
    std::vector<std::string> seg(spec_.contexts.size());
    for (std::size_t c = 0; c < seg.size(); ++c) seg[c] = visit_token_[c];
    for (std::size_t i = 0; i < choices_.size(); ++i) {
      const Option& o = choices_[i].options[static_cast<std::size_t>(choice[i])];
      if (o.context >= 0) seg[static_cast<std::size_t>(o.context)] += o.token;
    }
    std::vector<int> order;
    std::string key;
    double acc = 0.0;
    int at = -1;  // the origin
    while (W != 0) {
      int pick = -1;
      double pick_leg = 0.0;
      for (std::size_t u = 0; u < route_context_.size(); ++u) {
        if (!(W >> u & 1U)) continue;
        const double leg = at < 0 ? first_[u] : leg_[static_cast<std::size_t>(at)][u];
        if (acc + leg + to_end(W & ~(std::uint64_t{1} << u), u) > route_min + kEps) continue;
        const auto cu = static_cast<std::size_t>(route_context_[u]);
        if (pick < 0 ||
            seg[cu] <
                seg[static_cast<std::size_t>(route_context_[static_cast<std::size_t>(pick)])]) {
          pick = static_cast<int>(u);
          pick_leg = leg;
        }
      }
      if (pick < 0) throw std::logic_error("diagnosis: no ordering attains the minimum route");
      acc += pick_leg;
      at = pick;
      W &= ~(std::uint64_t{1} << pick);
      order.push_back(pick);
      key += seg[static_cast<std::size_t>(route_context_[static_cast<std::size_t>(pick)])];
    }
    if (end_ >= 0) key += seg[static_cast<std::size_t>(end_)];
    return {std::move(order), std::move(key)};
  }

  double incumbent_route() {
    if (!inc_.route_known) {
      inc_.route = min_route(inc_.mask);
      inc_.route_known = true;
    }
    return inc_.route;
  }

  const std::string& incumbent_key() {
    if (!inc_.key_known) {
      auto [order, key] = smallest_key(inc_.choice, inc_.mask, incumbent_route());
      inc_.order = std::move(order);
      inc_.key = std::move(key);
      inc_.key_known = true;
    }
    return inc_.key;
  }

  double distribution_score() const {
    double s = 0.0;
    for (std::size_t sl = 0; sl < slots_.size(); ++sl)
      s += slots_[sl].weight * (excess_[sl] + deficit_[sl]);
    return s;
  }

  // The best score any completion of choices [i, m) can reach from here.
  double bound(std::size_t i) const {
    double ub = value_ + suffix_value_[i];
    for (std::size_t sl = 0; sl < slots_.size(); ++sl) {
      const double w = slots_[sl].weight;
      const int M = suffix_facts_[sl][i];
      const int lo = excess_[sl] + std::max(0, deficit_[sl] - M),
                hi = excess_[sl] + deficit_[sl] + M;
      ub += w * (w < 0.0 ? lo : hi);
    }
    return ub;
  }

  // A tighter bound with one penalised distribution feature w < 0: every remaining choice either
  // adds to a group still short of its report (its value - w) or not (its value + w when it adds
  // a fact, its value when not). Deficits only shrink, so at most deficit_g choices gain in group
  // g, and at most the total deficit gain at all: the bound takes the better of the two caps.
  double refined_bound(std::size_t i) {
    const double w = slots_.front().weight;
    const auto& cnt = counts_.front();
    const auto& rep = slots_.front().reported;
    for (auto& v : group_gains_) v.clear();
    gains_.clear();
    for (std::size_t j = i; j < choices_.size(); ++j) {
      double up = 0.0;
      for (const auto& [g, gain] : choices_[j].gains)
        if (cnt[static_cast<std::size_t>(g)] < rep[static_cast<std::size_t>(g)]) {
          group_gains_[static_cast<std::size_t>(g)].push_back(gain);
          up = std::max(up, gain);
        }
      if (up > 0.0) gains_.push_back(up);
    }
    auto top = [](std::vector<double>& v, int k) {
      const auto n = std::min(v.size(), static_cast<std::size_t>(std::max(0, k)));
      if (n == 0) return 0.0;
      if (n == 1) return *std::max_element(v.begin(), v.end());
      if (n < v.size())
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n - 1), v.end(),
                         std::greater<>());
      return std::accumulate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n), 0.0);
    };
    double per_group = 0.0;
    for (std::size_t g = 0; g < rep.size(); ++g) per_group += top(group_gains_[g], rep[g] - cnt[g]);
    const double overall = top(gains_, deficit_.front());
    return value_ + w * (excess_.front() + deficit_.front()) + suffix_base_[i] +
           std::min(per_group, overall);
  }

  void apply(const Option& o, int sign) {
    value_ += sign * o.value;
    for (const auto& [sl, g] : o.incs) {
      const auto usl = static_cast<std::size_t>(sl);
      int& h = counts_[usl][static_cast<std::size_t>(g)];
      const int r = slots_[usl].reported[static_cast<std::size_t>(g)];
      if (sign > 0) {
        if (h < r)
          --deficit_[usl];
        else
          ++excess_[usl];
        ++h;
      } else {
        --h;
        if (h < r)
          ++deficit_[usl];
        else
          --excess_[usl];
      }
    }
  }

  void leaf() {
    ++leaves_;
    const double s = value_ + distribution_score();
    const std::uint64_t mask = mask_;
    if (!have_inc_ || s > inc_.score + kEps) {
      inc_ = Incumbent{s, choice_, mask, 0.0, false, {}, {}, false};
      have_inc_ = true;
      return;
    }
    if (s < inc_.score - kEps) return;
    const double r = min_route(mask), rb = incumbent_route();
    if (r > rb + kEps) return;
    if (r < rb - kEps) {
      inc_ = Incumbent{s, choice_, mask, r, true, {}, {}, false};
      return;
    }
    auto [order, key] = smallest_key(choice_, mask, r);
    if (key < incumbent_key())
      inc_ = Incumbent{s, choice_, mask, r, true, std::move(key), std::move(order), true};
  }

  bool allowed(const Choice& ch, const Option& o) const {
    if (ch.dup < 0 || o.context < 0) return true;
    return !dup_used_[static_cast<std::size_t>(o.context) * dup_groups_ +
                      static_cast<std::size_t>(ch.dup)];
  }

  void place(const Choice& ch, const Option& o, int sign) {
    apply(o, sign);
    if (ch.item < 0 || o.context < 0) return;
    const auto c = static_cast<std::size_t>(o.context);
    if (ch.dup >= 0)
      dup_used_[c * dup_groups_ + static_cast<std::size_t>(ch.dup)] = sign > 0 ? 1 : 0;
    ctx_items_[c] += sign;
    const int ri = route_index_[c];
    if (ctx_items_[c] > 0)
      mask_ |= std::uint64_t{1} << ri;
    else
      mask_ &= ~(std::uint64_t{1} << ri);
  }

  void branch(std::size_t i) {
    if (stop_.stopped()) return;
    ++out_.stats.expanded;
    if (i == choices_.size()) return leaf();
    const Choice& ch = choices_[i];
    // Best first: each option's value given the counts so far.
    auto& order = order_[i];  // sized in prepare_exact: the recursion must not reallocate it
    order.clear();
    for (std::size_t k = 0; k < ch.options.size(); ++k) {
      const Option& o = ch.options[k];
      if (!allowed(ch, o)) continue;
      apply(o, +1);
      order.emplace_back(value_ + distribution_score(), k);
      apply(o, -1);
    }
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b2) {
      return a.first != b2.first ? a.first > b2.first : a.second < b2.second;
    });
    for (const auto& entry : order) {
      const std::size_t k = entry.second;
      const Option& o = ch.options[k];
      place(ch, o, +1);
      choice_[i] = static_cast<int>(k);
      ++out_.stats.generated;
      double ub = bound(i + 1);
      if (refined_ && have_inc_ && ub >= inc_.score - kEps) ub = std::min(ub, refined_bound(i + 1));
      bool cut = have_inc_ && ub < inc_.score - kEps;
      if (!cut && have_inc_ && metric_ && ub <= inc_.score + kEps)
        cut = min_route(mask_) > incumbent_route() + kEps;
      if (!cut) branch(i + 1);
      place(ch, o, -1);
    }
    choice_[i] = -1;
  }

  void run_exact(std::size_t display_nodes) {
    mask_ = base_mask_;
    branch(0);
    if (stopped()) return;
    const std::size_t searched = leaves_;
    const StageStats bb = out_.stats;
    if (!have_inc_) {  // every assignment is a hypothesis, so this cannot happen
      throw std::logic_error("diagnosis: the exact search found no assignment");
    }
    incumbent_key();  // the order of the chosen hypothesis

    // The display tree, then the chosen path as tree steps (backwards in time).
    budget_ = display_nodes;
    display_ = true;
    expand(-1);
    out_.stats = bb;
    out_.hypotheses += searched;

    std::vector<int> contexts_in_time;
    for (const int r : inc_.order)
      contexts_in_time.push_back(route_context_[static_cast<std::size_t>(r)]);
    if (end_ >= 0) contexts_in_time.push_back(end_);
    std::vector<std::vector<Step>> segment(spec_.contexts.size());
    for (std::size_t i = 0; i < choices_.size(); ++i) {
      const Option& o = choices_[i].options[static_cast<std::size_t>(inc_.choice[i])];
      if (o.context >= 0)
        segment[static_cast<std::size_t>(o.context)].push_back(
            Step{o.e, o.context, choices_[i].item});
    }
    path_.clear();
    std::fill(placed_.begin(), placed_.end(), -1);
    for (auto c = contexts_in_time.rbegin(); c != contexts_in_time.rend(); ++c) {
      const auto& seg = segment[static_cast<std::size_t>(*c)];
      for (auto s = seg.rbegin(); s != seg.rend(); ++s) {
        path_.push_back(*s);
        if (s->item >= 0) placed_[static_cast<std::size_t>(s->item)] = s->context;
      }
      path_.push_back(Step{nullptr, *c, -1});
    }
    out_.best = path_hypothesis(true);
    out_.found = true;
    graft_chosen_path();
    out_.stats.memory_bytes =
        to_end_memo_.capacity() * sizeof(double) + choices_.size() * sizeof(Choice);
  }

  // Finds the chosen path in the display tree, adding the nodes the cut left out; marks it.
  void graft_chosen_path() {
    InferenceTree& t = out_.tree;
    std::vector<std::vector<std::int32_t>> kids(t.nodes.size() + 1);
    for (std::size_t id = 0; id < t.nodes.size(); ++id)
      kids[static_cast<std::size_t>(t.nodes[id].parent) + 1].push_back(
          static_cast<std::int32_t>(id));
    std::int32_t at = -1;
    bool inside = true;
    for (const auto& s : path_) {
      TreeNode n = step_node(at, s);
      std::int32_t next = -1;
      if (inside)
        for (const std::int32_t k : kids[static_cast<std::size_t>(at) + 1]) {
          const TreeNode& x = t.nodes[static_cast<std::size_t>(k)];
          if (x.label == n.label && x.note == n.note) {
            next = k;
            break;
          }
        }
      if (next < 0) {
        inside = false;
        next = t.add(std::move(n));
      }
      at = next;
    }
    mark_complete(at, out_.best);
    t.chosen = at >= 0 ? t.path_to(at) : std::vector<std::int32_t>{};
  }

  // ---- the exact method's state -----------------------------------------------------------
  std::vector<std::string> visit_token_;
  int end_ = -1;                    // the current observation's context, last in time
  std::vector<int> route_index_;    // context -> route point, or -1
  std::vector<int> route_context_;  // route point -> context
  std::vector<std::vector<double>> leg_;
  std::vector<double> first_, last_;  // from the origin, to the end
  double origin_end_ = 0.0;
  bool metric_ = false;
  bool refined_ = false;
  std::vector<std::vector<std::pair<double, std::size_t>>> order_;  // per depth, reused
  std::vector<double> gains_, suffix_base_;
  std::vector<std::vector<double>> group_gains_;
  std::vector<double> to_end_memo_;  // Held-Karp memo, [R * k + v]
  std::vector<DistSlot> slots_;
  std::vector<Choice> choices_;
  std::vector<double> suffix_value_;
  std::vector<std::vector<int>> suffix_facts_;
  std::vector<std::vector<int>> counts_;
  std::vector<int> excess_, deficit_;
  std::vector<int> ctx_items_;
  std::vector<char> dup_used_;
  std::size_t dup_groups_ = 0;
  std::uint64_t base_mask_ = 0, mask_ = 0;
  std::vector<int> choice_;
  double value_ = 0.0;
  std::size_t leaves_ = 0;
  bool have_inc_ = false;
  StopCheck stop_{StopCondition{}};
  Incumbent inc_;
  std::size_t budget_ = 0;
  bool display_ = false;

 private:
  const Domain& domain_;
  const DiagnosisSpec& spec_;
  DiagnosisResult& out_;
  Problem p_;  // built once by prepare(), then only read

  std::vector<Step> path_;  // backwards in time
  std::vector<bool> visited_;
  std::vector<int> placed_;
  int open_ = -1, open_pos_ = 0, last_rank_ = 0;

  std::vector<double> dist_count_;
  bool have_best_ = false;
  std::int32_t best_node_ = -1;
  std::string best_key_;
};

}  // namespace

DiagnosisResult diagnose(const Domain& domain, const WorldState& state,
                         const DiagnosisOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  DiagnosisResult out;
  DiagnosisSearch search(domain, state, out);
  search.run(options);
  out.stats.memory_bytes += out.tree.nodes.capacity() * sizeof(TreeNode);
  // The tree is what the search stores (the exact method's own state is one path of choices).
  out.stats.peak_nodes = std::max(out.stats.peak_nodes, out.tree.nodes.size());
  out.stats.microseconds =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::map<std::string, std::string> hypothesized_world(const Domain& domain, const WorldState& state,
                                                      const DiagnosisResult& diagnosis) {
  std::map<std::string, std::string> world;
  const bool from_report = &believed(state) == &state.report;
  for (const auto& p : believed(state)) world[p.item] = p.location;
  if (from_report && domain.diagnosis.observes) {
    for (const auto& obs : state.observations)
      if (obs.at)
        for (const auto& t : obs.seen) world[t.str()] = *obs.at;
  }
  for (const auto& i : diagnosis.unaccounted) world.erase(i);
  for (const auto& [item, ctx] : diagnosis.best.placed) world[item] = ctx;
  for (const auto& [arm, item] : state.holding) world.erase(item);
  for (const auto& item : state.handed_over) world.erase(item);
  return world;
}

std::vector<Term> hypothesized_facts(const Domain& domain, const DiagnosisResult& diagnosis,
                                     const std::map<std::string, std::string>& world) {
  const DiagnosisSpec& spec = domain.diagnosis;
  const std::string ctx_var = context_variable(spec);
  std::string item_var;  // the pattern's seen thing: its first non-context variable (seen_fact)
  if (spec.observes)
    for (const auto& v : variables_of(*spec.observes))
      if (v != ctx_var) {
        item_var = v;
        break;
      }
  std::vector<Term> out;
  auto add = [&](Term f) {
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(std::move(f));
  };
  for (const auto& a : diagnosis.best.actions)
    for (const auto& f : a.produces) {
      Bindings b;
      const Term* item = nullptr;
      if (!item_var.empty() && !ctx_var.empty() && match(*spec.observes, f, b))
        item = b.find(item_var);
      if (!item) {
        add(f);
        continue;
      }
      if (auto it = world.find(item->str()); it != world.end())
        add(seen_fact(spec, ctx_var, *item, it->second));
    }
  return out;
}

}  // namespace situate
