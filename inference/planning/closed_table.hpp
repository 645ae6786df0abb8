#pragma once
// The closed table of a search with duplicate detection: for each state reached, the node that
// reached it most cheaply. Open addressing over node ids (linear probing, at most half full),
// the hashes and the states read from the search, so that it holds four bytes per state and no
// allocation per entry.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "inference/planning/ids.hpp"

namespace situate::planning {

class ClosedTable {
 public:
  // `Same(a, b)`: whether nodes a and b hold the same state; `hash_of(n)`: node n's state hash.
  // The slot for node n's state: the node kept for it, or none (then `keep` stores n there).
  template <class Same>
  NodeId* slot(NodeId n, std::size_t hash, Same same) {
    if (slots_.empty()) slots_.assign(16, NodeId::none());
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash & mask;; i = (i + 1) & mask) {
      NodeId& s = slots_[i];
      if (!s.valid() || s == n || same(s, n)) return &s;
    }
  }
  // Stores n in the empty slot `s` found for it; grows (re-placing every node by `hash_of`) when
  // half full.
  template <class HashOf>
  void keep(NodeId* s, NodeId n, HashOf hash_of) {
    *s = n;
    if (++size_ * 2 <= slots_.size()) return;
    std::vector<NodeId> old(slots_.size() * 2, NodeId::none());
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const NodeId id : old) {
      if (!id.valid()) continue;
      std::size_t i = hash_of(id) & mask;
      while (slots_[i].valid()) i = (i + 1) & mask;
      slots_[i] = id;
    }
  }
  std::size_t size() const { return size_; }
  std::size_t memory_bytes() const { return slots_.capacity() * sizeof(NodeId); }
  // What the next keep may allocate (the new table while the old is alive).
  std::size_t growth_bytes() const {
    return (size_ + 1) * 2 > slots_.size() ? 2 * slots_.size() * sizeof(NodeId) : 0;
  }

 private:
  std::vector<NodeId> slots_;
  std::size_t size_ = 0;
};

}  // namespace situate::planning
