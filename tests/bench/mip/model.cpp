#include "tests/bench/mip/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace situate::mip {

using planning::Cost;
using planning::EntryId;
using planning::FactId;
using planning::GroundOp;
using planning::OpId;
using planning::PlaceId;
using planning::State;
using planning::StateSpace;
using planning::Task;

// ---- Model ------------------------------------------------------------------------------

int Model::add_var(std::string name, double lb, double ub, bool integer, double cost) {
  vars_.push_back(Var{std::move(name), lb, ub, integer});
  cost_.push_back(cost);
  return static_cast<int>(vars_.size()) - 1;
}

void Model::add_row(std::string name, std::vector<std::pair<int, double>> terms, Sense sense,
                    double rhs) {
  std::sort(terms.begin(), terms.end());
  std::vector<std::pair<int, double>> merged;
  for (const auto& [v, a] : terms) {
    if (v < 0) continue;  // a variable fixed at 0 by construction
    if (!merged.empty() && merged.back().first == v)
      merged.back().second += a;
    else
      merged.emplace_back(v, a);
  }
  merged.erase(
      std::remove_if(merged.begin(), merged.end(), [](const auto& t) { return t.second == 0.0; }),
      merged.end());
  if (merged.empty()) {
    const bool holds = sense == Sense::kLe   ? 0.0 <= rhs + 1e-12
                       : sense == Sense::kGe ? 0.0 >= rhs - 1e-12
                                             : std::abs(rhs) <= 1e-12;
    if (!holds && infeasible_.empty()) infeasible_ = name;
    return;
  }
  rows_.push_back(Row{std::move(name), std::move(merged), sense, rhs});
}

std::size_t Model::binaries() const {
  return static_cast<std::size_t>(std::count_if(vars_.begin(), vars_.end(), [](const Var& v) {
    return v.integer && v.lb == 0.0 && v.ub == 1.0;
  }));
}

int Model::find(const std::string& name) const {
  for (std::size_t i = 0; i < vars_.size(); ++i)
    if (vars_[i].name == name) return static_cast<int>(i);
  return -1;
}

double Model::objective_value(const std::vector<double>& values) const {
  double z = 0.0;
  for (std::size_t i = 0; i < vars_.size(); ++i) z += cost_[i] * values[i];
  return z;
}

std::vector<std::string> Model::violations(const std::vector<double>& values, double tol,
                                           std::size_t limit) const {
  std::vector<std::string> out;
  auto note = [&](std::string s) {
    if (out.size() < limit) out.push_back(std::move(s));
  };
  for (std::size_t i = 0; i < vars_.size(); ++i) {
    const Var& v = vars_[i];
    const double x = values[i];
    if (x < v.lb - tol || x > v.ub + tol)
      note("bound of " + v.name + ": " + std::to_string(x) + " outside [" + std::to_string(v.lb) +
           ", " + std::to_string(v.ub) + "]");
    if (v.integer && std::abs(x - std::round(x)) > tol)
      note(v.name + " = " + std::to_string(x) + " is not whole");
  }
  for (const Row& r : rows_) {
    double lhs = 0.0;
    for (const auto& [v, a] : r.terms) lhs += a * values[static_cast<std::size_t>(v)];
    const bool ok = r.sense == Sense::kLe   ? lhs <= r.rhs + tol
                    : r.sense == Sense::kGe ? lhs >= r.rhs - tol
                                            : std::abs(lhs - r.rhs) <= tol;
    if (!ok)
      note("row " + r.name + ": " + std::to_string(lhs) + " against " + std::to_string(r.rhs));
  }
  if (!infeasible_.empty()) note("row " + infeasible_ + " cannot hold");
  return out;
}

namespace {

std::string number(double a) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", a);
  return buf;
}

// Terms as "+ 2 x1 - x2", broken into lines of a few terms (some LP readers limit a line).
void write_terms(std::ostream& out, const std::vector<std::pair<int, double>>& terms,
                 const std::vector<Var>& vars) {
  int on_line = 0;
  for (const auto& [v, a] : terms) {
    if (on_line == 8) {
      out << "\n   ";
      on_line = 0;
    }
    out << (a < 0 ? " - " : " + ");
    const double m = std::abs(a);
    if (m != 1.0) out << number(m) << ' ';
    out << vars[static_cast<std::size_t>(v)].name;
    ++on_line;
  }
}

}  // namespace

void Model::write_lp(std::ostream& out, const std::vector<std::string>& comment) const {
  for (const auto& c : comment) out << "\\ " << c << '\n';
  out << "Minimize\n obj:";
  std::vector<std::pair<int, double>> obj;
  for (std::size_t i = 0; i < vars_.size(); ++i)
    if (cost_[i] != 0.0) obj.emplace_back(static_cast<int>(i), cost_[i]);
  if (obj.empty()) obj.emplace_back(0, 0.0);
  write_terms(out, obj, vars_);
  out << "\nSubject To\n";
  for (const Row& r : rows_) {
    out << ' ' << r.name << ':';
    write_terms(out, r.terms, vars_);
    out << (r.sense == Sense::kLe   ? " <= "
            : r.sense == Sense::kGe ? " >= "
                                    : " = ")
        << number(r.rhs) << '\n';
  }
  out << "Bounds\n";
  for (const Var& v : vars_) {
    if (v.integer && v.lb == 0.0 && v.ub == 1.0) continue;  // in Binaries
    if (v.lb == v.ub)
      out << ' ' << v.name << " = " << number(v.lb) << '\n';
    else
      out << ' ' << number(v.lb) << " <= " << v.name << " <= " << number(v.ub) << '\n';
  }
  out << "Binaries\n";
  int on_line = 0;
  for (const Var& v : vars_) {
    if (!(v.integer && v.lb == 0.0 && v.ub == 1.0)) continue;
    out << ' ' << v.name;
    if (++on_line == 10) {
      out << '\n';
      on_line = 0;
    }
  }
  if (on_line) out << '\n';
  bool general = false;
  for (const Var& v : vars_)
    if (v.integer && !(v.lb == 0.0 && v.ub == 1.0)) {
      if (!general) out << "Generals\n";
      general = true;
      out << ' ' << v.name << '\n';
    }
  out << "End\n";
}

