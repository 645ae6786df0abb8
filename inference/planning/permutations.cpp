#include "inference/planning/permutations.hpp"

#include <algorithm>
#include <limits>

namespace situate::planning {

std::vector<OpId> permutations_baseline(const StateSpace& sp, StageStats& stats, Cost& best_cost,
                                        StopCheck& stop) {
  const Task& t = sp.task();
  std::vector<EntryId> order;
  for (const EntryId e : t.bag.ids()) order.push_back(e);
  std::vector<OpId> best_ops;
  best_cost = kInfinite;
  std::vector<OpId> ops;
  do {
    if (stop.stopped()) {
      stats.exhausted = false;
      break;
    }
    ++stats.expanded;
    State s = sp.initial();
    Cost g = 0;
    ops.clear();
    bool ok = true;
    for (const EntryId e : order) {
      OpId chosen;
      for (const OpId o : t.ops_of_entry[e])
        if (sp.applicable(s, t.ops[o])) {
          chosen = o;
          break;
        }
      if (!chosen.valid()) {
        ok = false;
        break;
      }
      g += sp.cost(s, t.ops[chosen]).first;
      s = sp.apply(s, t.ops[chosen]);
      ops.push_back(chosen);
    }
    if (ok && g < best_cost) {
      best_cost = g;
      best_ops = ops;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return best_ops;
}

PlannerOutcome PermutationsPlanner::plan(const StateSpace& space, const PlannerSettings&,
                                         StopCheck& stop, StageStats& stats) const {
  PlannerOutcome out;
  Cost cost = kInfinite;
  out.ops = permutations_baseline(space, stats, cost, stop);
  // Stopped from outside, the cheapest ordering so far is no answer.
  out.found = cost < kInfinite && stop.reason() == StopReason::kNone;
  out.bound = out.found && stats.exhausted ? 1.0 : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace situate::planning
