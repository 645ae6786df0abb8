#pragma once
// The planner's admissible heuristic at the start, as a number the cost-aware decision can
// weigh a candidate by, without the planner's whole interface (inference/planning.hpp).
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/goal_action.hpp"
#include "inference/knowledge.hpp"

namespace situate {

// A proven lower bound on the cost of any plan for `goals` from `facts` with the robot at
// `robot_at` (infinity when they cannot be grounded or no plan exists).
double admissible_cost(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                       const std::vector<GoalAction>& goals);

}  // namespace situate