// ---- the task's model -------------------------------------------------------------------

namespace {

// The risk part of a step's cost, as StateSpace::cost computes it.
double risk_cost(const Task& task, const GroundOp& op) {
  return task.risk * -std::log(std::max(op.success, 1e-12));
}

// Whether not_after forbids entry e right after entry prev (StateSpace's table, from the same
// schemas).
bool blocked(const Task& task, EntryId e, EntryId prev) {
  const auto& names = task.bag[e].schema->not_after;
  return std::find(names.begin(), names.end(), task.bag[prev].schema->name) != names.end();
}

double travel_time(const Task& task, PlaceId from, PlaceId to) {
  return from.valid() && to.valid() ? task.travel[from][to] * task.tpd : 0.0;
}

// The entries that must come before each operator in every plan, for the steps it can take:
// its `after` entry; for a precondition that does not hold at the start and that the operators
// of one entry alone add, that entry; for an `at` place other than the start that one move
// entry alone goes to, that move; and, transitively, what must come before each of those (for
// every operator of the entry, so for each of its uses). Each such entry takes a step of its
// own first, so an operator with k of them is step k + 1 at the earliest; a non-repeatable
// entry that k entries need must leave k steps after it.
struct Precedence {
  std::vector<int> earliest;   // [op]: the first step it can be
  std::vector<int> followers;  // [entry]: entries that need it before them (non-repeatable), else 0
};

Precedence precedence(const Task& task) {
  const std::size_t nb = task.bag.size();
  std::vector<char> initially(task.facts.size(), 0);
  for (const FactId f : task.initial) initially[f.index()] = 1;
  std::vector<std::vector<EntryId>> producers(task.facts.size());
  for (const GroundOp& op : task.ops)
    for (const FactId f : op.add) {
      auto& p = producers[f.index()];
      if (std::find(p.begin(), p.end(), op.entry) == p.end()) p.push_back(op.entry);
    }
  std::vector<std::vector<char>> direct(task.ops.size(), std::vector<char>(nb, 0));
  for (const OpId o : task.ops.ids()) {
    const GroundOp& op = task.ops[o];
    auto& d = direct[o.index()];
    if (op.after.valid()) d[op.after.index()] = 1;
    for (const FactId f : op.pre)
      if (!initially[f.index()] && producers[f.index()].size() == 1)
        d[producers[f.index()][0].index()] = 1;
    if (op.at.valid() && op.at != task.robot) {
      std::vector<EntryId> to;
      for (const GroundOp& m : task.ops)
        if (m.move_to == op.at && std::find(to.begin(), to.end(), m.entry) == to.end())
          to.push_back(m.entry);
      if (to.size() == 1) d[to[0].index()] = 1;
    }
    d[op.entry.index()] = 0;
  }
  std::vector<std::vector<char>> closed(nb, std::vector<char>(nb, 1));
  for (const EntryId e : task.bag.ids())
    for (const OpId o : task.ops_of_entry[e])
      for (std::size_t j = 0; j < nb; ++j)
        closed[e.index()][j] = static_cast<char>(closed[e.index()][j] && direct[o.index()][j]);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t e = 0; e < nb; ++e)
      for (std::size_t j = 0; j < nb; ++j)
        if (closed[e][j])
          for (std::size_t k = 0; k < nb; ++k)
            if (closed[j][k] && !closed[e][k] && k != e) {
              closed[e][k] = 1;
              changed = true;
            }
  }
  // A cycle among non-repeatable entries means no plan at all: then nothing is pruned (the
  // model finds no solution on its own).
  bool cycle = false;
  for (std::size_t e = 0; e < nb; ++e)
    for (std::size_t j = 0; j < nb; ++j)
      if (closed[e][j] && closed[j][e] && !task.bag[EntryId(e)].schema->repeatable &&
          !task.bag[EntryId(j)].schema->repeatable)
        cycle = true;
  Precedence p;
  p.earliest.assign(task.ops.size(), 1);
  p.followers.assign(nb, 0);
  if (cycle) return p;
  for (const OpId o : task.ops.ids()) {
    std::vector<char> before = direct[o.index()];
    for (std::size_t j = 0; j < nb; ++j)
      if (direct[o.index()][j])
        for (std::size_t k = 0; k < nb; ++k)
          before[k] = static_cast<char>(before[k] || closed[j][k]);
    before[task.ops[o].entry.index()] = 0;
    p.earliest[o.index()] = 1 + static_cast<int>(std::count(before.begin(), before.end(), 1));
  }
  for (std::size_t e = 0; e < nb; ++e) {
    if (task.bag[EntryId(e)].schema->repeatable) continue;
    for (std::size_t f = 0; f < nb; ++f)
      if (f != e && closed[f][e]) ++p.followers[e];
  }
  return p;
}

Term swapped(const Term& t, const std::string& a, const std::string& b) {
  if (t.args.empty()) {
    if (t.functor == a) return Term(b);
    if (t.functor == b) return Term(a);
    return t;
  }
  Term out(t.functor);
  for (const Term& x : t.args) out.args.push_back(swapped(x, a, b));
  return out;
}

