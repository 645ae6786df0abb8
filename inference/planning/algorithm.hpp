#pragma once
// The planner's algorithms as configuration names them: bfs, dfs, astar (or a*), exhaustive,
// permutations, anytime (inference/planning.hpp says what each does). The registry
// (inference/planning/registry.hpp) maps each to the class that runs it.
#include <optional>
#include <string>
#include <string_view>

namespace situate {

enum class SearchAlgorithm { kBfs, kDfs, kAstar, kExhaustive, kPermutations, kAnytime };

std::optional<SearchAlgorithm> parse_algorithm(std::string_view name);
std::string to_string(SearchAlgorithm a);

}  // namespace situate
