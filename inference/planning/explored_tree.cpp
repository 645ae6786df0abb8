#include "inference/planning/explored_tree.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace situate::planning {

InferenceTree explored_tree(const StateSpace& space, const Search& search, NodeId goal,
                            std::size_t limit) {
  const Task& task = space.task();
  const SearchNodes& nodes = search.nodes();
  InferenceTree tree;
  std::vector<NodeId> path;
  for (NodeId id = goal; id.valid() && id != kRootNode; id = nodes[id].parent) path.push_back(id);
  std::reverse(path.begin(), path.end());
  IdVector<NodeId, std::int32_t> remap(nodes.size(), -1);  // search node -> tree node
  tree.nodes.reserve(std::min(nodes.size(), limit) + path.size());
  auto kept = [&](NodeId id) { return remap[id] >= 0; };
  auto keep_node = [&](NodeId id) {
    if (id == kRootNode || kept(id)) return;
    const SearchNode& n = nodes[id];
    TreeNode tn;
    tn.parent = n.parent != kRootNode ? remap[n.parent] : -1;
    const GroundOp& op = task.ops[n.op];
    tn.label = task.bag[op.entry].label;
    tn.score = static_cast<double>(n.g) / kUnits;
    tn.complete = space.goal(search.state(id));
    tn.values["probability"] = n.probability;
    tn.values["time"] = n.time;
    tn.values["reward"] = n.reward;
    if (n.h) tn.values["h"] = static_cast<double>(n.h) / kUnits;
    remap[id] = tree.add(std::move(tn));
  };
  for (const NodeId id : nodes.ids()) {
    if (tree.nodes.size() >= limit) break;
    if (id == kRootNode) continue;
    const NodeId p = nodes[id].parent;
    if (p == kRootNode || kept(p)) keep_node(id);
  }
  for (const NodeId id : path) keep_node(id);
  for (const NodeId id : path) tree.chosen.push_back(remap[id]);
  tree.truncated = tree.nodes.size() < nodes.size() - 1;
  return tree;
}

}  // namespace situate::planning