template <class V>
std::vector<V> sorted(std::vector<V> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

Symmetry find_symmetry(const Task& task) {
  Symmetry sym;
  std::vector<std::string> arms;
  for (const FactId f : task.resources)
    if (task.facts[f].args.size() == 1 && task.facts[f].args[0].args.empty())
      arms.push_back(task.facts[f].args[0].functor);
  if (arms.size() < 2) return sym;
  const std::string a = arms[0], b = arms[1];
  std::map<Term, FactId> id;
  for (const FactId f : task.facts.ids()) id.emplace(task.facts[f], f);
  sym.fact.resize(task.facts.size());
  for (const FactId f : task.facts.ids()) {
    const auto it = id.find(swapped(task.facts[f], a, b));
    if (it == id.end() || task.carried[it->second] != task.carried[f]) return sym;
    sym.fact[f.index()] = it->second;
  }
  auto image = [&](const std::vector<FactId>& fs) {
    std::vector<FactId> out;
    out.reserve(fs.size());
    for (const FactId f : fs) out.push_back(sym.fact[f.index()]);
    return sorted(std::move(out));
  };
  if (image(task.initial) != sorted(task.initial)) return sym;
  sym.op.resize(task.ops.size());
  for (const OpId o : task.ops.ids()) {
    const GroundOp& op = task.ops[o];
    const auto pre = image(op.pre), pre_not = image(op.pre_not), add = image(op.add),
               del = image(op.del);
    bool mapped = false;
    for (const OpId q : task.ops_of_entry[op.entry]) {
      const GroundOp& g = task.ops[q];
      if (g.at == op.at && g.move_to == op.move_to && g.after == op.after &&
          g.success == op.success && g.time == op.time && sorted(g.pre) == pre &&
          sorted(g.pre_not) == pre_not && sorted(g.add) == add && sorted(g.del) == del) {
        sym.op[o.index()] = q;
        mapped = true;
        break;
      }
    }
    if (!mapped) return sym;
  }
  sym.a = a;
  sym.b = b;
  sym.found = true;
  return sym;
}

namespace {

// The facts the model keeps: those some operator tests, and the carried ones when carrying
// costs. Nothing else tells two states apart for what may follow or what it costs.
std::vector<FactId> modelled_facts(const Task& task) {
  std::vector<FactId> out;
  for (const GroundOp& op : task.ops) {
    out.insert(out.end(), op.pre.begin(), op.pre.end());
    out.insert(out.end(), op.pre_not.begin(), op.pre_not.end());
  }
  if (task.carry > 0.0)
    for (const FactId f : task.facts.ids())
      if (task.carried[f]) out.push_back(f);
  return sorted(std::move(out));
}

// Whether s is its own mirror image on the modelled facts.
bool symmetric(const Symmetry& sym, const std::vector<FactId>& facts, const State& s) {
  for (const FactId f : facts)
    if (StateSpace::holds(s, f) != StateSpace::holds(s, sym.fact[f.index()])) return false;
  return true;
}

// The larger operator of a mirror pair: the one the model leaves out after a symmetric state.
bool larger(const Symmetry& sym, OpId o) {
  return sym.op[o.index()] < o;
}

}  // namespace

std::vector<OpId> canonical(const StateSpace& space, const Symmetry& sym, std::vector<OpId> ops) {
  if (!sym.found) return ops;
  const std::vector<FactId> facts = modelled_facts(space.task());
  State s = space.initial();
  for (std::size_t i = 0; i < ops.size(); ++i) {
    if (symmetric(sym, facts, s) && larger(sym, ops[i]))
      for (std::size_t j = i; j < ops.size(); ++j) ops[j] = sym.op[ops[j].index()];
    s = space.apply(s, space.task().ops[ops[i]]);
  }
  return ops;
}

PlanModel build_model(const Task& task, const StateSpace& space, int steps, bool symmetry) {
  PlanModel pm;
  if (symmetry) pm.symmetry = find_symmetry(task);
  const bool start_symmetric =
      pm.symmetry.found && symmetric(pm.symmetry, modelled_facts(task), space.initial());
  pm.steps = steps;
  Model& m = pm.model;
  const int T = steps;
  const std::size_t nops = task.ops.size();
  const bool carry = task.carry > 0.0;

  // Places: the start (none when the robot's place is not known) and every move's destination.
  auto place_index = [&](PlaceId p) {
    for (std::size_t i = 0; i < pm.places.size(); ++i)
      if (pm.places[i] == p) return static_cast<int>(i);
    return -1;
  };
  pm.places.push_back(task.robot);
  for (const OpId o : task.ops.ids()) {
    const GroundOp& op = task.ops[o];
    if (op.move_to.valid()) {
      pm.moves.push_back(o);
      if (place_index(op.move_to) < 0) pm.places.push_back(op.move_to);
    }
  }
  // Facts: those some operator tests, and the carried ones when carrying costs.
  std::vector<int> fact_index(task.facts.size(), -1);
  pm.facts = modelled_facts(task);
  for (std::size_t i = 0; i < pm.facts.size(); ++i)
    fact_index[pm.facts[i].index()] = static_cast<int>(i);
  if (carry)
    for (std::size_t i = 0; i < pm.facts.size(); ++i)
      if (task.carried[pm.facts[i]]) pm.carried.push_back(static_cast<int>(i));

  // The longest a step can take: an operator's own time and, for a move, the longest travel to
  // its destination from a modelled place.
  for (const GroundOp& op : task.ops) {
    double longest = 0.0;
    if (op.move_to.valid())
      for (const PlaceId from : pm.places)
        longest = std::max(longest, travel_time(task, from, op.move_to));
    pm.tau_max = std::max(pm.tau_max, op.time + longest);
  }

  // x: an operator can be step t unless the entries that must come before it or after it
  // leave no room (precedence above), or it needs the robot at a place it can never be.
  const Precedence prec = precedence(task);
  pm.x.assign(nops, std::vector<int>(static_cast<std::size_t>(T), -1));
  for (const OpId o : task.ops.ids()) {
    const GroundOp& op = task.ops[o];
    if (op.at.valid() && place_index(op.at) < 0) continue;
    const int first = std::max(op.after.valid() ? 2 : 1, prec.earliest[o.index()]);
    const int last = T - prec.followers[op.entry.index()];
    for (int t = first; t <= last; ++t) {
      if (t == 1 && start_symmetric && larger(pm.symmetry, o)) continue;
      pm.x[o.index()][static_cast<std::size_t>(t - 1)] =
          m.add_var("x" + std::to_string(o.index()) + "_" + std::to_string(t), 0, 1, true,
                    op.time + risk_cost(task, op));
    }
  }
  // Every entry is used at least once: no plan is shorter than the bag.
  for (int t = 1; t <= T; ++t)
    pm.noop.push_back(m.add_var("n" + std::to_string(t), 0,
                                t <= static_cast<int>(task.bag.size()) ? 0.0 : 1.0, true));
  std::vector<char> initially(task.facts.size(), 0);
  for (const FactId f : task.initial) initially[f.index()] = 1;
  pm.f.assign(pm.facts.size(), {});
  for (std::size_t i = 0; i < pm.facts.size(); ++i)
    for (int t = 0; t <= T; ++t) {
      const double v0 = initially[pm.facts[i].index()] ? 1.0 : 0.0;
      pm.f[i].push_back(
          m.add_var("f" + std::to_string(pm.facts[i].index()) + "_" + std::to_string(t),
                    t == 0 ? v0 : 0.0, t == 0 ? v0 : 1.0, false));
    }
  pm.r.assign(pm.places.size(), {});
  for (std::size_t i = 0; i < pm.places.size(); ++i)
    for (int t = 0; t <= T; ++t) {
      const double v0 = i == 0 ? 1.0 : 0.0;
      pm.r[i].push_back(m.add_var("r" + std::to_string(i) + "_" + std::to_string(t),
                                  t == 0 ? v0 : 0.0, t == 0 ? v0 : 1.0, false));
    }
  pm.w.assign(pm.moves.size(), {});
  for (std::size_t k = 0; k < pm.moves.size(); ++k) {
    const GroundOp& op = task.ops[pm.moves[k]];
    pm.w[k].assign(pm.places.size(), std::vector<int>(static_cast<std::size_t>(T), -1));
    for (std::size_t i = 0; i < pm.places.size(); ++i)
      for (int t = 1; t <= T; ++t) {
        if (pm.x[pm.moves[k].index()][static_cast<std::size_t>(t - 1)] < 0) continue;
        pm.w[k][i][static_cast<std::size_t>(t - 1)] =
            m.add_var("w" + std::to_string(pm.moves[k].index()) + "_" + std::to_string(i) + "_" +
                          std::to_string(t),
                      0, 1, false, travel_time(task, pm.places[i], op.move_to));
      }
  }
  if (carry) {
    for (int t = 1; t <= T; ++t)
      pm.tau.push_back(m.add_var("tau" + std::to_string(t), 0, pm.tau_max, false));
    pm.carry.assign(pm.facts.size(), {});
    for (const int i : pm.carried)
      for (int t = 1; t <= T; ++t)
        pm.carry[static_cast<std::size_t>(i)].push_back(
            m.add_var("c" + std::to_string(pm.facts[static_cast<std::size_t>(i)].index()) + "_" +
                          std::to_string(t),
                      0, pm.tau_max, false, task.carry));
  }

  auto X = [&](OpId o, int t) { return pm.x[o.index()][static_cast<std::size_t>(t - 1)]; };
  auto F = [&](std::size_t i, int t) { return pm.f[i][static_cast<std::size_t>(t)]; };
  auto R = [&](std::size_t i, int t) { return pm.r[i][static_cast<std::size_t>(t)]; };
  auto ts = [](int t) { return "_" + std::to_string(t); };
  using Terms = std::vector<std::pair<int, double>>;
  // The entry done at step t: the sum of its operators' x.
  auto entry_terms = [&](EntryId e, int t, double a, Terms& out) {
    for (const OpId o : task.ops_of_entry[e]) out.emplace_back(X(o, t), a);
  };

  for (int t = 1; t <= T; ++t) {
    // One operator or a no-op per step; no-ops only at the end.
    Terms one{{pm.noop[static_cast<std::size_t>(t - 1)], 1.0}};
    for (const OpId o : task.ops.ids()) one.emplace_back(X(o, t), 1.0);
    m.add_row("step" + ts(t), std::move(one), Sense::kEq, 1.0);
    if (t < T)
      m.add_row("end" + ts(t),
                {{pm.noop[static_cast<std::size_t>(t - 1)], 1.0},
                 {pm.noop[static_cast<std::size_t>(t)], -1.0}},
                Sense::kLe, 0.0);
  }
  // The bag: a non-repeatable entry exactly once, a repeatable one at least once.
  for (const EntryId e : task.bag.ids()) {
    Terms used;
    for (int t = 1; t <= T; ++t) entry_terms(e, t, 1.0, used);
    m.add_row("entry" + std::to_string(e.index()), std::move(used),
              task.bag[e].schema->repeatable ? Sense::kGe : Sense::kEq, 1.0);
  }
  // Preconditions on the state before the step (one operator per step, so the sums are <= 1).
  // Each operator's effect on each modelled fact, as StateSpace::apply has it (deletes cleared,
  // then adds set: an add wins): an add of a fact it needs false sets it from 0 (exact), any
  // other add sets it to 1 (unless it needs it true: no change); a delete of a fact it needs
  // true clears it from 1 (exact), any other delete clears it (unless it needs it false).
  const std::size_t nf = pm.facts.size();
  std::vector<std::vector<OpId>> needs(nf), needs_not(nf), add_exact(nf), add_any(nf),
      del_exact(nf), del_any(nf);
  auto has = [](const std::vector<FactId>& v, FactId f) {
    return std::find(v.begin(), v.end(), f) != v.end();
  };
  for (const OpId o : task.ops.ids()) {
    const GroundOp& op = task.ops[o];
    for (const FactId f : sorted(op.pre))
      needs[static_cast<std::size_t>(fact_index[f.index()])].push_back(o);
    for (const FactId f : sorted(op.pre_not))
      needs_not[static_cast<std::size_t>(fact_index[f.index()])].push_back(o);
    for (const FactId f : sorted(op.add)) {
      if (fact_index[f.index()] < 0 || has(op.pre, f)) continue;
      const auto i = static_cast<std::size_t>(fact_index[f.index()]);
      (has(op.pre_not, f) ? add_exact : add_any)[i].push_back(o);
    }
    for (const FactId f : sorted(op.del)) {
      if (fact_index[f.index()] < 0 || has(op.add, f) || has(op.pre_not, f)) continue;
      const auto i = static_cast<std::size_t>(fact_index[f.index()]);
      (has(op.pre, f) ? del_exact : del_any)[i].push_back(o);
    }
  }
  for (std::size_t i = 0; i < nf; ++i) {
    const std::string p = std::to_string(pm.facts[i].index());
    for (int t = 1; t <= T; ++t) {
      if (!needs[i].empty()) {
        Terms row{{F(i, t - 1), -1.0}};
        for (const OpId o : needs[i]) row.emplace_back(X(o, t), 1.0);
        m.add_row("pre" + p + ts(t), std::move(row), Sense::kLe, 0.0);
      }
      if (!needs_not[i].empty()) {
        Terms row{{F(i, t - 1), 1.0}};
        for (const OpId o : needs_not[i]) row.emplace_back(X(o, t), 1.0);
        m.add_row("prenot" + p + ts(t), std::move(row), Sense::kLe, 1.0);
      }
      // f[t] - f[t-1] is +1 after an exact add, -1 after an exact delete, 0 without an effect,
      // and after any other add (delete) f[t] is 1 (0); one operator per step.
      auto terms = [&](const std::vector<OpId>& ops, double a, Terms& out) {
        for (const OpId o : ops) out.emplace_back(X(o, t), a);
      };
      Terms up{{F(i, t), 1.0}, {F(i, t - 1), -1.0}};
      terms(add_exact[i], -1.0, up);
      terms(add_any[i], -1.0, up);
      terms(del_exact[i], 1.0, up);
      m.add_row("up" + p + ts(t), std::move(up), Sense::kLe, 0.0);
      Terms down{{F(i, t), 1.0}, {F(i, t - 1), -1.0}};
      terms(add_exact[i], -1.0, down);
      terms(del_exact[i], 1.0, down);
      terms(del_any[i], 1.0, down);
      m.add_row("down" + p + ts(t), std::move(down), Sense::kGe, 0.0);
      if (!add_any[i].empty()) {
        Terms row{{F(i, t), 1.0}};
        terms(add_exact[i], -1.0, row);
        terms(add_any[i], -1.0, row);
        m.add_row("add" + p + ts(t), std::move(row), Sense::kGe, 0.0);
      }
      if (!del_any[i].empty()) {
        Terms row{{F(i, t), 1.0}};
        terms(del_exact[i], 1.0, row);
        terms(del_any[i], 1.0, row);
        m.add_row("del" + p + ts(t), std::move(row), Sense::kLe, 1.0);
      }
    }
  }
  // The robot's place as a flow over the steps: a move of step t takes the robot from where it
  // was (w, below) to the move's destination; without a move it stays.
  for (int t = 1; t <= T; ++t) {
    const auto ti = static_cast<std::size_t>(t - 1);
    for (std::size_t i = 0; i < pm.places.size(); ++i) {
      Terms flow{{R(i, t), 1.0}, {R(i, t - 1), -1.0}};
      Terms out{{R(i, t - 1), -1.0}};
      for (std::size_t k = 0; k < pm.moves.size(); ++k) {
        flow.emplace_back(pm.w[k][i][ti], 1.0);
        out.emplace_back(pm.w[k][i][ti], 1.0);
        if (task.ops[pm.moves[k]].move_to == pm.places[i])
          for (std::size_t j = 0; j < pm.places.size(); ++j)
            flow.emplace_back(pm.w[k][j][ti], -1.0);
      }
      m.add_row("flow" + std::to_string(i) + ts(t), std::move(flow), Sense::kEq, 0.0);
      m.add_row("out" + std::to_string(i) + ts(t), std::move(out), Sense::kLe, 0.0);
      // `at`: an operator that needs the robot at place i.
      Terms at{{R(i, t - 1), -1.0}};
      for (const OpId o : task.ops.ids())
        if (task.ops[o].at.valid() && task.ops[o].at == pm.places[i]) at.emplace_back(X(o, t), 1.0);
      if (at.size() > 1)
        m.add_row("at" + std::to_string(i) + ts(t), std::move(at), Sense::kLe, 0.0);
    }
  }
  // `after`: the operators that must come right after entry e only after it.
  for (const EntryId e : task.bag.ids())
    for (int t = 2; t <= T; ++t) {
      Terms row;
      for (const OpId o : task.ops.ids())
        if (task.ops[o].after == e) row.emplace_back(X(o, t), 1.0);
      if (row.empty()) continue;
      entry_terms(e, t - 1, -1.0, row);
      m.add_row("after" + std::to_string(e.index()) + ts(t), std::move(row), Sense::kLe, 0.0);
    }
  // not_after: after entry prev at step t-1, none of the entries it blocks at step t.
  for (const EntryId prev : task.bag.ids())
    for (int t = 2; t <= T; ++t) {
      Terms row;
      for (const EntryId e : task.bag.ids())
        if (blocked(task, e, prev)) entry_terms(e, t, 1.0, row);
      if (row.empty()) continue;
      entry_terms(prev, t - 1, 1.0, row);
      m.add_row("block" + std::to_string(prev.index()) + ts(t), std::move(row), Sense::kLe, 1.0);
    }
  // w = x[move, t] r[from, t-1], exactly: the move's x split over the places it can start from
  // (each part at most the robot's presence there: the `out` rows above).
  for (std::size_t k = 0; k < pm.moves.size(); ++k)
    for (int t = 1; t <= T; ++t) {
      const int xv = X(pm.moves[k], t);
      if (xv < 0) continue;
      Terms split{{xv, -1.0}};
      for (std::size_t i = 0; i < pm.places.size(); ++i)
        split.emplace_back(pm.w[k][i][static_cast<std::size_t>(t - 1)], 1.0);
      m.add_row("split" + std::to_string(pm.moves[k].index()) + ts(t), std::move(split), Sense::kEq,
                0.0);
    }
  // Arrivals: a place where some non-repeatable entry must be done (every operator of it there)
  // other than the start is reached from elsewhere at least once, and the start is left at
  // least once when there is such a place. (Implied for whole solutions; a fractional one could
  // otherwise stay put in parts at every place.)
  std::vector<char> needed(pm.places.size(), 0);
  for (const EntryId e : task.bag.ids()) {
    if (task.bag[e].schema->repeatable) continue;
    const PlaceId at = task.ops[task.ops_of_entry[e].front()].at;
    bool same = at.valid();
    for (const OpId o : task.ops_of_entry[e]) same = same && task.ops[o].at == at;
    if (same && place_index(at) > 0) needed[static_cast<std::size_t>(place_index(at))] = 1;
  }
  bool elsewhere = false;
  for (std::size_t i = 1; i < pm.places.size(); ++i) {
    if (!needed[i]) continue;
    elsewhere = true;
    Terms arrive;
    for (std::size_t k = 0; k < pm.moves.size(); ++k)
      if (task.ops[pm.moves[k]].move_to == pm.places[i])
        for (std::size_t j = 0; j < pm.places.size(); ++j)
          if (j != i)
            for (int t = 1; t <= T; ++t)
              arrive.emplace_back(pm.w[k][j][static_cast<std::size_t>(t - 1)], 1.0);
    m.add_row("reach" + std::to_string(i), std::move(arrive), Sense::kGe, 1.0);
  }
  if (elsewhere) {
    Terms leave;
    for (std::size_t k = 0; k < pm.moves.size(); ++k)
      if (task.ops[pm.moves[k]].move_to != pm.places[0])
        for (int t = 1; t <= T; ++t)
          leave.emplace_back(pm.w[k][0][static_cast<std::size_t>(t - 1)], 1.0);
    m.add_row("leave", std::move(leave), Sense::kGe, 1.0);
  }
  // Carrying: c[p,t] >= tau_t when p is held before step t (tau_t <= tau_max), where tau_t is the
  // step's time: its operator's own time plus a move's travel.
  if (carry)
    for (int t = 1; t <= T; ++t) {
      const auto ti = static_cast<std::size_t>(t - 1);
      const int tau = pm.tau[ti];
      Terms time{{tau, -1.0}};
      for (const OpId o : task.ops.ids()) time.emplace_back(X(o, t), task.ops[o].time);
      for (std::size_t k = 0; k < pm.moves.size(); ++k)
        for (std::size_t j = 0; j < pm.places.size(); ++j)
          time.emplace_back(pm.w[k][j][ti],
                            travel_time(task, pm.places[j], task.ops[pm.moves[k]].move_to));
      m.add_row("time" + ts(t), std::move(time), Sense::kEq, 0.0);
      for (const int i : pm.carried) {
        const auto ui = static_cast<std::size_t>(i);
        m.add_row("carry" + std::to_string(pm.facts[ui].index()) + ts(t),
                  {{pm.carry[ui][ti], 1.0}, {tau, -1.0}, {F(ui, t - 1), -pm.tau_max}}, Sense::kGe,
                  -pm.tau_max);
      }
    }
  // Mirror images: after a symmetric state (each fact holds as its image does) the larger
  // operator of a pair never comes (its plan's mirror image, the same cost, is kept instead):
  // the larger ones at step t + 1 only if some pair d differs in state t, d = f xor f'.
  if (pm.symmetry.found) {
    for (const FactId f : pm.facts) {
      const FactId g = pm.symmetry.fact[f.index()];
      if (f < g && fact_index[g.index()] >= 0) pm.mirrored.emplace_back(f, g);
    }
    for (const auto& [f, g] : pm.mirrored) {
      const auto i = static_cast<std::size_t>(fact_index[f.index()]),
                 j = static_cast<std::size_t>(fact_index[g.index()]);
      std::vector<int> d{-1};
      for (int t = 1; t < T; ++t) {
        const int v =
            m.add_var("d" + std::to_string(f.index()) + "_" + std::to_string(t), 0, 1, false);
        d.push_back(v);
        const std::string n = std::to_string(f.index()) + ts(t);
        m.add_row("xa" + n, {{v, 1.0}, {F(i, t), -1.0}, {F(j, t), 1.0}}, Sense::kGe, 0.0);
        m.add_row("xb" + n, {{v, 1.0}, {F(i, t), 1.0}, {F(j, t), -1.0}}, Sense::kGe, 0.0);
        m.add_row("xc" + n, {{v, 1.0}, {F(i, t), -1.0}, {F(j, t), -1.0}}, Sense::kLe, 0.0);
        m.add_row("xd" + n, {{v, 1.0}, {F(i, t), 1.0}, {F(j, t), 1.0}}, Sense::kLe, 2.0);
      }
      pm.d.push_back(std::move(d));
    }
    for (int t = 2; t <= T; ++t) {
      Terms row;
      for (const OpId o : task.ops.ids())
        if (larger(pm.symmetry, o)) row.emplace_back(X(o, t), 1.0);
      for (const auto& d : pm.d) row.emplace_back(d[static_cast<std::size_t>(t - 1)], -1.0);
      m.add_row("mirror" + ts(t), std::move(row), Sense::kLe, 0.0);
    }
  }
  return pm;
}

std::vector<double> assignment(const PlanModel& pm, const StateSpace& space,
                               const std::vector<OpId>& ops) {
  const Task& task = space.task();
  std::vector<double> v(pm.model.vars().size(), 0.0);
  auto set = [&](int var, double value) {
    if (var >= 0) v[static_cast<std::size_t>(var)] = value;
  };
  State s = space.initial();
  auto record_state = [&](int t) {
    for (std::size_t i = 0; i < pm.facts.size(); ++i)
      set(pm.f[i][static_cast<std::size_t>(t)], StateSpace::holds(s, pm.facts[i]) ? 1.0 : 0.0);
    for (std::size_t i = 0; i < pm.places.size(); ++i)
      set(pm.r[i][static_cast<std::size_t>(t)], s.robot == pm.places[i] ? 1.0 : 0.0);
    if (t >= 1 && t < pm.steps)
      for (std::size_t k = 0; k < pm.mirrored.size(); ++k)
        set(pm.d[k][static_cast<std::size_t>(t)],
            StateSpace::holds(s, pm.mirrored[k].first) !=
                    StateSpace::holds(s, pm.mirrored[k].second)
                ? 1.0
                : 0.0);
  };
  record_state(0);
  for (int t = 1; t <= pm.steps; ++t) {
    const auto ti = static_cast<std::size_t>(t - 1);
    if (ti >= ops.size()) {
      set(pm.noop[ti], 1.0);
      record_state(t);
      continue;
    }
    const OpId o = ops[ti];
    const GroundOp& op = task.ops[o];
    set(pm.x[o.index()][ti], 1.0);
    const double tau = space.cost(s, op).second;
    if (!pm.tau.empty()) set(pm.tau[ti], tau);
    for (std::size_t k = 0; k < pm.moves.size(); ++k)
      if (pm.moves[k] == o)
        for (std::size_t i = 0; i < pm.places.size(); ++i)
          if (pm.places[i] == s.robot) set(pm.w[k][i][ti], 1.0);
    for (const int i : pm.carried) {
      const auto ui = static_cast<std::size_t>(i);
      set(pm.carry[ui][ti], StateSpace::holds(s, pm.facts[ui]) ? tau : 0.0);
    }
    s = space.apply(s, op);
    record_state(t);
  }
  return v;
}

std::optional<std::vector<OpId>> plan_of(const PlanModel& pm, const std::vector<double>& values,
                                         std::string& why) {
  std::vector<OpId> ops;
  for (int t = 1; t <= pm.steps; ++t) {
    const auto ti = static_cast<std::size_t>(t - 1);
    if (values[static_cast<std::size_t>(pm.noop[ti])] > 0.5) break;
    std::vector<OpId> chosen;
    for (std::size_t o = 0; o < pm.x.size(); ++o) {
      const int var = pm.x[o][ti];
      if (var >= 0 && values[static_cast<std::size_t>(var)] > 0.5) chosen.emplace_back(o);
    }
    if (chosen.size() != 1) {
      why = "step " + std::to_string(t) + " has " + std::to_string(chosen.size()) +
            " operators in the solution";
      return std::nullopt;
    }
    ops.push_back(chosen.front());
  }
  return ops;
}

std::string replay(const StateSpace& space, const std::vector<OpId>& ops, Cost& cost) {
  const Task& task = space.task();
  State s = space.initial();
  cost = 0;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const GroundOp& op = task.ops[ops[i]];
    if (!space.applicable(s, op))
      return "step " + std::to_string(i + 1) + " (" + task.bag[op.entry].term.str() +
             ") does not apply";
    cost += space.cost(s, op).first;
    s = space.apply(s, op);
  }
  if (!space.goal(s)) return "the plan leaves bag entries undone";
  return {};
}

