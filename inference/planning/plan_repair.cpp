#include "inference/planning/plan_repair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "inference/planning/evaluator.hpp"
#include "inference/planning/search.hpp"

namespace situate::planning {

namespace {

// The travel part of a move from a to b at its cheapest, by any chain of moves (Floyd-Warshall
// over travel x time per distance), the same either way (the cheaper of the two): once per task.
std::vector<double> travel_closure(const Task& t) {
  const std::size_t nl = t.locations.size();
  std::vector<double> d(nl * nl, std::numeric_limits<double>::infinity());
  for (const PlaceId a : t.locations.ids())
    for (const PlaceId b : t.locations.ids()) {
      const double x = std::min(t.travel[a][b], t.travel[b][a]) * t.tpd;
      d[a.index() * nl + b.index()] = a == b ? 0.0 : x;
    }
  for (std::size_t m = 0; m < nl; ++m)
    for (std::size_t a = 0; a < nl; ++a)
      for (std::size_t b = 0; b < nl; ++b)
        d[a * nl + b] = std::min(d[a * nl + b], d[a * nl + m] + d[m * nl + b]);
  return d;
}

// h for a window: a lower bound on the cost from a state to the window's target state, with
// the window's entries only. Every non-repeatable entry the window still owes costs at least
// its cheapest grounding's time and risk (carrying only adds). Every place the robot must still
// reach (where an owed entry is done, where an owed move goes, where the target has the robot)
// takes a move into it, at least the cheapest move's own time and risk; and the moves' travel
// joins the robot's place and all of those places, so it is at least their minimum spanning
// tree under the travel closure (each leg of the walk between two of them costs at least
// their distance). The costs are added in time units and made micro-units once; a step's cost
// is rounded to micro-units step by step (at most half a unit off), so one unit per step
// counted is taken off.
class WindowEvaluator final : public Evaluator {
 public:
  WindowEvaluator(const StateSpace& space, const std::vector<double>& closure,
                  const std::vector<EntryId>& entries, const State& target)
      : sp_(space), t_(space.task()), closure_(closure), entries_(entries), target_(target) {
    const std::size_t nl = t_.locations.size();
    fixed_.assign(t_.bag.size(), std::numeric_limits<double>::infinity());
    place_.assign(t_.bag.size(), PlaceId::none());
    arrive_.assign(nl, std::numeric_limits<double>::infinity());
    for (const EntryId e : entries_) {
      std::optional<PlaceId> at;
      for (const OpId o : t_.ops_of_entry[e]) {
        const GroundOp& op = t_.ops[o];
        const double own = op.time + t_.risk * -std::log(std::max(op.success, 1e-12));
        fixed_[e] = std::min(fixed_[e], own);
        at = (!at || *at == op.at) ? op.at : PlaceId::none();
        if (op.move_to.valid()) {
          double& a = arrive_[op.move_to.index()];
          a = std::min(a, own);
        }
      }
      place_[e] = at.value_or(PlaceId::none());
    }
    owed_.assign(nl, 0);
  }

  Cost evaluate(const State& s) const override {
    double h = 0.0;
    int terms = 0;
    points_.clear();
    auto owe = [&](PlaceId p) {
      if (!p.valid() || p == s.robot || owed_[p.index()]) return;
      owed_[p.index()] = 1;
      points_.push_back(p.index());
    };
    bool dead = false;
    for (const EntryId e : entries_) {
      if (sp_.used(s, e)) continue;
      if (t_.bag[e].schema->repeatable) {
        // Owed when the target has it done; a move with one grounding owes its place.
        if (sp_.used(target_, e) && t_.ops_of_entry[e].size() == 1)
          owe(t_.ops[t_.ops_of_entry[e].front()].move_to);
        continue;
      }
      dead = dead || !std::isfinite(fixed_[e]);
      h += fixed_[e];
      ++terms;
      owe(place_[e]);
    }
    owe(target_.robot);
    for (const std::size_t p : points_) {
      owed_[p] = 0;
      dead = dead || !std::isfinite(arrive_[p]);
      h += arrive_[p];
      ++terms;
    }
    if (dead) return kInfinite;
    h += spanning_tree(s.robot);
    if (!std::isfinite(h)) return kInfinite;
    return std::max<Cost>(0, units_down(h) - terms);
  }

  std::size_t memory_bytes() const override {
    return fixed_.size() * (sizeof(double) + sizeof(PlaceId)) + arrive_.size() * sizeof(double) +
           owed_.size() + points_.capacity() * sizeof(std::size_t) +
           key_.capacity() * sizeof(double);
  }

