#pragma once
// The search driver (Fast Downward's eager search): an open list decides the order of
// expansion, an evaluator (or none) gives h, and the configuration says whether states are
// kept once at their cheapest (re-opened when reached more cheaply, which weighted A*'s bound
// needs), whether the first goal popped ends the search, and what prunes: an incumbent's cost
// (`bound`, every node whose g + h reaches it) and the best goal found so far. By default it
// plans the whole task, from its initial state to every bag entry used; plan repair gives it a
// start, a target state and the bag entries it may use instead. The driver never asks which
// algorithm it runs; the planner's algorithms are configurations of it (below).
#include <cstdint>
#include <memory>
#include <vector>

#include "inference/planning/closed_table.hpp"
#include "inference/planning/cost.hpp"
#include "inference/planning/evaluator.hpp"
#include "inference/planning/ids.hpp"
#include "inference/planning/open_list.hpp"
#include "inference/planning/state_pool.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::planning {

struct SearchNode {
  NodeId parent;  // none for the root
  OpId op;        // the step from the parent; none for the root
  Cost g = 0;
  Cost h = 0;
  double probability = 1.0, time = 0.0, reward = 0.0;
  std::size_t hash = 0;  // of its state (in the search's StatePool, at the node's own index)
};

using SearchNodes = IdVector<NodeId, SearchNode>;
inline constexpr NodeId kRootNode{0};  // a search's first node is its start

struct SearchConfig {
  OpenOrder order = OpenOrder::kBestFirst;
  const Evaluator* evaluator = nullptr;  // h; without one h = 0
  bool keep_cheapest = false;            // duplicate detection: one node per state, the cheapest
  bool stop_at_first_goal = false;       // with an admissible h and keep_cheapest: it is optimal
  bool prune_by_goal = false;            // drop nodes no cheaper than the best goal found so far
  double weight = 1.0;                   // the open list's f = g + weight x h
  Cost bound = kInfinite;                // drop nodes whose g + h reaches it (an incumbent's cost)
  // Where the search starts and what it reaches (not owned; none: the task's initial state and
  // its goal), and which bag entries it may use ([entry index] != 0; none: every one).
  const State* start = nullptr;
  const State* target = nullptr;
  const std::vector<char>* entries = nullptr;
};

// What a search may take: nodes, and bytes of its own structures (memory_bytes, with the
// growth of its node array counted before it happens; 0: no limit). And what it takes to end:
// a search that is stopped still reads its bound and frees its memory (at 100 MB, milliseconds),
// so it stops finish_ns_per_byte for every byte it holds before a deadline. The default is what
// freeing took on the 2-core machine the figures in BENCHMARKS.md come from; the anytime planner
// measures it on its own searches.
struct SearchLimits {
  std::size_t nodes = 0;
  std::size_t memory_bytes = 0;
  double finish_ns_per_byte = 0.1;
};

// A* (weighted when weight > 1; pruned by an incumbent's cost `bound`).
SearchConfig astar(const Evaluator& h, double weight = 1.0, Cost bound = kInfinite);
// Breadth-first and depth-first branch and bound: every node, pruned by the best goal so far.
SearchConfig breadth_first();
SearchConfig depth_first();
// The paper's whole planning tree: depth-first without pruning.
SearchConfig exhaustive();

class Search {
 public:
  Search(const StateSpace& space, SearchConfig config, SearchLimits limits, StopCheck& stop);

  // Runs to completion, to the first goal (stop_at_first_goal), to a limit or to a stop.
  // Returns the best goal node, or none.
  NodeId search(StageStats& stats);
  // Whether the memory limit ended the search (the node budget and a stop say so elsewhere).
  bool out_of_memory() const { return out_of_memory_; }
  // The operators from the start to node `id`, in order.
  std::vector<OpId> path_to(NodeId id) const;

  const SearchNodes& nodes() const { return nodes_; }
  // The state node `id` reached.
  State state(NodeId id) const {
    State s;
    states_.read(id.index(), s);
    return s;
  }

  // A lower bound on the optimal cost, valid whenever an A* search (any weight) stops, finished
  // or not: states reached more cheaply are opened again, so some node of an optimal plan is in
  // the open list with its optimal g, and g + h <= C* for it; or it was pruned at the bound U
  // (g + h >= U), and then C* >= U; or it is the goal just popped. So C* >= min(U, g(goal
  // found), min over open of g + h); a stale open entry only lowers it.
  Cost lower_bound() const;

  // The search's own structures: nodes, their states, the open list, the closed table, and the
  // evaluator's caches.
  std::size_t memory_bytes() const;

 private:
  Cost f_of(const SearchNode& n) const;
  Cost h_of(const State& s) const { return config_.evaluator ? config_.evaluator->evaluate(s) : 0; }
  bool expand(NodeId id, StageStats& stats);
  bool reached(const State& s) const { return config_.target ? s == *config_.target : sp_.goal(s); }
  bool full() const;      // the next node would pass a limit
  void reserve_finish();  // tells the stop what ending this search will take
  // The closed table's slot for node n's state (n's own state is in states_).
  NodeId* closed_slot(NodeId n) {
    return closed_.slot(n, nodes_[n].hash,
                        [&](NodeId a, NodeId b) { return states_.equal(a.index(), b.index()); });
  }
  void keep(NodeId* slot, NodeId n) {
    closed_.keep(slot, n, [&](NodeId id) { return nodes_[id].hash; });
  }

  const StateSpace& sp_;
  const Task& t_;
  SearchConfig config_;
  SearchLimits limits_;
  StopCheck& stop_;
  std::unique_ptr<OpenList> open_;
  SearchNodes nodes_;
  StatePool states_;  // node i's state is state i
  ClosedTable closed_;
  State here_, next_;  // scratch: the state being expanded and a child's
  NodeId best_;        // the best goal so far, or none
  NodeId cut_;         // the node whose expansion the budget cut, or none
  std::size_t peak_open_ = 0;
  bool out_of_memory_ = false;
};

}  // namespace situate::planning
