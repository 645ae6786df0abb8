#pragma once
// Typed indices into the grounded task and the search, as Fast Downward's OperatorID and
// StateID: a fact, an operator, a bag entry, a place and a search node are each a type of their
// own, so that one is never passed for another, and "none" is a value of the type rather than a
// -1 that every reader must know about. IdVector is a vector indexed only by its id type.
#include <compare>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace situate::planning {

template <class Tag>
class Id {
 public:
  constexpr Id() = default;  // none
  constexpr explicit Id(std::size_t index) : v_(static_cast<std::int32_t>(index)) {}
  static constexpr Id none() { return Id{}; }

  constexpr bool valid() const { return v_ >= 0; }
  constexpr std::size_t index() const { return static_cast<std::size_t>(v_); }  // if valid()
  constexpr std::int32_t raw() const { return v_; }  // -1 for none: for hashing and keys

  friend constexpr bool operator==(Id, Id) = default;
  friend constexpr std::strong_ordering operator<=>(Id a, Id b) { return a.v_ <=> b.v_; }

 private:
  std::int32_t v_ = -1;
};

using FactId = Id<struct FactTag>;    // a fact of the task's universe
using OpId = Id<struct OpTag>;        // a grounded operator
using EntryId = Id<struct EntryTag>;  // an entry of the bag B
using PlaceId = Id<struct PlaceTag>;  // a location the robot can be at
using NodeId = Id<struct NodeTag>;    // a node of a search

// The ids 0 .. n-1, for range-for.
template <class I>
class IdRange {
 public:
  class Iterator {
   public:
    explicit Iterator(std::size_t i) : i_(i) {}
    I operator*() const { return I(i_); }
    Iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator!=(const Iterator& o) const { return i_ != o.i_; }

   private:
    std::size_t i_;
  };
  explicit IdRange(std::size_t n) : n_(n) {}
  Iterator begin() const { return Iterator(0); }
  Iterator end() const { return Iterator(n_); }

 private:
  std::size_t n_;
};

template <class I, class T>
class IdVector {
 public:
  IdVector() = default;
  explicit IdVector(std::size_t n, const T& value = T{}) : v_(n, value) {}

  decltype(auto) operator[](I i) { return v_[i.index()]; }
  decltype(auto) operator[](I i) const { return v_[i.index()]; }

  I push_back(const T& value) {
    v_.push_back(value);
    return I(v_.size() - 1);
  }
  I push_back(T&& value) {
    v_.push_back(std::move(value));
    return I(v_.size() - 1);
  }
  void pop_back() { v_.pop_back(); }
  void assign(std::size_t n, const T& value) { v_.assign(n, value); }
  void clear() { v_.clear(); }
  void reserve(std::size_t n) { v_.reserve(n); }

  std::size_t size() const { return v_.size(); }
  bool empty() const { return v_.empty(); }
  std::size_t capacity() const { return v_.capacity(); }
  IdRange<I> ids() const { return IdRange<I>(v_.size()); }

  auto begin() { return v_.begin(); }
  auto end() { return v_.end(); }
  auto begin() const { return v_.begin(); }
  auto end() const { return v_.end(); }

 private:
  std::vector<T> v_;
};

}  // namespace situate::planning
