#pragma once
// The MIP check's planning problem read from the domain itself (its primitives, their
// preconditions and effects, travel, success, time and the cost's weights), written apart from
// the planner's grounder (inference/planning/grounder.*) so that a fault there is not shared by
// the model: every binding of a step's free variables over the problem's constants, kept while
// its preconditions can ever hold. The planner's Task type holds the result as plain data.
#include <string>
#include <vector>

#include "inference/decision.hpp"
#include "inference/domain.hpp"
#include "inference/knowledge.hpp"
#include "inference/planning/task.hpp"
#include "inference/result.hpp"

namespace situate::mip {

// The task of planning `goals` from `facts` with the robot at `robot_at` ("" or not a
// location: not known). The bag: each goal action's steps, a step the bag has already once;
// each arm free unless a fact says it holds something. An error names the goal action or the
// step that cannot be modelled (an unbound step, a decomposition that nothing satisfies, a
// step that can never be done, an ambiguous `immediately_after`).
Result<planning::Task> domain_task(const Domain& domain, const FactBase& facts,
                                   const std::string& robot_at,
                                   const std::vector<GoalAction>& goals);

// A primitive's value (success, time, reward) for its bound parameters: the constant, or the
// attribute of the item one parameter names, the fallback when there is none.
double primitive_value(const Domain& domain, const ValueSpec& v, const Bindings& b);

// The cost of `ops` from the task's start, step by step as planning.hpp defines a plan's cost
// (time with travel, risk, carrying), in real numbers; "" or why the sequence is not a plan.
std::string simulate(const planning::Task& task, const std::vector<planning::OpId>& ops,
                     double& cost);

}  // namespace situate::mip