namespace {

bool match_plan(const StateSpace& space, const Plan& plan, std::size_t i, const State& s,
                Cost so_far, Cost want, std::vector<OpId>& ops) {
  const Task& task = space.task();
  if (i == plan.steps.size()) return space.goal(s) && so_far == want;
  const PlanStep& step = plan.steps[i];
  for (const EntryId e : task.bag.ids()) {
    if (!(task.bag[e].term == step.action)) continue;
    for (const OpId o : task.ops_of_entry[e]) {
      const GroundOp& op = task.ops[o];
      if (!space.applicable(s, op) || op.success != step.success) continue;
      const auto [c, time] = space.cost(s, op);
      if (std::abs(time - step.time) > 1e-9) continue;
      ops.push_back(o);
      if (match_plan(space, plan, i + 1, space.apply(s, op), so_far + c, want, ops)) return true;
      ops.pop_back();
    }
  }
  return false;
}

}  // namespace

std::optional<std::vector<OpId>> ops_of_plan(const StateSpace& space, const Plan& plan) {
  std::vector<OpId> ops;
  if (match_plan(space, plan, 0, space.initial(), 0, planning::to_units(plan.cost), ops))
    return ops;
  return std::nullopt;
}

// Which plans a model of T steps leaves out, and why none of them matters.
//  - Structure: when not_after forbids every repeatable entry right after every repeatable one
//    (no move right after a move), the n non-repeatable steps (each entry exactly once) leave
//    n + 1 gaps (before, between, after them), each with at most one repeatable step. A
//    non-repeatable entry whose every operator must come right after a non-repeatable entry
//    (grasp right after search) closes the gap before it. So a plan has at most
//    n + (n + 1 - g) steps, g the entries so glued.
//  - Cost: each step costs at least its operator's time plus its risk (travel and carrying add
//    to it, never take away). Every entry is used at least once, so a plan of N steps costs at
//    least L + (N - |B|) c, with L the sum over entries of their cheapest operator and c the
//    cheapest repeatable operator; it cannot cost less than `best` once N exceeds
//    |B| + (best - L) / c. (The planner rounds each step to micro-units; the margin covers it.)
// The model takes the smaller of the two (and at least the plan's own length).
StepBound step_bound(const Task& task, const StateSpace& space, double best, std::size_t plan_steps,
                     int slack) {
  (void)space;
  StepBound b;
  const int len = static_cast<int>(plan_steps);
  int nonrep = 0, rep = 0, glued = 0;
  double lower = 0.0, cheapest_rep = std::numeric_limits<double>::infinity();
  bool all_blocked = true;
  for (const EntryId e : task.bag.ids()) {
    const bool r = task.bag[e].schema->repeatable;
    (r ? rep : nonrep) += 1;
    double cheapest = std::numeric_limits<double>::infinity();
    bool glue = !r;
    for (const OpId o : task.ops_of_entry[e]) {
      const GroundOp& op = task.ops[o];
      const double c = std::max(0.0, op.time) + risk_cost(task, op);
      cheapest = std::min(cheapest, c);
      if (r) cheapest_rep = std::min(cheapest_rep, c);
      if (!op.after.valid() || task.bag[op.after].schema->repeatable) glue = false;
    }
    if (glue) ++glued;
    lower += cheapest;
    if (r)
      for (const EntryId prev : task.bag.ids())
        if (task.bag[prev].schema->repeatable && !blocked(task, e, prev)) all_blocked = false;
  }
  int best_steps = std::numeric_limits<int>::max();
  std::string why;
  if (all_blocked && rep > 0) {
    best_steps = 2 * nonrep + 1 - glued;
    why = "no repeatable step right after another, " + std::to_string(glued) +
          " entries right after another: at most " + std::to_string(nonrep) + " + " +
          std::to_string(nonrep + 1 - glued) + " steps";
  } else if (rep == 0) {
    best_steps = nonrep;
    why = "no repeatable entry: exactly " + std::to_string(nonrep) + " steps";
  }
  const bool costs_ok = task.carry >= 0.0 && task.tpd >= 0.0 && std::isfinite(best);
  if (costs_ok && cheapest_rep > 1e-9 && std::isfinite(cheapest_rep)) {
    const double extra = std::floor((best - lower) / cheapest_rep + 1e-6);
    if (extra >= 0 && extra < 1e6) {
      const int n = static_cast<int>(task.bag.size()) + static_cast<int>(extra);
      if (n < best_steps) {
        best_steps = n;
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "a plan of more steps costs at least %.6f + (N - %zu) x %.6f > %.6f", lower,
                      task.bag.size(), cheapest_rep, best);
        why = buf;
      }
    }
  }
  if (best_steps == std::numeric_limits<int>::max()) {
    b.steps = len + slack;
    b.proven = false;
    b.why = "no bound applies: the plan's length plus " + std::to_string(slack);
    return b;
  }
  b.steps = std::max(best_steps, len);
  b.proven = true;
  b.why = why;
  return b;
}

