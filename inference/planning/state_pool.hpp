#pragma once
// The states of one search, packed one after another (Fast Downward's state registry): a state
// is its words, then the robot's place and the last bag entry in one more word, in chunks that
// never move. A search of millions of nodes makes no allocation per state, its memory is what
// the states hold (no vector header and allocator overhead per node), and it frees them at once.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "inference/planning/state_space.hpp"

namespace situate::planning {

class StatePool {
 public:
  explicit StatePool(std::size_t words) : words_(words), stride_(words + 1) {}

  std::size_t size() const { return size_; }
  // Adds `s` (its words must be `words` long) as state size() - 1.
  void push(const State& s) {
    if (size_ == chunks_.size() * kChunk)
      chunks_.push_back(std::make_unique<std::uint64_t[]>(kChunk * stride_));
    std::uint64_t* w = slot(size_);
    for (std::size_t i = 0; i < words_; ++i) w[i] = s.bits[i];
    w[words_] = pack(s);
    ++size_;
  }
  void pop() { --size_; }  // the last state, whose chunk stays for the next
  // State i into `out`, reusing its words.
  void read(std::size_t i, State& out) const {
    const std::uint64_t* w = slot(i);
    out.bits.assign(w, w + words_);
    // none (-1) was packed as 0xffffffff, which reads back as none.
    out.robot = PlaceId(static_cast<std::uint32_t>(w[words_] >> 32));
    out.last = EntryId(static_cast<std::uint32_t>(w[words_]));
  }
  bool equal(std::size_t i, std::size_t j) const {
    const std::uint64_t *a = slot(i), *b = slot(j);
    for (std::size_t k = 0; k < stride_; ++k)
      if (a[k] != b[k]) return false;
    return true;
  }
  std::size_t memory_bytes() const {
    return chunks_.size() * kChunk * stride_ * sizeof(std::uint64_t) +
           chunks_.capacity() * sizeof(void*);
  }
  // What the next push may allocate.
  std::size_t growth_bytes() const {
    return size_ == chunks_.size() * kChunk ? kChunk * stride_ * sizeof(std::uint64_t) : 0;
  }

 private:
  static constexpr std::size_t kChunk = 4096;  // states per chunk
  static std::uint64_t pack(const State& s) {
    const std::uint64_t robot = static_cast<std::uint32_t>(s.robot.raw());
    const std::uint64_t last = static_cast<std::uint32_t>(s.last.raw());
    return robot << 32 | last;
  }
  std::uint64_t* slot(std::size_t i) { return chunks_[i / kChunk].get() + (i % kChunk) * stride_; }
  const std::uint64_t* slot(std::size_t i) const {
    return chunks_[i / kChunk].get() + (i % kChunk) * stride_;
  }

  std::size_t words_, stride_;
  std::vector<std::unique_ptr<std::uint64_t[]>> chunks_;
  std::size_t size_ = 0;
};

}  // namespace situate::planning
