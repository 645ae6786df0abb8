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
    if (slots_.empty()) {
      slots_.assign(16, NodeId::none());
      shift_ = 60;
    }
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = home(hash);; i = (i + 1) & mask) {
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
    --shift_;
    const std::size_t mask = slots_.size() - 1;
    for (const NodeId id : old) {
      if (!id.valid()) continue;
      std::size_t i = home(hash_of(id));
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
  // A state's first slot: the hash's high bits after a multiply by 2^64 / phi (Fibonacci
  // hashing), since the states' hashes differ little in their low bits.
  std::size_t home(std::size_t hash) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(hash) * 0x9E3779B97F4A7C15ULL) >>
                                    shift_);
  }

  std::vector<NodeId> slots_;
  std::size_t size_ = 0;
  unsigned shift_ = 60;  // 64 - log2(slots)
};

}  // namespace situate::planning