// ---- solvers' answers -------------------------------------------------------------------

namespace {

Error file_error(const std::string& path, std::string message) {
  return Error{path, "", std::move(message)};
}

std::map<std::string, int> names_of(const Model& model) {
  std::map<std::string, int> names;
  for (std::size_t i = 0; i < model.vars().size(); ++i)
    names.emplace(model.vars()[i].name, static_cast<int>(i));
  return names;
}

}  // namespace

Result<Solution> read_cbc_solution(const std::string& path, const Model& model) {
  std::ifstream in(path);
  if (!in) return file_error(path, "cannot read the solver's solution");
  Solution s;
  std::string first;
  if (!std::getline(in, first)) return file_error(path, "empty solution file");
  // "Optimal - objective value 24.32530000", "Stopped on time - objective value ...",
  // "Infeasible - objective value ...".
  const auto dash = first.find(" - objective value ");
  if (dash == std::string::npos) {
    s.status = first;
    return s;
  }
  s.status = first.substr(0, dash);
  s.optimal = s.status == "Optimal";
  s.objective = std::strtod(first.c_str() + dash + 19, nullptr);
  s.values.assign(model.vars().size(), 0.0);
  const auto names = names_of(model);
  std::string line;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream ls(line);
    std::string index, name;
    double value = 0.0;
    if (line.rfind("**", 0) == 0) ls.ignore(2);
    if (!(ls >> index >> name >> value))
      return file_error(path, "line " + std::to_string(n) + ": not \"index name value\"");
    const auto it = names.find(name);
    if (it == names.end())
      return file_error(path, "line " + std::to_string(n) + ": unknown column " + name);
    s.values[static_cast<std::size_t>(it->second)] = value;
  }
  s.has_values = s.objective < 1e49;  // cbc writes 1e50 when it has no solution
  return s;
}

