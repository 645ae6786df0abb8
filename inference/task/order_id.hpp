#pragma once
// Which order an input starts and an order event is about, as one typed value from the order's
// acceptance to its end: the number the server's store gave it (an order placed through the
// API), a label the robot's own side gave it (an order a robot heard by itself: its speech
// recogniser's id, a test script's "order-1"), or none (the input is not an order). A label is
// never taken for a stored number, even when it reads as one.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace situate {

class OrderId {
 public:
  OrderId() = default;  // none
  // A label as the robot's side gave it ("" is none). Implicit: robots and scripts name orders
  // in words.
  // NOLINTNEXTLINE(google-explicit-constructor,hicpp-explicit-conversions)
  OrderId(std::string label) : label_(std::move(label)) {}
  // NOLINTNEXTLINE(google-explicit-constructor,hicpp-explicit-conversions)
  OrderId(const char* label) : OrderId(std::string(label)) {}
  // An order the store recorded under `number` (> 0).
  static OrderId stored(std::int64_t number) {
    OrderId o;
    o.number_ = number;
    return o;
  }

  bool empty() const { return number_ <= 0 && label_.empty(); }
  // The store's number, for an order the store recorded; nullopt otherwise.
  std::optional<std::int64_t> number() const {
    if (number_ > 0) return number_;
    return std::nullopt;
  }
  // As the events and the stream show it: "12", "order-1", "" for none.
  std::string str() const { return number_ > 0 ? std::to_string(number_) : label_; }
  friend bool operator==(const OrderId&, const OrderId&) = default;

 private:
  // One of the two at most: a stored number (> 0) or a label (non-empty).
  std::int64_t number_ = 0;
  std::string label_;
};

}  // namespace situate
