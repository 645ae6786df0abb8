#include "tests/bench/mip/domain_task.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace situate::mip {

using planning::EntryId;
using planning::FactId;
using planning::GroundOp;
using planning::OpId;
using planning::PlaceId;
using planning::Task;

namespace {

Error bad(std::string message) {
  return Error{"", "", std::move(message)};
}

void atoms_of(const Term& t, std::set<std::string>& out) {
  if (t.args.empty()) {
    if (!t.is_variable()) out.insert(t.functor);
    return;
  }
  for (const Term& a : t.args) atoms_of(a, out);
}

// One binding of a step's schema: its parameters from the bag's term, its other variables of
// `pre` from the constants.
struct Candidate {
  Bindings b;
  std::vector<Term> pre, add;
};

std::vector<Candidate> candidates(const PrimitiveSchema& ps, const Term& term,
                                  const std::vector<std::string>& constants) {
  Bindings base;
  for (std::size_t i = 0; i < ps.params.size() && i < term.args.size(); ++i)
    base.bind(ps.params[i], term.args[i]);
  std::vector<std::string> free;
  for (const Term& p : ps.pre)
    for (const std::string& v : variables_of(p))
      if (!base.find(v) && std::find(free.begin(), free.end(), v) == free.end()) free.push_back(v);
  std::vector<Candidate> out;
  std::vector<std::size_t> digit(free.size(), 0);
  if (!free.empty() && constants.empty()) return out;
  for (;;) {
    Candidate c;
    c.b = base;
    for (std::size_t i = 0; i < free.size(); ++i) c.b.bind(free[i], Term(constants[digit[i]]));
    for (const Term& p : ps.pre) c.pre.push_back(substitute(p, c.b));
    for (const Term& a : ps.add) c.add.push_back(substitute(a, c.b));
    out.push_back(std::move(c));
    std::size_t i = 0;
    while (i < free.size() && ++digit[i] == constants.size()) digit[i++] = 0;
    if (i == free.size()) break;
  }
  return out;
}

}  // namespace

double primitive_value(const Domain& domain, const ValueSpec& v, const Bindings& b) {
  if (v.attribute.empty()) return v.constant;
  const Term* named = b.find(v.of);
  const Item* item = named ? domain.item(named->str()) : nullptr;
  if (!item) return v.fallback;
  const auto it = item->attributes.find(v.attribute);
  return it == item->attributes.end() ? v.fallback : it->second;
}

