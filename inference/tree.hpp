#pragma once
// The tree each stage builds (the paper's Figures 1-3), kept whole up to the stage's budget so
// that any path can be shown and the chosen one marked. Output code bounds what it prints.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace situate {

struct TreeNode {
  std::int32_t parent = -1;              // -1: child of the (unlabelled) root
  std::string label;                     // the action string this node adds
  std::string note;                      // a short qualifier for display, e.g. "at shelf2"
  double score = 0.0;                    // the stage's evaluation of the path ending here
  bool complete = false;                 // the path to here is a whole hypothesis / decision / plan
  std::map<std::string, double> values;  // stage-specific: probability, time, reward, h, ...
};

struct InferenceTree {
  std::vector<TreeNode> nodes;
  std::vector<std::int32_t> chosen;  // node ids of the chosen path, root to leaf
  bool truncated = false;            // the search stopped at its node budget

  std::int32_t add(TreeNode n) {
    nodes.push_back(std::move(n));
    return static_cast<std::int32_t>(nodes.size() - 1);
  }
  // Node ids from the root to `id`.
  std::vector<std::int32_t> path_to(std::int32_t id) const {
    std::vector<std::int32_t> out;
    for (; id >= 0; id = nodes[static_cast<std::size_t>(id)].parent) out.push_back(id);
    return {out.rbegin(), out.rend()};
  }
};

// What a stage did: the figures every stage reports.
struct StageStats {
  std::size_t expanded = 0;   // nodes whose children were generated
  std::size_t generated = 0;  // nodes created
  double microseconds = 0.0;
  bool exhausted = true;         // false: stopped at a budget, the answer may not be the best
  std::size_t memory_bytes = 0;  // peak size of the search's own structures (approximate)
  std::size_t peak_nodes = 0;    // most search nodes stored at once (bounded by the budget)
};

}  // namespace situate
