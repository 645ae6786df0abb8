#pragma once
// A bounded memo from byte strings to values, for the searches' caches (the planner's
// heuristic, the diagnosis's shortest paths): the keys packed one after another in one buffer,
// the entries in one array, and an open-addressing table of entry numbers (linear probing, at
// most half full), so that an entry costs no allocation of its own and the whole memo is freed
// at once (an unordered_map made one or two allocations per entry, each freed on its own when
// a search ended). Full at `capacity` entries, it is emptied and fills again.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace situate {

// The bytes of a key that is a trivially copyable struct without padding, as a memo's key.
template <class T>
std::string_view key_bytes(const T& key) {
  static_assert(std::is_trivially_copyable_v<T> && std::has_unique_object_representations_v<T>);
  return {reinterpret_cast<const char*>(&key), sizeof key};
}

template <class Value>
class Memo {
 public:
  explicit Memo(std::size_t capacity) : capacity_(capacity) {}

  // The value kept for `key`, or null; valid until the next insert.
  Value* find(std::string_view key) {
    if (slots_.empty()) return nullptr;
    const std::size_t h = std::hash<std::string_view>{}(key);
    for (std::size_t i = home(h);; i = (i + 1) & (slots_.size() - 1)) {
      const std::uint32_t e = slots_[i];
      if (e == kEmpty) return nullptr;
      Entry& entry = entries_[e];
      if (entry.hash == h && key_of(entry) == key) return &entry.value;
    }
  }
  // Adds `key` (not in the memo) with `value`; the value kept, valid until the next insert.
  Value& insert(std::string_view key, Value value) {
    if (entries_.size() >= capacity_) clear();
    if ((entries_.size() + 1) * 2 > slots_.size()) grow();
    const std::size_t h = std::hash<std::string_view>{}(key);
    std::size_t i = home(h);
    while (slots_[i] != kEmpty) i = (i + 1) & (slots_.size() - 1);
    slots_[i] = static_cast<std::uint32_t>(entries_.size());
    entries_.push_back(Entry{h, keys_.size(), key.size(), std::move(value)});
    keys_.insert(keys_.end(), key.begin(), key.end());
    return entries_.back().value;
  }
  void clear() {
    std::fill(slots_.begin(), slots_.end(), kEmpty);
    entries_.clear();
    keys_.clear();
  }
  std::size_t size() const { return entries_.size(); }
  std::size_t memory_bytes() const {
    return slots_.capacity() * sizeof(std::uint32_t) + entries_.capacity() * sizeof(Entry) +
           keys_.capacity();
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xffffffff;
  struct Entry {
    std::size_t hash;
    std::size_t offset;  // of the key in keys_
    std::size_t length;
    Value value;
  };
  std::string_view key_of(const Entry& e) const { return {keys_.data() + e.offset, e.length}; }
  // The high bits of the hash times 2^64 / phi (Fibonacci hashing): the slot a key starts at.
  std::size_t home(std::size_t hash) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(hash) * 0x9E3779B97F4A7C15ULL) >>
                                    shift_);
  }
  void grow() {
    slots_.assign(slots_.empty() ? 16 : slots_.size() * 2, kEmpty);
    shift_ = 64;
    for (std::size_t n = slots_.size(); n > 1; n >>= 1) --shift_;
    for (std::size_t e = 0; e < entries_.size(); ++e) {
      std::size_t i = home(entries_[e].hash);
      while (slots_[i] != kEmpty) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = static_cast<std::uint32_t>(e);
    }
  }

  std::size_t capacity_;
  std::vector<std::uint32_t> slots_;  // entry numbers, kEmpty where free
  std::vector<Entry> entries_;
  std::vector<char> keys_;
  unsigned shift_ = 60;  // 64 - log2(slots)
};

}  // namespace situate
