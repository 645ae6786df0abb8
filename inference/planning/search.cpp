#include "inference/planning/search.hpp"

#include <algorithm>
#include <cmath>

namespace situate::planning {

SearchConfig astar(const Evaluator& h, double weight, Cost bound) {
  SearchConfig c;
  c.order = OpenOrder::kBestFirst;
  c.evaluator = &h;
  c.keep_cheapest = true;
  c.stop_at_first_goal = true;
  c.weight = weight;
  c.bound = bound;
  return c;
}

SearchConfig breadth_first() {
  SearchConfig c;
  c.order = OpenOrder::kFifo;
  c.prune_by_goal = true;
  return c;
}

SearchConfig depth_first() {
  SearchConfig c = breadth_first();
  c.order = OpenOrder::kLifo;
  return c;
}

SearchConfig exhaustive() {
  SearchConfig c;
  c.order = OpenOrder::kLifo;
  return c;
}

Search::Search(const StateSpace& space, SearchConfig config, SearchLimits limits, StopCheck& stop)
    : sp_(space),
      t_(space.task()),
      config_(config),
      limits_(limits),
      stop_(stop),
      open_(make_open_list(config.order)) {}

NodeId Search::search(StageStats& stats) {
  SearchNode root;
  root.state = config_.start ? *config_.start : sp_.initial();
  root.h = h_of(root.state);
  if (root.h >= kInfinite || root.h >= config_.bound) return NodeId::none();
  const NodeId root_id = nodes_.push_back(std::move(root));
  open_->push(root_id, f_of(nodes_[root_id]));
  nodes_[root_id].hash = StateHash{}(nodes_[root_id].state);
  if (config_.keep_cheapest) closed_.insert(root_id);
  while (!open_->empty()) {
    if (stop_.stopped()) {
      stats.exhausted = false;
      break;
    }
    peak_open_ = std::max(peak_open_, open_->size());
    const NodeId id = open_->pop();
    const SearchNode& n = nodes_[id];
    if (config_.keep_cheapest) {
      auto it = closed_.find(id);
      if (it != closed_.end() && *it != id) continue;  // reached more cheaply since
    }
    if (config_.prune_by_goal && best_.valid() && n.g + n.h >= nodes_[best_].g) continue;
    if (n.g + n.h >= config_.bound) continue;
    if (reached(n.state)) {
      if (!best_.valid() || n.g < nodes_[best_].g) best_ = id;
      if (config_.stop_at_first_goal) break;  // the first goal popped is optimal (an admissible h)
      continue;
    }
    ++stats.expanded;
    if (!expand(id, stats)) {
      stats.exhausted = false;
      cut_ = id;  // its children are only partly generated: it stays in the lower bound
      break;
    }
  }
  // Nodes are never freed during a search, so the stored nodes at the end are the peak.
  stats.peak_nodes = std::max(stats.peak_nodes, nodes_.size());
  stats.memory_bytes = std::max(stats.memory_bytes, memory_bytes());
  return best_;
}

std::vector<OpId> Search::path_to(NodeId id) const {
  std::vector<OpId> ops;
  for (; id.valid() && id != kRootNode; id = nodes_[id].parent) ops.push_back(nodes_[id].op);
  std::reverse(ops.begin(), ops.end());
  return ops;
}

bool Search::full() const {
  if (nodes_.size() >= limits_.nodes) return true;
  if (limits_.memory_bytes == 0) return false;
  // The node array doubles when it is full: both arrays are alive while it moves.
  const std::size_t growth =
      nodes_.size() == nodes_.capacity() ? nodes_.capacity() * sizeof(SearchNode) : 0;
  // And what one more node adds: itself, its state, its closed and open entries, and an entry
  // of the evaluator's caches for its h.
  constexpr std::size_t kEntries = 2 * sizeof(std::int64_t) + sizeof(NodeId) + 2 * sizeof(void*);
  constexpr std::size_t kCacheEntry = 512;
  return memory_bytes() + growth + sizeof(SearchNode) + sp_.state_bytes() + kEntries + kCacheEntry >
         limits_.memory_bytes;
}

Cost Search::lower_bound() const {
  Cost lb = config_.bound;
  if (best_.valid()) lb = std::min(lb, nodes_[best_].g);
  if (cut_.valid()) lb = std::min(lb, nodes_[cut_].g + nodes_[cut_].h);
  open_->for_each([&](NodeId id) {
    const SearchNode& n = nodes_[id];
    lb = std::min(lb, n.g + n.h);
  });
  return lb;
}

std::size_t Search::memory_bytes() const {
  return nodes_.capacity() * sizeof(SearchNode) + nodes_.size() * sp_.state_bytes() +
         peak_open_ * 2 * sizeof(std::int64_t) +
         closed_.size() * (sizeof(NodeId) + 2 * sizeof(void*)) +
         (config_.evaluator ? config_.evaluator->memory_bytes() : 0);
}

Cost Search::f_of(const SearchNode& n) const {
  if (config_.weight == 1.0) return n.g + n.h;
  return n.g + static_cast<Cost>(std::llround(config_.weight * static_cast<double>(n.h)));
}

bool Search::expand(NodeId id, StageStats& stats) {
  for (const EntryId e : t_.bag.ids()) {
    if (config_.entries && !(*config_.entries)[e.index()]) continue;
    for (const OpId o : t_.ops_of_entry[e]) {
      const GroundOp& op = t_.ops[o];
      const SearchNode& parent = nodes_[id];
      if (!sp_.applicable(parent.state, op)) continue;
      // A move back to where the robot is helps only when that move is still owed.
      if (op.move_to.valid() && op.move_to == parent.state.robot &&
          sp_.used(parent.state, op.entry))
        continue;
      if (full()) {
        out_of_memory_ = nodes_.size() < limits_.nodes;
        return false;
      }
      SearchNode child;
      child.parent = id;
      child.op = o;
      const auto [c, time] = sp_.cost(parent.state, op);
      child.g = parent.g + c;
      child.probability = parent.probability * op.success;
      child.time = parent.time + time;
      child.reward = parent.reward + op.reward;
      child.state = sp_.apply(parent.state, op);
      if (config_.evaluator) {
        child.h = config_.evaluator->evaluate(child.state);
        if (child.h >= kInfinite) continue;
      }
      if (config_.prune_by_goal && best_.valid() && child.g >= nodes_[best_].g) continue;
      if (child.g + child.h >= config_.bound) continue;
      const NodeId cid(nodes_.size());
      const Cost f = f_of(child);
      const Cost g = child.g;
      if (config_.keep_cheapest) child.hash = StateHash{}(child.state);
      nodes_.push_back(std::move(child));  // `parent` is not used after this
      if (config_.keep_cheapest) {
        // Duplicate detection: keep a state's cheapest node; a cheaper one replaces it.
        auto it = closed_.find(cid);
        if (it != closed_.end()) {
          if (nodes_[*it].g <= g) {
            nodes_.pop_back();
            continue;
          }
          closed_.erase(it);
        }
        closed_.insert(cid);
      }
      ++stats.generated;
      open_->push(cid, f);
    }
  }
  return true;
}

}  // namespace situate::planning
