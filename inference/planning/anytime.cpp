#include "inference/planning/anytime.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

#include "inference/planning/explored_tree.hpp"
#include "inference/planning/heuristic.hpp"

namespace situate::planning {

namespace {

constexpr std::size_t kTimedBytes = std::size_t{16} << 20;

void add_stats(StageStats& to, const StageStats& st) {
  to.expanded += st.expanded;
  to.generated += st.generated;
  to.peak_nodes = std::max(to.peak_nodes, st.peak_nodes);
  to.memory_bytes = std::max(to.memory_bytes, st.memory_bytes);
}

}  // namespace

AnytimeOutcome anytime_search(const StateSpace& space, const Evaluator& h, Cost h0,
                              const AnytimeOptions& options, StopCheck& stop, StageStats& stats,
                              const std::function<void(const Search&, NodeId)>& found,
                              const std::function<void(Cost)>& improved) {
  AnytimeOutcome out;
  SearchLimits limits = options.limits;
  out.lower = h0 >= kInfinite ? 0 : h0;
  auto tighten = [&] {
    if (out.found && out.lower > 0)
      out.bound =
          std::min(out.bound, static_cast<double>(out.incumbent) / static_cast<double>(out.lower));
  };
  // Repairs the incumbent with `ro` until `check` stops it.
  auto repair = [&](const RepairOptions& ro, StopCheck& check) {
    StageStats rs;
    const RepairOutcome r =
        repair_plan(space, out.ops, ro, check, rs, [&](const std::vector<OpId>&, Cost better) {
          if (improved) improved(better);
        });
    add_stats(stats, rs);
    out.repaired_windows += r.improved;
    if (r.after < out.incumbent) {
      out.incumbent = r.after;
      out.repaired = true;
    }
  };
  // One A* search (config) under `lim` and `check`: its stats counted; its goal taken when it
  // is cheaper than the incumbent (or, with `ties`, as cheap: at weight 1, A*'s own plan),
  // while the search is alive; its lower bound kept; and its ending (the bound, freeing it)
  // timed, so that the next search stops in time to end before a deadline
  // (SearchLimits::finish_ns_per_byte); small searches say little.
  struct Ran {
    bool goal = false;       // it found a goal, taken or not
    bool taken = false;      // its goal is the incumbent now
    bool exhausted = false;  // it ran to its end
  };
  auto run = [&](const SearchConfig& config, const SearchLimits& lim, StopCheck& check, bool ties) {
    Ran ran;
    StageStats st;
    std::optional<Search> alive(std::in_place, space, config, lim, check);
    Search& search = *alive;
    const NodeId goal = search.search(st);
    add_stats(stats, st);
    ran.exhausted = st.exhausted;
    out.out_of_memory = out.out_of_memory || search.out_of_memory();
    if (goal.valid()) {
      ran.goal = true;
      const Cost c = search.nodes()[goal].g;
      if (c < out.incumbent || (ties && c <= out.incumbent)) {
        out.incumbent = c;
        out.ops = search.path_to(goal);
        out.found = true;
        out.repaired = false;
        found(search, goal);
        if (improved) improved(c);
        ran.taken = true;
      }
    }
    const auto ending = std::chrono::steady_clock::now();
    const std::size_t bytes = search.memory_bytes() - h.memory_bytes();
    out.lower = std::max(out.lower, std::min(search.lower_bound(), out.incumbent));
    alive.reset();
    if (bytes >= kTimedBytes) {
      const std::chrono::duration<double, std::nano> took =
          std::chrono::steady_clock::now() - ending;
      limits.finish_ns_per_byte = took.count() / static_cast<double>(bytes);
    }
    return ran;
  };
  if (options.probe_nodes > 0) {
    SearchLimits probe = limits;
    probe.nodes = std::min(limits.nodes, options.probe_nodes);
    StopCheck share(options.stop.share(options.probe_share), 1);
    const Ran ran = run(astar(h), probe, share, true);
    // A*'s first goal is optimal; a probe that ran to its end without one: no plan exists.
    if (ran.goal || ran.exhausted) {
      if (ran.goal) out.bound = 1.0;
      out.finished = true;
      return out;
    }
    if (stop.stopped_now()) return out;
  }
  const std::vector<double>& weights = options.weights;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double w = std::max(1.0, weights[i]);
    const bool last = w == 1.0;
    // At weight 1 a plan as cheap as the incumbent is A*'s own: prune only what costs more.
    const Cost bound = last && out.found ? out.incumbent + 1 : out.incumbent;
    const Ran ran = run(astar(h, w, bound), limits, stop, last);
    // The new plan repaired, once its search is freed.
    if (ran.taken && !last && options.repair) {
      repair(options.repair_options, stop);
      // With a deadline, wider window searches for a share of the time left: the searches
      // after them prune by the cheaper plan, and a plan cut short is the better for them.
      if (options.stop.deadline && !stop.stopped_now()) {
        RepairOptions wide = options.repair_options;
        wide.window_nodes = std::max(wide.window_nodes, options.wide_window_nodes);
        StopCheck share(options.stop.share(options.repair_share), 8);
        repair(wide, share);
      }
    }
    tighten();
    if (!ran.exhausted) {
      // Stopped from outside, or the last search out of nodes or memory: the bounds so far
      // stand. A weighted search out of nodes leaves the rest to the last one, at weight 1.
      if (stop.stopped_now() || last || !out.found || i + 2 > weights.size()) break;
      i = weights.size() - 2;
      continue;
    }
    ++out.iterations;
    // Finished: a plan within w of optimal, or nothing below the incumbent (which is optimal).
    if (!ran.goal || last || out.lower >= out.incumbent) {
      if (out.found) out.bound = 1.0;
      out.finished = true;
      break;
    }
    out.bound = std::min(out.bound, w);
  }
  return out;
}

