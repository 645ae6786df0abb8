#pragma once
// Open lists: the order in which the search driver expands nodes (inference/planning/search.hpp).
#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/ids.hpp"

namespace situate::planning {

// An open list decides the order of expansion; the driver is the same for all.
class OpenList {
 public:
  virtual ~OpenList() = default;
  virtual void push(NodeId node, Cost f) = 0;
  virtual NodeId pop() = 0;  // precondition: !empty()
  virtual bool empty() const = 0;
  virtual std::size_t size() const = 0;
  virtual void for_each(const std::function<void(NodeId)>& f) const = 0;  // any order
  // The least key in the list, in O(1), where the order has keys (best-first: f); none for
  // the orders that ignore them, or when empty.
  virtual std::optional<Cost> least_key() const { return std::nullopt; }
};

class FifoOpenList final : public OpenList {
 public:
  void push(NodeId n, Cost) override { q_.push_back(n); }
  NodeId pop() override {
    const auto n = q_.front();
    q_.pop_front();
    return n;
  }
  bool empty() const override { return q_.empty(); }
  std::size_t size() const override { return q_.size(); }
  void for_each(const std::function<void(NodeId)>& f) const override {
    for (auto n : q_) f(n);
  }

 private:
  std::deque<NodeId> q_;
};

class LifoOpenList final : public OpenList {
 public:
  void push(NodeId n, Cost) override { pending_.push_back(n); }
  // Children are pushed in bag order; pop the first-pushed of the newest batch first so that
  // depth-first search visits them in bag order.
  NodeId pop() override {
    flush();
    const auto n = s_.back();
    s_.pop_back();
    return n;
  }
  bool empty() const override { return s_.empty() && pending_.empty(); }
  std::size_t size() const override { return s_.size() + pending_.size(); }
  void for_each(const std::function<void(NodeId)>& f) const override {
    for (auto n : s_) f(n);
    for (auto n : pending_) f(n);
  }

 private:
  void flush() {
    s_.insert(s_.end(), pending_.rbegin(), pending_.rend());
    pending_.clear();
  }
  std::vector<NodeId> s_, pending_;
};

// A binary heap in a vector (std::push_heap), so that its entries can be read for a bound.
class BestFirstOpenList final : public OpenList {
 public:
  void push(NodeId n, Cost f) override {
    q_.push_back(Entry{f, seq_++, n});
    std::push_heap(q_.begin(), q_.end());
  }
  NodeId pop() override {
    std::pop_heap(q_.begin(), q_.end());
    const auto n = q_.back().node;
    q_.pop_back();
    return n;
  }
  bool empty() const override { return q_.empty(); }
  std::size_t size() const override { return q_.size(); }
  void for_each(const std::function<void(NodeId)>& f) const override {
    for (const auto& e : q_) f(e.node);
  }
  std::optional<Cost> least_key() const override {
    if (q_.empty()) return std::nullopt;
    return q_.front().f;
  }

 private:
  struct Entry {
    Cost f;
    std::uint64_t seq;  // ties: first pushed first
    NodeId node;
    bool operator<(const Entry& o) const { return f != o.f ? f > o.f : seq > o.seq; }
  };
  std::vector<Entry> q_;
  std::uint64_t seq_ = 0;
};

enum class OpenOrder { kFifo, kLifo, kBestFirst };

inline std::unique_ptr<OpenList> make_open_list(OpenOrder order) {
  switch (order) {
    case OpenOrder::kFifo:
      return std::make_unique<FifoOpenList>();
    case OpenOrder::kLifo:
      return std::make_unique<LifoOpenList>();
    case OpenOrder::kBestFirst:
      break;
  }
  return std::make_unique<BestFirstOpenList>();
}

}  // namespace situate::planning
