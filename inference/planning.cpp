#include "inference/planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "inference/planning/anytime.hpp"
#include "inference/planning/grounder.hpp"
#include "inference/planning/heuristic.hpp"
#include "inference/planning/permutations.hpp"
#include "inference/planning/search.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/planning/task.hpp"

// The planner in Fast Downward's shape, under inference/planning/: the grounded task and its
// grounder, the state space, the admissible heuristic (with the transport bounds it uses), the
// open lists and one search driver that every algorithm configures, and the permutations
// baseline. This file binds a request (goal actions over the known facts) to them.
namespace situate {

std::optional<SearchAlgorithm> parse_algorithm(std::string_view n) {
  if (n == "bfs") return SearchAlgorithm::kBfs;
  if (n == "dfs") return SearchAlgorithm::kDfs;
  if (n == "astar" || n == "a*") return SearchAlgorithm::kAstar;
  if (n == "exhaustive") return SearchAlgorithm::kExhaustive;
  if (n == "permutations") return SearchAlgorithm::kPermutations;
  if (n == "anytime") return SearchAlgorithm::kAnytime;
  return std::nullopt;
}

std::string to_string(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::kBfs:
      return "bfs";
    case SearchAlgorithm::kDfs:
      return "dfs";
    case SearchAlgorithm::kAstar:
      return "astar";
    case SearchAlgorithm::kExhaustive:
      return "exhaustive";
    case SearchAlgorithm::kPermutations:
      return "permutations";
    case SearchAlgorithm::kAnytime:
      return "anytime";
  }
  return "?";
}

using namespace planning;  // this file's own parts

namespace {

using Clock = std::chrono::steady_clock;

// The search configuration of a single-search algorithm (anytime runs A* configurations).
SearchConfig configuration(SearchAlgorithm a, const AdmissibleHeuristic* h) {
  switch (a) {
    case SearchAlgorithm::kAstar:
      return astar(*h);
    case SearchAlgorithm::kBfs:
      return breadth_first();
    case SearchAlgorithm::kDfs:
      return depth_first();
    default:
      return exhaustive();
  }
}

}  // namespace

