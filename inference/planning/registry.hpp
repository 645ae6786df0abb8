#pragma once
// The planner's algorithms by name, as Fast Downward's plugins: configuration names one
// (PlanningOptions::algorithm; situate-infer's --algorithm and the server's planning.algorithm
// spell it) and the driver runs the class registered for it.
#include <span>
#include <string_view>

#include "inference/planning/algorithm.hpp"
#include "inference/planning/planner.hpp"

namespace situate::planning {

struct RegisteredPlanner {
  SearchAlgorithm algorithm;
  std::string_view name;   // as configuration spells it
  std::string_view alias;  // another spelling it accepts, or empty
  const Planner* planner;
};

// Every algorithm, in SearchAlgorithm's order.
std::span<const RegisteredPlanner> registered_planners();

// The class that runs `a`.
const Planner& planner_for(SearchAlgorithm a);

}  // namespace situate::planning
