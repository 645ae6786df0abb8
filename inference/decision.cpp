#include "inference/decision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "inference/planning/admissible_cost.hpp"
#include "inference/stock.hpp"

namespace situate {

namespace {
using Clock = std::chrono::steady_clock;

double micros_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

bool mentions(const Term& t, const std::string& atom) {
  if (t.args.empty()) return t.functor == atom;
  return std::any_of(t.args.begin(), t.args.end(),
                     [&](const Term& a) { return mentions(a, atom); });
}

// Objects in abduction order: the one acted on most recently first.
std::vector<std::string> level_order(const std::vector<GoalAction>& cands,
                                     const DiagnosisResult& dx) {
  std::vector<std::string> objs;
  for (const auto& c : cands)
    if (std::find(objs.begin(), objs.end(), c.object) == objs.end()) objs.push_back(c.object);
  auto last_time = [&](const std::string& o) {
    const auto& acts = dx.best.actions;
    for (std::size_t i = acts.size(); i-- > 0;)
      if (mentions(acts[i].action, o)) return static_cast<long>(i);
    return -1L;
  };
  std::stable_sort(objs.begin(), objs.end(), [&](const std::string& a, const std::string& b) {
    const long ta = last_time(a), tb = last_time(b);
    return ta != tb ? ta > tb : a < b;
  });
  return objs;
}
}  // namespace

std::string object_of(const Domain& d, const Term& goal) {
  const GoalActionSchema* g = d.goal_action(goal.functor);
  if (!g) return goal.args.empty() ? goal.str() : goal.args.front().str();
  for (std::size_t i = 0; i < g->params.size() && i < goal.args.size(); ++i)
    if (g->params[i] == g->object) return goal.args[i].str();
  return goal.str();
}

FactBase decision_facts(const Domain& domain, const WorldState& state, const DiagnosisResult& dx) {
  FactBase kb = static_facts(domain, state);
  for (const auto& f : state.retracted) kb.erase(f);
  for (const auto& f : state.facts) kb.add(f);
  // The actions the hypothesis explains; where items are, one picture for the rules and for
  // the planner: the hypothesized world's (believed_at, and the hypothesis' on(I,N) as that
  // world has them now).
  for (const auto& a : dx.best.actions) kb.add(a.action);
  const auto world = hypothesized_world(domain, state, dx);
  for (const auto& f : hypothesized_facts(domain, dx, world)) kb.add(f);
  for (const auto& [item, loc] : world) kb.add(Term("believed_at", {Term(item), Term(loc)}));
  for (const auto& r : state.requests) kb.add(Term("requested", {Term(r)}));
  if (!state.robot_at.empty()) kb.add(Term("robot_at", {Term(state.robot_at)}));
  for (const auto& [arm, item] : state.holding) kb.add(Term("holding", {Term(arm), Term(item)}));
  for (const auto& i : dx.best.lost) kb.add(Term("lost", {Term(i)}));
  return kb;
}

namespace {
// Whether goal action `g` decomposes over `kb`: its schema's `where` (where the rearranged item
// is now) holds for it. The planner decomposes it over the same facts; a goal action it cannot
// decompose (an item the agent misplaced that the robot has carried away and not seen since)
// is not one the cycle can take.
bool decomposable(const Domain& domain, const FactBase& kb, const Term& g) {
  const GoalActionSchema* gs = domain.goal_action(g.functor);
  if (!gs || gs->where.empty()) return true;  // no schema: the planner says so
  Bindings b;
  for (std::size_t i = 0; i < gs->params.size() && i < g.args.size(); ++i)
    b.bind(gs->params[i], g.args[i]);
  bool found = false;
  kb.solve(gs->where, {}, b, [&](const Bindings&) {
    found = true;
    return false;
  });
  return found;
}
}  // namespace

std::vector<GoalAction> candidate_goal_actions(const Domain& domain, const FactBase& kb) {
  std::vector<GoalAction> out;
  for (const auto& rule : domain.decision.rules) {
    const double bonus =
        domain.decision.bonuses.count(rule.bonus) ? domain.decision.bonuses.at(rule.bonus) : 0.0;
    kb.solve(rule.premises, rule.unless, Bindings{}, [&](const Bindings& b) {
      Term g = substitute(rule.goal, b);
      if (!g.is_ground() || !decomposable(domain, kb, g)) return true;
      auto it =
          std::find_if(out.begin(), out.end(), [&](const GoalAction& x) { return x.action == g; });
      if (it != out.end()) {
        if (bonus > it->bonus) {
          it->bonus = bonus;
          it->rule = rule.name;
        }
        return true;
      }
      out.push_back(GoalAction{g, object_of(domain, g), bonus, rule.name});
      return true;
    });
  }
  return out;
}

void weigh_candidates(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                      std::vector<GoalAction>& candidates) {
  if (domain.decision.weighing != DecisionSpec::Weighing::kBonusLessCost) return;
  for (auto& c : candidates) {
    const double cost = admissible_cost(domain, facts, robot_at, {c});
    c.expected_cost = cost;
    c.value = std::isinf(cost) ? -std::numeric_limits<double>::infinity()
                               : c.bonus - domain.decision.cost_weight * cost;
  }
}

namespace {
// A node of the decision tree: goal action `g` (or "none") for the object `object`, under
// `parent`, with the score of the path so far plus its bonus.
TreeNode decision_node(std::int32_t parent, const GoalAction* g, const std::string& object,
                       double score) {
  TreeNode n;
  n.parent = parent;
  n.label = g ? g->action.str() : "none";
  if (!g) n.note = "nothing for " + object;
  n.score = score + (g ? g->worth() : 0.0);
  if (g) n.values["bonus"] = g->bonus;
  if (g && g->expected_cost) n.values["expected cost"] = *g->expected_cost;
  return n;
}
class DecisionTreeSearch {
 public:
  DecisionTreeSearch(std::vector<std::vector<const GoalAction*>> levels,
                     std::vector<std::string> names, bool prune, DecisionResult& out)
      : levels_(std::move(levels)), names_(std::move(names)), prune_(prune), out_(out) {
    best_rest_.assign(levels_.size() + 1, 0.0);
    for (std::size_t i = levels_.size(); i-- > 0;) {
      double m = 0.0;
      for (const auto* g : levels_[i]) m = std::max(m, g->worth());
      best_rest_[i] = best_rest_[i + 1] + m;
    }
  }