PlanningResult plan(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                    const std::vector<GoalAction>& goals, const PlanningOptions& options) {
  const auto t0 = Clock::now();
  PlanningResult out;
  out.algorithm = options.algorithm;
  auto stamp = [&] {
    out.stats.microseconds = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  };
  // Stopped from outside with no plan: the stop's reason, and no bound.
  auto stopped_without_plan = [&](StopReason why) {
    out.stopped_by = why;
    out.found = false;
    out.problem = to_string(why);
    out.bound = std::numeric_limits<double>::infinity();
    stamp();
    return out;
  };

  // A child's h costs microseconds to milliseconds at scale, a clock read tens of nanoseconds:
  // the search polls before every node it expands and every child it makes. Grounding polls
  // entry by entry (17-23 ms at 100 shelves).
  StopCheck stop(options.stop, 1);
  Task task;
  const std::string not_grounded = ground_task(domain, facts, robot_at, goals, task, &stop);
  for (const auto& e : task.bag) out.bag.push_back(e.term.str());
  if (!not_grounded.empty()) {
    out.problem = not_grounded;
    stamp();
    return out;
  }
  if (stop.reason() != StopReason::kNone) return stopped_without_plan(stop.reason());
  const StateSpace space(task);
  // The heuristic's tables are built for the algorithms that use it.
  std::optional<AdmissibleHeuristic> h;
  Cost h0 = 0;  // h at the start: a proven lower bound on the optimal cost
  if (options.algorithm == SearchAlgorithm::kAstar ||
      options.algorithm == SearchAlgorithm::kAnytime) {
    h.emplace(task, space);
    h0 = h->evaluate(space.initial());
    out.start_heuristic = h0 >= kInfinite ? std::numeric_limits<double>::infinity()
                                          : static_cast<double>(h0) / kUnits;
  }

  const SearchLimits limits{options.max_nodes ? options.max_nodes : domain.planning.max_nodes,
                            options.max_memory_bytes
                                ? options.max_memory_bytes
                                : domain.planning.max_memory_mb * (std::size_t{1024} * 1024)};
  std::vector<OpId> ops;
  // The explored tree of `search`, bounded, with the path to `goal` always kept; its ops. The
  // root (the start) is not a tree node: its children are the tree's first level.
  auto take_result = [&](const Search& search, NodeId goal) {
    const SearchNodes& nodes = search.nodes();
    out.tree = InferenceTree{};
    ops.clear();
    std::vector<NodeId> path;
    for (NodeId id = goal; id.valid() && id != kRootNode; id = nodes[id].parent) path.push_back(id);
    std::reverse(path.begin(), path.end());
    IdVector<NodeId, std::int32_t> remap(nodes.size(), -1);  // search node -> tree node
    out.tree.nodes.reserve(std::min(nodes.size(), options.tree_nodes) + path.size());
    auto kept = [&](NodeId id) { return remap[id] >= 0; };
    auto keep_node = [&](NodeId id) {
      if (id == kRootNode || kept(id)) return;
      const SearchNode& n = nodes[id];
      TreeNode tn;
      tn.parent = n.parent != kRootNode ? remap[n.parent] : -1;
      const GroundOp& op = task.ops[n.op];
      tn.label = task.bag[op.entry].label;
      tn.score = static_cast<double>(n.g) / kUnits;
      tn.complete = space.goal(search.state(id));
      tn.values["probability"] = n.probability;
      tn.values["time"] = n.time;
      tn.values["reward"] = n.reward;
      if (n.h) tn.values["h"] = static_cast<double>(n.h) / kUnits;
      remap[id] = out.tree.add(std::move(tn));
    };
    for (const NodeId id : nodes.ids()) {
      if (out.tree.nodes.size() >= options.tree_nodes) break;
      if (id == kRootNode) continue;
      const NodeId p = nodes[id].parent;
      if (p == kRootNode || kept(p)) keep_node(id);
    }
    for (const NodeId id : path) keep_node(id);
    for (const NodeId id : path) out.tree.chosen.push_back(remap[id]);
    out.tree.truncated = out.tree.nodes.size() < nodes.size() - 1;
    for (const NodeId id : path) ops.push_back(nodes[id].op);
  };
  // A plan that no search node holds (plan repair made it): the explored tree stays, and the
  // plan is drawn as a path of its own from the start where its steps are replayed, below.
  bool draw_plan = false;

  if (options.algorithm == SearchAlgorithm::kPermutations) {
    Cost c = 0;
    ops = permutations_baseline(space, out.stats, c, stop);
    out.found = c < kInfinite;
    out.bound = out.found && out.stats.exhausted ? 1.0 : std::numeric_limits<double>::infinity();
  } else if (options.algorithm == SearchAlgorithm::kAnytime) {
    AnytimeOptions ao;
    ao.weights = options.anytime_weights;
    ao.probe_nodes = options.anytime_probe_nodes;
    ao.limits = limits;
    ao.repair = options.repair;
    ao.repair_options.memory_bytes = limits.memory_bytes;
    ao.repair_options.window_nodes = std::min(ao.repair_options.window_nodes, limits.nodes);
    ao.wide_window_nodes = std::min(ao.wide_window_nodes, limits.nodes);
    ao.stop = options.stop;
    Cost lower = h0 >= kInfinite ? 0 : h0;
    auto progress = [&](Cost c) {
      if (!options.progress) return;
      options.progress(static_cast<double>(c) / kUnits, static_cast<double>(lower) / kUnits,
                       std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    };
    const AnytimeOutcome a = anytime_search(
        space, *h, h0, ao, stop, out.stats,
        [&](const Search& search, NodeId goal) { take_result(search, goal); }, progress);
    if (a.repaired) {
      ops = a.ops;
      draw_plan = true;
    }
    lower = a.lower;
    out.found = a.found;
    out.bound = a.bound;
    out.iterations = a.iterations;
    out.repaired_windows = a.repaired_windows;
    out.out_of_memory = a.out_of_memory;
    out.lower_bound = static_cast<double>(a.lower) / kUnits;
    // No plan exists only if a finished search found none with no incumbent to prune by.
    out.stats.exhausted = a.finished;
  } else {
    Search search(space, configuration(options.algorithm, h ? &*h : nullptr), limits, stop);
    const NodeId goal = search.search(out.stats);
    out.out_of_memory = search.out_of_memory();
    take_result(search, goal);
    out.found = goal.valid();
    // A* stops at its first goal (optimal); the others are exact once they ran to the end.
    const bool exact =
        out.stats.exhausted || (options.algorithm == SearchAlgorithm::kAstar && out.found);
    out.bound = out.found && exact ? 1.0 : std::numeric_limits<double>::infinity();
  }

  out.stopped_by = stop.reason();
  if (stop.reason() != StopReason::kNone) {
    // Stopped from outside. Only anytime's plan so far is an answer (with its bound); it says
    // why it may not be optimal.
    if (options.algorithm != SearchAlgorithm::kAnytime || !out.found)
      return stopped_without_plan(stop.reason());
    if (out.bound > 1.0) out.problem = to_string(stop.reason());
  }
  if (out.found && out.bound > 1.0 && out.problem.empty()) {
    // Anytime cut short by a limit: the plan so far, and why it may not be optimal.
    out.problem = out.out_of_memory ? "the planner stopped at its memory limit"
                                    : "the planner stopped at its node budget";
  }
  if (!out.found) {
    out.problem = out.stats.exhausted
                      ? "no valid ordering of the primitive actions reaches every goal"
                  : out.out_of_memory ? "the planner stopped at its memory limit without a plan"
                                      : "the planner stopped at its node budget without a plan";
    stamp();
    return out;
  }
  State s = space.initial();
  Cost total = 0;
  if (draw_plan) out.tree.chosen.clear();
  for (const OpId o : ops) {
    const GroundOp& op = task.ops[o];
    const auto [c, time] = space.cost(s, op);
    total += c;
    s = space.apply(s, op);
    const BagEntry& be = task.bag[op.entry];
    out.plan.steps.push_back(PlanStep{be.term, be.label, op.success, time, op.reward});
    out.plan.probability *= op.success;
    out.plan.time += time;
    out.plan.reward += op.reward;
    if (!draw_plan) continue;
    TreeNode tn;
    tn.parent = out.tree.chosen.empty() ? -1 : out.tree.chosen.back();
    tn.label = be.label;
    tn.score = static_cast<double>(total) / kUnits;
    tn.complete = space.goal(s);
    tn.values["probability"] = out.plan.probability;
    tn.values["time"] = out.plan.time;
    tn.values["reward"] = out.plan.reward;
    out.tree.chosen.push_back(out.tree.add(std::move(tn)));
  }
  out.plan.cost = static_cast<double>(total) / kUnits;
  stamp();
  return out;
}

}  // namespace situate
