#include "inference/planning/anytime.hpp"

#include <algorithm>

namespace situate::planning {

AnytimeOutcome anytime_search(const StateSpace& space, const AdmissibleHeuristic& h, Cost h0,
                              const std::vector<double>& weights, std::size_t max_nodes,
                              StopCheck& stop, StageStats& stats,
                              const std::function<void(const Search&, NodeId)>& improved) {
  AnytimeOutcome out;
  out.lower = h0 >= kInfinite ? 0 : h0;
  for (const double weight : weights) {
    const double w = std::max(1.0, weight);
    StageStats st;
    Search search(space, astar(h, w, out.incumbent), max_nodes, stop);
    const NodeId goal = search.search(st);
    stats.expanded += st.expanded;
    stats.generated += st.generated;
    stats.peak_nodes = std::max(stats.peak_nodes, st.peak_nodes);
    stats.memory_bytes = std::max(stats.memory_bytes, st.memory_bytes);
    if (goal.valid()) {
      const Cost c = search.nodes()[goal].g;
      if (c < out.incumbent) {
        out.incumbent = c;
        out.found = true;
        improved(search, goal);
      }
    }
    out.lower = std::max(out.lower, std::min(search.lower_bound(), out.incumbent));
    if (out.found && out.lower > 0)
      out.bound =
          std::min(out.bound, static_cast<double>(out.incumbent) / static_cast<double>(out.lower));
    if (!st.exhausted) break;  // stopped or out of nodes: the bounds so far stand
    ++out.iterations;
    // Finished: a plan within w of optimal, or nothing below the incumbent (which is optimal).
    if (!goal.valid() || w == 1.0 || out.lower >= out.incumbent) {
      if (out.found) out.bound = 1.0;
      out.finished = true;
      break;
    }
    out.bound = std::min(out.bound, w);
  }
  return out;
}

}  // namespace situate::planning