  void run() {
    expand(-1, 0, 0.0);
    if (best_node_ >= 0) out_.tree.chosen = out_.tree.path_to(best_node_);
    out_.score = best_score_ == -std::numeric_limits<double>::infinity() ? 0.0 : best_score_;
    out_.chosen.clear();
    for (const auto* g : best_path_) out_.chosen.push_back(*g);
  }

 private:
  void expand(std::int32_t parent, std::size_t level, double score) {
    ++out_.stats.expanded;
    if (level == levels_.size()) {
      if (parent >= 0) {
        out_.tree.nodes[static_cast<std::size_t>(parent)].complete = true;
      }
      if (score > best_score_ + 1e-9) {
        best_score_ = score;
        best_node_ = parent;
        best_path_ = path_;
      }
      return;
    }
    if (prune_ && score + best_rest_[level] <= best_score_ + 1e-9) return;
    auto child = [&](const GoalAction* g) {
      ++out_.stats.generated;
      const std::int32_t id = out_.tree.add(decision_node(parent, g, names_[level], score));
      if (g) path_.push_back(g);
      expand(id, level + 1, score + (g ? g->worth() : 0.0));
      if (g) path_.pop_back();
    };
    for (const auto* g : levels_[level]) child(g);
    child(nullptr);
  }

