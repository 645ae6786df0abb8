#include "inference/planning/registry.hpp"

#include <stdexcept>
#include <string>

#include "inference/planning/anytime.hpp"
#include "inference/planning/permutations.hpp"
#include "inference/planning/tree_search.hpp"

namespace situate {

namespace planning {

std::span<const RegisteredPlanner> registered_planners() {
  static const BreadthFirstPlanner bfs;
  static const DepthFirstPlanner dfs;
  static const AStarPlanner astar;
  static const ExhaustivePlanner exhaustive;
  static const PermutationsPlanner permutations;
  static const AnytimePlanner anytime;
  static const RegisteredPlanner all[] = {
      {SearchAlgorithm::kBfs, "bfs", "", &bfs},
      {SearchAlgorithm::kDfs, "dfs", "", &dfs},
      {SearchAlgorithm::kAstar, "astar", "a*", &astar},
      {SearchAlgorithm::kExhaustive, "exhaustive", "", &exhaustive},
      {SearchAlgorithm::kPermutations, "permutations", "", &permutations},
      {SearchAlgorithm::kAnytime, "anytime", "", &anytime},
  };
  return all;
}

const Planner& planner_for(SearchAlgorithm a) {
  for (const RegisteredPlanner& r : registered_planners())
    if (r.algorithm == a) return *r.planner;
  throw std::logic_error("no planner registered for algorithm " +
                         std::to_string(static_cast<int>(a)));
}

}  // namespace planning

std::optional<SearchAlgorithm> parse_algorithm(std::string_view name) {
  for (const planning::RegisteredPlanner& r : planning::registered_planners())
    if (name == r.name || (!r.alias.empty() && name == r.alias)) return r.algorithm;
  return std::nullopt;
}

std::string to_string(SearchAlgorithm a) {
  for (const planning::RegisteredPlanner& r : planning::registered_planners())
    if (r.algorithm == a) return std::string(r.name);
  return "?";
}

}  // namespace situate
