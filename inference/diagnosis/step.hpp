#pragma once
// A step of the diagnosis tree: one earlier action of the unseen agent, which explains a fact
// seen or places an unaccounted item, or the visit that opened a context.
#include <vector>

#include "inference/diagnosis/explanation.hpp"

namespace situate::diagnosis {

struct Step {
  const Explanation* e = nullptr;  // null for a visit
  int context = -1;                // where it happened (-1 in a domain without visits)
  int item = -1;                   // the unaccounted item this step places, or -1
};

// A path of the tree, backwards in time: the latest action first.
using Path = std::vector<Step>;

}  // namespace situate::diagnosis