double bound_in_log(const std::string& log, bool cbc) {
  if (cbc) {
    const auto at = log.rfind("Lower bound:");
    return at == std::string::npos ? std::nan("") : std::strtod(log.c_str() + at + 12, nullptr);
  }
  const auto at = log.rfind(">=");
  if (at == std::string::npos || log.rfind("mip =") == std::string::npos) return std::nan("");
  return std::strtod(log.c_str() + at + 2, nullptr);
}

Result<Solution> read_glpsol_report(const std::string& path, const Model& model) {
  std::ifstream in(path);
  if (!in) return file_error(path, "cannot read the solver's report");
  Solution s;
  s.values.assign(model.vars().size(), 0.0);
  const auto names = names_of(model);
  std::string line;
  bool in_columns = false, have_objective = false;
  std::string pending;  // a column name on a line of its own (glpsol wraps long names)
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "Status:") {
      std::getline(ls, s.status);
      s.status.erase(0, s.status.find_first_not_of(' '));
      s.optimal = s.status == "INTEGER OPTIMAL" || s.status == "OPTIMAL";
    } else if (word == "Objective:") {
      // "Objective:  obj = 24.3253 (MINimum)"
      const auto eq = line.find('=');
      if (eq != std::string::npos) {
        s.objective = std::strtod(line.c_str() + eq + 1, nullptr);
        have_objective = true;
      }
    } else if (word == "No." && line.find("Column name") != std::string::npos) {
      in_columns = true;
      std::getline(in, line);  // the ------ line
    } else if (in_columns) {
      if (word.empty()) {
        in_columns = false;
        continue;
      }
      std::vector<std::string> tok{word};
      for (std::string x; ls >> x;) tok.push_back(x);
      std::string name;
      std::size_t next = 0;
      if (!pending.empty()) {
        name = pending;
        pending.clear();
        next = 0;
      } else {
        if (tok.size() < 2) continue;
        name = tok[1];
        next = 2;
        if (tok.size() == 2) {  // the name alone; the values on the next line
          pending = name;
          continue;
        }
      }
      if (next < tok.size() && tok[next] == "*") ++next;
      if (next >= tok.size()) continue;
      const auto it = names.find(name);
      if (it == names.end()) return file_error(path, "unknown column " + name);
      s.values[static_cast<std::size_t>(it->second)] = std::strtod(tok[next].c_str(), nullptr);
      s.has_values = true;
    }
  }
  if (!have_objective) s.optimal = false;
  if (s.status.find("UNDEFINED") != std::string::npos || !have_objective) s.has_values = false;
  return s;
}

}  // namespace situate::mip