Result<Task> domain_task(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                         const std::vector<GoalAction>& goals) {
  Task task;
  task.risk = domain.planning.risk_weight;
  task.tpd = domain.planning.time_per_distance;
  task.carry = domain.planning.carry_weight;
  std::set<Term> initial(facts.facts().begin(), facts.facts().end());
  for (const std::string& arm : domain.robot.arms) {
    const bool holds = std::any_of(initial.begin(), initial.end(), [&](const Term& f) {
      return f.functor == "holding" && !f.args.empty() && f.args[0] == Term(arm);
    });
    if (!holds) initial.insert(Term("free", {Term(arm)}));
  }
  FactBase known;
  for (const Term& f : initial) known.add(f);

  // The bag: the goal actions' steps in decision order, each term once.
  for (const GoalAction& g : goals) {
    const GoalActionSchema* gs = domain.goal_action(g.action.functor);
    if (!gs) return bad("goal action " + g.action.str() + " has no decomposition");
    Bindings b;
    for (std::size_t i = 0; i < gs->params.size() && i < g.action.args.size(); ++i)
      b.bind(gs->params[i], g.action.args[i]);
    if (!gs->where.empty()) {
      const auto sols = known.all_solutions(gs->where, {}, b);
      if (sols.empty()) return bad("goal action " + g.action.str() + ": its 'where' never holds");
      b = sols.front();
    }
    for (const Term& step : gs->steps) {
      const Term t = substitute(step, b);
      const PrimitiveSchema* ps = domain.primitive(t.functor);
      if (!ps || !t.is_ground()) return bad("goal action " + g.action.str() + ": step " + t.str());
      if (std::any_of(task.bag.begin(), task.bag.end(),
                      [&](const planning::BagEntry& e) { return e.term == t; }))
        continue;
      planning::BagEntry e;
      e.term = t;
      e.label = t.str();
      e.schema = ps;
      e.is_move = ps->moves_robot_to.has_value();
      task.bag.push_back(std::move(e));
    }
  }

  // The constants a free variable may take: every atom of the facts, the bag and the domain.
  std::set<std::string> atoms;
  for (const Term& f : initial) atoms_of(f, atoms);
  for (const auto& e : task.bag) atoms_of(e.term, atoms);
  for (const Location& l : domain.locations) atoms.insert(l.id);
  for (const Item& i : domain.items) atoms.insert(i.id);
  for (const std::string& a : domain.robot.arms) atoms.insert(a);
  const std::vector<std::string> constants(atoms.begin(), atoms.end());

  // The facts that can ever hold: the start and the adds of every binding whose preconditions
  // can, until nothing more is added.
  std::vector<std::vector<Candidate>> cand;
  for (const auto& e : task.bag) cand.push_back(candidates(*e.schema, e.term, constants));
  std::vector<std::vector<char>> enabled(cand.size());
  for (std::size_t e = 0; e < cand.size(); ++e) enabled[e].assign(cand[e].size(), 0);
  std::set<Term> can = initial;
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t e = 0; e < cand.size(); ++e)
      for (std::size_t k = 0; k < cand[e].size(); ++k) {
        if (enabled[e][k]) continue;
        const Candidate& c = cand[e][k];
        if (!std::all_of(c.pre.begin(), c.pre.end(), [&](const Term& p) { return can.count(p); }))
          continue;
        enabled[e][k] = 1;
        grew = true;
        for (const Term& a : c.add) {
          if (!a.is_ground())
            return bad("step " + task.bag[EntryId(e)].term.str() + ": effect " + a.str() +
                       " is not ground");
          can.insert(a);
        }
      }
  }
  std::map<Term, FactId> id;
  for (const Term& f : can) id.emplace(f, task.facts.push_back(f));
  for (const Term& f : initial) task.initial.push_back(id.at(f));
  std::sort(task.initial.begin(), task.initial.end());
  task.carried.assign(task.facts.size(), false);
  for (const FactId f : task.facts.ids())
    task.carried[f] = task.facts[f].functor == domain.planning.carry_fact;
  for (const std::string& arm : domain.robot.arms)
    if (const auto it = id.find(Term("free", {Term(arm)})); it != id.end())
      task.resources.push_back(it->second);

  for (const Location& l : domain.locations) task.locations.push_back(l.id);
  task.travel.assign(task.locations.size(), {});
  for (const PlaceId i : task.locations.ids())
    for (const PlaceId j : task.locations.ids())
      task.travel[i].push_back(domain.travel(task.locations[i], task.locations[j]));
  auto place = [&](const std::string& name) {
    for (const PlaceId p : task.locations.ids())
      if (task.locations[p] == name) return p;
    return PlaceId::none();
  };
  task.robot = place(robot_at);

  // Every fact that can hold and matches a pattern (a `_` or an unbound variable in it).
  auto matching = [&](const Term& pattern, std::vector<FactId>& out) {
    for (const auto& [f, i] : id) {
      Bindings b;
      if (match(pattern, f, b)) out.push_back(i);
    }
  };
  task.ops_of_entry.assign(task.bag.size(), {});
  for (const EntryId e : task.bag.ids()) {
    const PrimitiveSchema& ps = *task.bag[e].schema;
    for (std::size_t k = 0; k < cand[e.index()].size(); ++k) {
      if (!enabled[e.index()][k]) continue;
      const Candidate& c = cand[e.index()][k];
      GroundOp op;
      op.entry = e;
      for (const Term& p : c.pre) op.pre.push_back(id.at(p));
      for (const Term& a : c.add) op.add.push_back(id.at(a));
      for (const Term& p : ps.pre_not) matching(substitute(p, c.b), op.pre_not);
      for (const Term& d : ps.del) matching(substitute(d, c.b), op.del);
      auto location = [&](const std::string& var) {
        const Term* v = c.b.find(var);
        return v ? place(v->str()) : PlaceId::none();
      };
      if (ps.at && !(op.at = location(*ps.at)).valid()) continue;
      if (ps.moves_robot_to && !(op.move_to = location(*ps.moves_robot_to)).valid()) continue;
      if (ps.immediately_after) {
        const Term before = substitute(*ps.immediately_after, c.b);
        int found = 0;
        for (const EntryId i : task.bag.ids()) {
          Bindings b;
          if (match(before, task.bag[i].term, b)) {
            op.after = i;
            ++found;
          }
        }
        if (found > 1)
          return bad("step " + task.bag[e].term.str() + ": " + before.str() +
                     " names more than one step");
        if (found == 0) continue;
      }
      op.success = primitive_value(domain, ps.success, c.b);
      op.time = primitive_value(domain, ps.time, c.b);
      op.reward = primitive_value(domain, ps.reward, c.b);
      task.ops_of_entry[e].push_back(task.ops.push_back(std::move(op)));
    }
    if (task.ops_of_entry[e].empty())
      return bad("step " + task.bag[e].term.str() + " can never be done");
  }
  return task;
}

std::string simulate(const Task& task, const std::vector<OpId>& ops, double& cost) {
  std::vector<char> holds(task.facts.size(), 0), used(task.bag.size(), 0);
  for (const FactId f : task.initial) holds[f.index()] = 1;
  PlaceId robot = task.robot;
  EntryId last;
  cost = 0.0;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const GroundOp& op = task.ops[ops[i]];
    const planning::BagEntry& entry = task.bag[op.entry];
    const std::string step = "step " + std::to_string(i + 1) + " (" + entry.term.str() + ")";
    if (used[op.entry.index()] && !entry.schema->repeatable) return step + " is done again";
    if (op.at.valid() && op.at != robot) return step + " is not where the robot is";
    if (op.after.valid() && last != op.after) return step + " does not follow its step";
    if (last.valid()) {
      const auto& blocked = entry.schema->not_after;
      if (std::find(blocked.begin(), blocked.end(), task.bag[last].schema->name) != blocked.end())
        return step + " may not follow " + task.bag[last].term.str();
    }
    for (const FactId f : op.pre)
      if (!holds[f.index()]) return step + " needs " + task.facts[f].str();
    for (const FactId f : op.pre_not)
      if (holds[f.index()]) return step + " needs not " + task.facts[f].str();
    double time = op.time;
    if (op.move_to.valid() && robot.valid()) time += task.travel[robot][op.move_to] * task.tpd;
    int carried = 0;
    for (const FactId f : task.facts.ids())
      if (holds[f.index()] && task.carried[f]) ++carried;
    cost += time + task.risk * -std::log(std::max(op.success, 1e-12)) + task.carry * carried * time;
    for (const FactId f : op.del) holds[f.index()] = 0;
    for (const FactId f : op.add) holds[f.index()] = 1;
    if (op.move_to.valid()) robot = op.move_to;
    used[op.entry.index()] = 1;
    last = op.entry;
  }
  for (const EntryId e : task.bag.ids())
    if (!used[e.index()]) return "the plan leaves " + task.bag[e].term.str() + " undone";
  return {};
}

}  // namespace situate::mip
