#include "inference/planning/grounder.hpp"

#include <algorithm>

namespace situate::planning {

Bindings bind_params(const std::vector<std::string>& params, const Term& t) {
  Bindings b;
  for (std::size_t i = 0; i < params.size() && i < t.args.size(); ++i) b.bind(params[i], t.args[i]);
  return b;
}

std::string label_of(const PrimitiveSchema& s, const Term& t) {
  const Bindings b = bind_params(s.params, t);
  Term l(s.name);
  for (const auto& p : s.label)
    if (const Term* v = b.find(p)) l.args.push_back(*v);
  return l.str();
}

FactId Grounder::fact_id(const Term& f) {
  auto [it, inserted] = ids_.try_emplace(f, FactId(t_.facts.size()));
  if (inserted) t_.facts.push_back(f);
  return it->second;
}

FactId Grounder::find_fact(const Term& f) const {
  auto it = ids_.find(f);
  return it == ids_.end() ? FactId::none() : it->second;
}

PlaceId Grounder::location_id(const std::string& l) const {
  for (const PlaceId p : t_.locations.ids())
    if (t_.locations[p] == l) return p;
  return PlaceId::none();
}

std::string Grounder::ground(const FactBase& initial, StopCheck* stop) {
  for (const auto& l : d_.locations) t_.locations.push_back(l.id);
  const std::size_t n = t_.locations.size();
  t_.travel.assign(n, IdVector<PlaceId, double>(n, 0.0));
  for (const PlaceId i : t_.locations.ids()) {
    if (stop && stop->stopped()) return {};
    for (const PlaceId j : t_.locations.ids())
      t_.travel[i][j] = d_.travel(t_.locations[i], t_.locations[j]);
  }

  // Relaxed reachability: bind each entry's preconditions over every fact that could hold.
  FactBase reach = initial;
  IdVector<EntryId, std::vector<Bindings>> bindings(t_.bag.size());
  for (bool changed = true; changed;) {
    changed = false;
    for (const EntryId e : t_.bag.ids()) {
      if (stop && stop->stopped()) return {};
      const BagEntry& be = t_.bag[e];
      const Bindings base = bind_params(be.schema->params, be.term);
      for (const auto& s : reach.all_solutions(be.schema->pre, {}, base)) {
        auto same = [&](const Bindings& x) { return x.items() == s.items(); };
        if (std::any_of(bindings[e].begin(), bindings[e].end(), same)) continue;
        bindings[e].push_back(s);
        changed = true;
        for (const auto& a : be.schema->add) {
          Term f = substitute(a, s);
          if (!f.is_ground())
            return "primitive " + be.term.str() + ": effect " + f.str() + " is not ground";
          if (!reach.contains(f)) reach.add(std::move(f));
        }
      }
    }
  }
  for (const auto& f : reach.facts()) fact_id(f);
  for (const auto& f : initial.facts()) t_.initial.push_back(fact_id(f));
  std::sort(t_.initial.begin(), t_.initial.end());

  t_.ops_of_entry.assign(t_.bag.size(), {});
  for (const EntryId e : t_.bag.ids()) {
    if (stop && stop->stopped()) return {};
    for (const auto& s : bindings[e]) {
      std::optional<GroundOp> op = make_op(e, s, reach);
      if (!op) continue;
      t_.ops_of_entry[e].push_back(t_.ops.push_back(std::move(*op)));
    }
    if (t_.ops_of_entry[e].empty())
      return "primitive " + t_.bag[e].term.str() +
             " can never be done: its preconditions cannot hold";
  }
  t_.carried.assign(t_.facts.size(), false);
  for (const FactId f : t_.facts.ids())
    t_.carried[f] = t_.facts[f].functor == d_.planning.carry_fact;
  return {};
}

void Grounder::expand_pattern(const Term& p, const Bindings& s, const FactBase& reach,
                              std::vector<FactId>& out) {
  const Term g = substitute(p, s);
  if (g.is_ground()) {
    if (auto it = ids_.find(g); it != ids_.end()) out.push_back(it->second);
    return;
  }
  for (const auto& f : reach.facts()) {
    Bindings b;
    if (match(g, f, b)) out.push_back(ids_.at(f));
  }
}

std::optional<GroundOp> Grounder::make_op(EntryId e, const Bindings& s, const FactBase& reach) {
  const BagEntry& be = t_.bag[e];
  const PrimitiveSchema& ps = *be.schema;
  GroundOp op;
  op.entry = e;
  for (const auto& p : ps.pre) op.pre.push_back(fact_id(substitute(p, s)));
  for (const auto& p : ps.pre_not) expand_pattern(p, s, reach, op.pre_not);
  for (const auto& p : ps.add) op.add.push_back(fact_id(substitute(p, s)));
  for (const auto& p : ps.del) expand_pattern(p, s, reach, op.del);
  auto location_of = [&](const std::string& var) {
    const Term* v = s.find(var);
    return v ? location_id(v->str()) : PlaceId::none();
  };
  if (ps.at) {
    op.at = location_of(*ps.at);
    if (!op.at.valid()) return std::nullopt;
  }
  if (ps.moves_robot_to) {
    op.move_to = location_of(*ps.moves_robot_to);
    if (!op.move_to.valid()) return std::nullopt;
  }
  if (ps.immediately_after) {
    const Term want = substitute(*ps.immediately_after, s);
    for (const EntryId i : t_.bag.ids()) {
      Bindings b;
      if (match(want, t_.bag[i].term, b)) op.after = i;
    }
    if (!op.after.valid()) return std::nullopt;
  }
  op.success = value_of(d_, ps.success, s);
  op.time = value_of(d_, ps.time, s);
  op.reward = value_of(d_, ps.reward, s);
  return op;
}

std::string ground_task(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                        const std::vector<GoalAction>& goals, Task& task, StopCheck* stop) {
  task.risk = domain.planning.risk_weight;
  task.tpd = domain.planning.time_per_distance;
  task.carry = domain.planning.carry_weight;
  FactBase initial = facts;
  for (const auto& arm : domain.robot.arms) {
    bool busy = false;
    for (const auto& f : facts.facts())
      if (f.functor == "holding" && !f.args.empty() && f.args.front().str() == arm) busy = true;
    if (!busy) initial.add(Term("free", {Term(arm)}));
  }

  // The bag B: every goal action decomposed, identical primitives once, in decision order.
  for (const auto& g : goals) {
    const GoalActionSchema* gs = domain.goal_action(g.action.functor);
    if (!gs) return "no decomposition for goal action " + g.action.str();
    Bindings b = bind_params(gs->params, g.action);
    if (!gs->where.empty()) {
      auto sols = initial.all_solutions(gs->where, {}, b);
      if (sols.empty())
        return "cannot decompose " + g.action.str() + ": nothing known satisfies its 'where'";
      b = sols.front();
    }
    for (const auto& step : gs->steps) {
      Term t = substitute(step, b);
      const PrimitiveSchema* ps = domain.primitive(t.functor);
      if (!ps || !t.is_ground())
        return "goal action " + g.action.str() + " has an unknown or unbound step " + t.str();
      const bool dup = std::any_of(task.bag.begin(), task.bag.end(),
                                   [&](const BagEntry& e) { return e.term == t; });
      if (dup) continue;
      task.bag.push_back(BagEntry{t, label_of(*ps, t), ps, ps->moves_robot_to.has_value()});
    }
  }

  Grounder grounder(domain, task);
  if (std::string err = grounder.ground(initial, stop); !err.empty()) return err;
  if (stop && stop->reason() != StopReason::kNone) return {};
  task.robot = grounder.location_id(robot_at);
  for (const auto& arm : domain.robot.arms)
    if (const FactId f = grounder.find_fact(Term("free", {Term(arm)})); f.valid())
      task.resources.push_back(f);
  return {};
}

}  // namespace situate::planning
