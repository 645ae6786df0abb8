#include "inference/planning.hpp"

#include <chrono>
#include <limits>
#include <string>
#include <utility>

#include "inference/planning/grounder.hpp"
#include "inference/planning/planner.hpp"
#include "inference/planning/registry.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/planning/task.hpp"

// The planner in Fast Downward's shape, under inference/planning/: the grounded task and its
// grounder, the state space, the admissible heuristic (with the transport bounds it uses), the
// open lists and the search driver, and the algorithms, each a class behind one interface
// (planner.hpp) registered by name (registry.hpp). This file binds a request (goal actions
// over the known facts) to them: it grounds it, runs the configured algorithm, and turns its
// operators into the plan's steps.
namespace situate {

using namespace planning;  // this file's own parts

namespace {

using Clock = std::chrono::steady_clock;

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

  PlannerSettings settings;
  settings.limits = {options.max_nodes ? options.max_nodes : domain.planning.max_nodes,
                     options.max_memory_bytes
                         ? options.max_memory_bytes
                         : domain.planning.max_memory_mb * (std::size_t{1024} * 1024)};
  settings.stop = options.stop;
  settings.tree_nodes = options.tree_nodes;
  settings.anytime_weights = options.anytime_weights;
  settings.anytime_probe_nodes = options.anytime_probe_nodes;
  settings.repair = options.repair;
  if (options.progress)
    settings.improved = [&](Cost c, Cost lower) {
      options.progress(static_cast<double>(c) / kUnits, static_cast<double>(lower) / kUnits,
                       std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    };
  PlannerOutcome planned = planner_for(options.algorithm).plan(space, settings, stop, out.stats);
  out.found = planned.found;
  out.bound = planned.bound;
  out.lower_bound = planned.lower_bound;
  out.start_heuristic = planned.start_heuristic;
  out.iterations = planned.iterations;
  out.repaired_windows = planned.repaired_windows;
  out.out_of_memory = planned.out_of_memory;
  out.tree = std::move(planned.tree);

  out.stopped_by = stop.reason();
  if (stop.reason() != StopReason::kNone) {
    // Stopped from outside. Only a plan its algorithm answers with (anytime's so far, with its
    // bound) stands; it says why it may not be optimal.
    if (!out.found) return stopped_without_plan(stop.reason());
    if (out.bound > 1.0) out.problem = to_string(stop.reason());
  }
  if (out.found && out.bound > 1.0 && out.problem.empty()) {
    // Cut short by a limit: the plan so far, and why it may not be optimal.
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
  // The plan's steps, replayed from the start. A plan that no search node holds (plan repair
  // made it) is drawn as a path of its own from the start, beside the explored tree.
  const bool draw_plan = planned.draw_plan;
  State s = space.initial();
  Cost total = 0;
  if (draw_plan) out.tree.chosen.clear();
  for (const OpId o : planned.ops) {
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
