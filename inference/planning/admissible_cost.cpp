#include "inference/planning/admissible_cost.hpp"

#include <limits>

#include "inference/planning/cost.hpp"
#include "inference/planning/grounder.hpp"
#include "inference/planning/heuristic.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/planning/task.hpp"

// h at the start of the grounded task: the same tables and the same value the A* search starts
// from (inference/planning/heuristic.hpp).
namespace situate {

double admissible_cost(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                       const std::vector<GoalAction>& goals) {
  using namespace planning;
  Task task;
  if (!ground_task(domain, facts, robot_at, goals, task).empty())
    return std::numeric_limits<double>::infinity();
  const StateSpace space(task);
  const AdmissibleHeuristic h(task, space);
  return from_units(h.evaluate(space.initial()));
}

}  // namespace situate