PlannerOutcome AnytimePlanner::plan(const StateSpace& space, const PlannerSettings& settings,
                                    StopCheck& stop, StageStats& stats) const {
  const AdmissibleHeuristic h(space.task(), space);
  const Cost h0 = h.evaluate(space.initial());
  PlannerOutcome out;
  out.start_heuristic = from_units(h0);
  AnytimeOptions ao;
  ao.weights = settings.anytime_weights;
  ao.probe_nodes = settings.anytime_probe_nodes;
  ao.limits = settings.limits;
  ao.repair = settings.repair;
  ao.repair_options.memory_bytes = settings.limits.memory_bytes;
  ao.repair_options.window_nodes = std::min(ao.repair_options.window_nodes, settings.limits.nodes);
  ao.wide_window_nodes = std::min(ao.wide_window_nodes, settings.limits.nodes);
  ao.stop = settings.stop;
  const Cost start_lower = h0 >= kInfinite ? 0 : h0;
  // Each search's incumbent: its explored tree and its path, while the search is alive.
  auto found = [&](const Search& search, NodeId goal) {
    out.tree = explored_tree(space, search, goal, settings.tree_nodes);
    out.ops = search.path_to(goal);
  };
  auto improved = [&](Cost c) {
    if (settings.improved) settings.improved(c, start_lower);
  };
  const AnytimeOutcome a = anytime_search(space, h, h0, ao, stop, stats, found, improved);
  if (a.repaired) {
    out.ops = a.ops;
    out.draw_plan = true;
  }
  out.found = a.found;
  out.bound = a.bound;
  out.iterations = a.iterations;
  out.repaired_windows = a.repaired_windows;
  out.out_of_memory = a.out_of_memory;
  out.lower_bound = static_cast<double>(a.lower) / kUnits;
  // No plan exists only if a finished search found none with no incumbent to prune by.
  stats.exhausted = a.finished;
  return out;
}

}  // namespace situate::planning