 private:
  // Prim's algorithm over points_ and the robot's place (when known).
  double spanning_tree(PlaceId robot) const {
    const std::size_t nl = t_.locations.size();
    if (robot.valid()) points_.push_back(robot.index());
    const std::size_t k = points_.size();
    if (k < 2) return 0.0;
    key_.assign(k, std::numeric_limits<double>::infinity());
    double total = 0.0;
    std::size_t cur = k - 1;  // start anywhere
    key_[cur] = -1.0;         // in the tree
    for (std::size_t added = 1; added < k; ++added) {
      std::size_t next = k;
      for (std::size_t i = 0; i < k; ++i) {
        if (key_[i] < 0.0) continue;
        key_[i] = std::min(key_[i], closure_[points_[cur] * nl + points_[i]]);
        if (next == k || key_[i] < key_[next]) next = i;
      }
      total += key_[next];
      key_[next] = -1.0;
      cur = next;
    }
    return total;
  }

  const StateSpace& sp_;
  const Task& t_;
  const std::vector<double>& closure_;
  const std::vector<EntryId>& entries_;
  const State& target_;
  IdVector<EntryId, double> fixed_;
  IdVector<EntryId, PlaceId> place_;  // where every grounding of the entry is done, or none
  std::vector<double> arrive_;        // per place: the cheapest move into it, travel apart
  mutable std::vector<char> owed_;    // per place, scratch of evaluate
  mutable std::vector<std::size_t> points_;
  mutable std::vector<double> key_;
};

}  // namespace

Cost plan_cost(const StateSpace& space, const std::vector<OpId>& ops) {
  const Task& t = space.task();
  State s = space.initial();
  Cost total = 0;
  for (const OpId o : ops) {
    if (!o.valid() || o.index() >= t.ops.size()) return kInfinite;
    const GroundOp& op = t.ops[o];
    if (!space.applicable(s, op)) return kInfinite;
    total += space.cost(s, op).first;
    s = space.apply(s, op);
  }
  return space.goal(s) ? total : kInfinite;
}

RepairOutcome repair_plan(const StateSpace& space, std::vector<OpId>& ops,
                          const RepairOptions& options, StopCheck& stop, StageStats& stats,
                          const std::function<void(const std::vector<OpId>&, Cost)>& improved) {
  const Task& t = space.task();
  RepairOutcome out;
  out.before = out.after = plan_cost(space, ops);
  if (out.before >= kInfinite) return out;
  // states[k]: the state before step k; steps[k]: the cost of step k.
  std::vector<State> states;
  std::vector<Cost> steps;
  auto replay_from = [&](std::size_t k) {
    states.resize(k + 1);
    steps.resize(k);
    for (std::size_t i = k; i < ops.size(); ++i) {
      const GroundOp& op = t.ops[ops[i]];
      steps.push_back(space.cost(states[i], op).first);
      states.push_back(space.apply(states[i], op));
    }
  };
  states.push_back(space.initial());
  replay_from(0);

  std::vector<char> entries(t.bag.size(), 0);
  std::vector<EntryId> entry_list;
  const std::vector<double> closure = travel_closure(t);
  const std::size_t widest = std::max<std::size_t>(2, options.max_window);
  std::size_t width = std::clamp<std::size_t>(options.first_window, 2, widest);
  while (!stop.stopped()) {
    bool better = false;
    const std::size_t stride = std::max<std::size_t>(1, width / 2);
    for (std::size_t i = 0; i + 1 < ops.size(); i += stride) {
      if (stop.stopped()) break;
      const std::size_t j = std::min(ops.size(), i + width);
      Cost window = 0;
      for (const EntryId e : entry_list) entries[e.index()] = 0;
      entry_list.clear();
      for (std::size_t k = i; k < j; ++k) {
        window += steps[k];
        const EntryId e = t.ops[ops[k]].entry;
        if (!entries[e.index()]) entry_list.push_back(e);
        entries[e.index()] = 1;
      }
      const WindowEvaluator h(space, closure, entry_list, states[j]);
      SearchConfig config = astar(h, 1.0, window);
      config.start = &states[i];
      config.target = &states[j];
      config.entries = &entries;
      Search search(space, config, SearchLimits{options.window_nodes, options.memory_bytes}, stop);
      StageStats st;
      const NodeId goal = search.search(st);
      ++out.windows;
      stats.expanded += st.expanded;
      stats.generated += st.generated;
      stats.peak_nodes = std::max(stats.peak_nodes, st.peak_nodes);
      stats.memory_bytes = std::max(stats.memory_bytes, st.memory_bytes);
      if (!goal.valid() || search.nodes()[goal].g >= window) {
        if (j == ops.size()) break;
        continue;
      }
      const std::vector<OpId> way = search.path_to(goal);
      out.after -= window - search.nodes()[goal].g;
      ops.erase(ops.begin() + static_cast<std::ptrdiff_t>(i),
                ops.begin() + static_cast<std::ptrdiff_t>(j));
      ops.insert(ops.begin() + static_cast<std::ptrdiff_t>(i), way.begin(), way.end());
      replay_from(i);
      ++out.improved;
      better = true;
      if (improved) improved(ops, out.after);
      if (i + way.size() >= ops.size()) break;
    }
    if (better) continue;
    if (width >= widest || width >= ops.size()) break;
    width = std::min(widest, width * 2);
  }
  return out;
}

}  // namespace situate::planning
