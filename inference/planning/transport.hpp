#pragma once
// Two lower bounds on the robot's moves still owed, used by the planner's heuristic (the
// argument for both is at AdmissibleHeuristic, inference/planning/heuristic.cpp). Both read d,
// the cheapest base cost of going from place a to place b by the bag's moves: dist[a * nl + b]
// (kInfinite where no move reaches b; the diagonal is the cheapest round trip), and n, the
// arrivals owed per place, with the robot at r.
#include <cstddef>
#include <vector>

#include "inference/planning/cost.hpp"

namespace situate::planning {

// The cheapest flow: departures from every place L (n(L), one more from r) to arrivals (n(L))
// or to the walk's end, over d. Successive shortest paths (Bellman-Ford on the residual graph:
// at most 2 + 2 * places + 1 nodes). kInfinite when an arrival is owed that no move reaches.
Cost min_cost_transport(const std::vector<Cost>& dist, std::size_t nl, std::size_t r,
                        const std::vector<int>& n);

// The cheapest walk itself, for few demands: a dynamic program over (the arrivals still owed,
// where the robot is), over d. At least the flow (a walk is a flow), and without its subtours
// among the shelves. `scratch` is the program's table, kept by the caller between calls.
Cost cheapest_walk(const std::vector<Cost>& dist, std::size_t nl, std::size_t r,
                   const std::vector<int>& n, std::vector<Cost>& scratch);

}  // namespace situate::planning
