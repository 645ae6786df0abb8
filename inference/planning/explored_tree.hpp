#pragma once
// The part of a search's planning tree the result shows: bounded, with the path to the plan
// always in it.
#include <cstddef>

#include "inference/planning/ids.hpp"
#include "inference/planning/search.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/tree.hpp"

namespace situate::planning {

// The nodes of `search` in the order it made them, each whose parent is kept, up to `limit`,
// then the path to `goal` (none: no path), which is tree.chosen. The start is no tree node:
// its children are the tree's first level.
InferenceTree explored_tree(const StateSpace& space, const Search& search, NodeId goal,
                            std::size_t limit);

}  // namespace situate::planning
