#include "inference/planning/search.hpp"

#include <algorithm>
#include <chrono>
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
      open_(make_open_list(config.order)),
      states_(space.words()) {}

NodeId Search::search(StageStats& stats) {
  here_ = config_.start ? *config_.start : sp_.initial();
  SearchNode root;
  root.h = h_of(here_);
  if (root.h >= kInfinite || root.h >= config_.bound) return NodeId::none();
  root.hash = StateHash{}(here_);
  const NodeId root_id = nodes_.push_back(root);
  states_.push(here_);
  open_->push(root_id, f_of(nodes_[root_id]));
  if (config_.keep_cheapest) keep(closed_slot(root_id), root_id);
  while (!open_->empty()) {
    reserve_finish();
    if (stop_.stopped()) {
      stats.exhausted = false;
      break;
    }
    peak_open_ = std::max(peak_open_, open_->size());
    const NodeId id = open_->pop();
    if (config_.keep_cheapest && *closed_slot(id) != id) continue;  // reached more cheaply since
    const SearchNode& n = nodes_[id];
    if (config_.prune_by_goal && best_.valid() && n.g + n.h >= nodes_[best_].g) continue;
    if (n.g + n.h >= config_.bound) continue;
    states_.read(id.index(), here_);
    if (reached(here_)) {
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
  // What the next node may allocate: the node array doubles when it is full (both arrays are
  // alive while it moves), a new chunk of states, a larger closed table; and what it adds: its
  // open entry and an entry of the evaluator's caches for its h.
  const std::size_t growth =
      (nodes_.size() == nodes_.capacity() ? nodes_.capacity() * sizeof(SearchNode) : 0) +
      states_.growth_bytes() + closed_.growth_bytes();
  constexpr std::size_t kOpenEntry = 2 * sizeof(std::int64_t) + sizeof(NodeId);
  constexpr std::size_t kCacheEntry = 512;
  return memory_bytes() + growth + kOpenEntry + kCacheEntry > limits_.memory_bytes;
}

void Search::reserve_finish() {
  const double ns = limits_.finish_ns_per_byte * static_cast<double>(memory_bytes());
  stop_.reserve(std::chrono::duration_cast<StopCondition::Clock::duration>(
      std::chrono::duration<double, std::nano>(ns)));
}

Cost Search::lower_bound() const {
  Cost lb = config_.bound;
  if (best_.valid()) lb = std::min(lb, nodes_[best_].g);
  if (cut_.valid()) lb = std::min(lb, nodes_[cut_].g + nodes_[cut_].h);
  // At weight 1 the open list's keys are g + h: its least key is the bound, without a pass.
  if (config_.weight == 1.0) {
    if (const auto least = open_->least_key()) return std::min(lb, *least);
  }
  open_->for_each([&](NodeId id) {
    const SearchNode& n = nodes_[id];
    lb = std::min(lb, n.g + n.h);
  });
  return lb;
}

std::size_t Search::memory_bytes() const {
  return nodes_.capacity() * sizeof(SearchNode) + states_.memory_bytes() +
         peak_open_ * 2 * sizeof(std::int64_t) + closed_.memory_bytes() +
         (config_.evaluator ? config_.evaluator->memory_bytes() : 0);
}

Cost Search::f_of(const SearchNode& n) const {
  if (config_.weight == 1.0) return n.g + n.h;
  return n.g + static_cast<Cost>(std::llround(config_.weight * static_cast<double>(n.h)));
}

// here_ holds node id's state.
bool Search::expand(NodeId id, StageStats& stats) {
  const SearchNode parent = nodes_[id];  // a copy: nodes_ grows below
  for (const EntryId e : t_.bag.ids()) {
    if (config_.entries && !(*config_.entries)[e.index()]) continue;
    for (const OpId o : t_.ops_of_entry[e]) {
      const GroundOp& op = t_.ops[o];
      if (!sp_.applicable(here_, op)) continue;
      // A move back to where the robot is helps only when that move is still owed.
      if (op.move_to.valid() && op.move_to == here_.robot && sp_.used(here_, op.entry)) continue;
      if (full()) {
        out_of_memory_ = nodes_.size() < limits_.nodes;
        return false;
      }
      // A child's h can take tens of microseconds on a large store, and a node has a hundred
      // children: the stop is polled here too, so that a deadline is met within a few children.
      if (stop_.stopped()) return false;
      SearchNode child;
      child.parent = id;
      child.op = o;
      const auto [c, time] = sp_.cost(here_, op);
      child.g = parent.g + c;
      child.probability = parent.probability * op.success;
      child.time = parent.time + time;
      child.reward = parent.reward + op.reward;
      sp_.apply(here_, op, next_);
      if (config_.evaluator) {
        child.h = config_.evaluator->evaluate(next_);
        if (child.h >= kInfinite) continue;
      }
      if (config_.prune_by_goal && best_.valid() && child.g >= nodes_[best_].g) continue;
      if (child.g + child.h >= config_.bound) continue;
      const Cost f = f_of(child);
      const Cost g = child.g;
      if (config_.keep_cheapest) child.hash = StateHash{}(next_);
      const NodeId cid = nodes_.push_back(child);
      states_.push(next_);
      if (config_.keep_cheapest) {
        // Duplicate detection: keep a state's cheapest node; a cheaper one replaces it.
        NodeId* slot = closed_slot(cid);
        if (slot->valid()) {
          if (nodes_[*slot].g <= g) {
            nodes_.pop_back();
            states_.pop();
            continue;
          }
          *slot = cid;
        } else {
          keep(slot, cid);
        }
      }
      ++stats.generated;
      open_->push(cid, f);
    }
  }
  return true;
}

}  // namespace situate::planning
