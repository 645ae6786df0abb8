#include "inference/planning/permutations.hpp"

#include <algorithm>

namespace situate::planning {

std::vector<int> permutations_baseline(const StateSpace& sp, StageStats& stats, Cost& best_cost,
                                       StopCheck& stop) {
  const Task& t = sp.task();
  std::vector<int> order(t.bag.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::vector<int> best_ops;
  best_cost = kInfinite;
  std::vector<int> ops;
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
    for (int e : order) {
      int chosen = -1;
      for (int o : t.ops_of_entry[static_cast<std::size_t>(e)])
        if (sp.applicable(s, t.ops[static_cast<std::size_t>(o)])) {
          chosen = o;
          break;
        }
      if (chosen < 0) {
        ok = false;
        break;
      }
      g += sp.cost(s, t.ops[static_cast<std::size_t>(chosen)]).first;
      s = sp.apply(s, t.ops[static_cast<std::size_t>(chosen)]);
      ops.push_back(chosen);
    }
    if (ok && g < best_cost) {
      best_cost = g;
      best_ops = ops;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return best_ops;
}

}  // namespace situate::planning