  std::vector<std::vector<const GoalAction*>> levels_;
  std::vector<std::string> names_;
  bool prune_;
  DecisionResult& out_;
  std::vector<double> best_rest_;
  std::vector<const GoalAction*> path_, best_path_;
  double best_score_ = -std::numeric_limits<double>::infinity();
  std::int32_t best_node_ = -1;
};
}  // namespace

namespace {
// The decision without the tree: a path's worth is a sum over levels, one term per level, so
// the best path takes the best option at every level on its own, and the first in tree order
// among a level's equals (candidates in rule order, "none" last) gives the tree's tie-break.
// Linear in the candidates. The tree kept for display is the chosen path with each level's
// alternatives beside it.
void decide_separable(const std::vector<std::vector<const GoalAction*>>& levels,
                      const std::vector<std::string>& names, DecisionResult& out) {
  std::int32_t parent = -1;
  double score = 0.0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    ++out.stats.expanded;
    const GoalAction* best = nullptr;  // none
    double best_bonus = 0.0;
    bool have = false;
    for (const auto* g : levels[l])
      if (!have || g->worth() > best_bonus) {
        best = g;
        best_bonus = g->worth();
        have = true;
      }
    if (have && best_bonus < 0.0) best = nullptr;  // "none" (worth 0) beats a negative bonus
    std::int32_t chosen = -1;
    auto child = [&](const GoalAction* g) {
      TreeNode n = decision_node(parent, g, names[l], score);
      n.complete = l + 1 == levels.size();
      ++out.stats.generated;
      const std::int32_t id = out.tree.add(std::move(n));
      if (g == best) chosen = id;
    };
    for (const auto* g : levels[l]) child(g);
    child(nullptr);
    if (best) {
      out.chosen.push_back(*best);
      score += best->worth();
    }
    out.tree.chosen.push_back(chosen);
    parent = chosen;
  }
  out.score = score;
  out.stats.peak_nodes = out.tree.nodes.size();
}
}  // namespace

DecisionResult decide(const Domain& domain, const WorldState& state, const DiagnosisResult& dx,
                      const DecisionOptions& options) {
  DecisionOptions o = options;
  o.robot_at = state.robot_at;
  return decide(domain, decision_facts(domain, state, dx), dx, o);
}

DecisionResult decide(const Domain& domain, const FactBase& facts, const DiagnosisResult& dx,
                      const DecisionOptions& options) {
  const auto t0 = Clock::now();
  DecisionResult out;
  out.candidates = candidate_goal_actions(domain, facts);
  weigh_candidates(domain, facts, options.robot_at, out.candidates);
  std::vector<std::vector<const GoalAction*>> levels;
  std::vector<std::string> names;
  if (domain.decision.one_action_per_object) {
    out.objects = level_order(out.candidates, dx);
    for (const auto& o : out.objects) {
      levels.emplace_back();
      names.push_back(o);
      for (const auto& c : out.candidates)
        if (c.object == o) levels.back().push_back(&c);
    }
  } else {
    for (const auto& c : out.candidates) {
      levels.push_back({&c});
      names.push_back(c.action.str());
      out.objects.push_back(c.object);
    }
  }
  double paths = 1.0;
  for (const auto& l : levels) paths *= static_cast<double>(l.size() + 1);
  if (paths > static_cast<double>(options.full_tree_limit)) {
    decide_separable(levels, names, out);
  } else {
    DecisionTreeSearch search(std::move(levels), std::move(names), false, out);
    search.run();
    out.stats.peak_nodes = out.tree.nodes.size();
  }
  out.stats.memory_bytes = out.tree.nodes.capacity() * sizeof(TreeNode);
  out.stats.microseconds = micros_since(t0);
  return out;
}

DecisionResult decide_exhaustive(const Domain& domain, const WorldState& state,
                                 const DiagnosisResult& dx, const DecisionOptions& options) {
  const auto t0 = Clock::now();
  DecisionResult out;
  const FactBase facts = decision_facts(domain, state, dx);
  out.candidates = candidate_goal_actions(domain, facts);
  weigh_candidates(domain, facts, state.robot_at, out.candidates);
  const std::size_t n = out.candidates.size();
  if (n >= 63) {  // 2^n does not fit; the baseline gives up honestly
    out.stats.exhausted = false;
    return out;
  }
  StopCheck stop(options.stop, 4096);
  double best = -1.0;
  std::uint64_t best_mask = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    if (stop.stopped()) {
      out.stats.exhausted = false;
      break;
    }
    ++out.stats.expanded;
    double s = 0.0;
    bool ok = true;
    for (std::size_t i = 0; i < n && ok; ++i) {
      if (!(mask >> i & 1U)) continue;
      s += out.candidates[i].worth();
      if (!domain.decision.one_action_per_object) continue;
      for (std::size_t j = i + 1; j < n; ++j)
        if ((mask >> j & 1U) && out.candidates[j].object == out.candidates[i].object) ok = false;
    }
    if (ok && s > best + 1e-9) {
      best = s;
      best_mask = mask;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (best_mask >> i & 1U) out.chosen.push_back(out.candidates[i]);
  out.score = std::max(best, 0.0);
  out.stats.peak_nodes = 1;  // one subset at a time
  out.stats.microseconds = micros_since(t0);
  return out;
}

}  // namespace situate
