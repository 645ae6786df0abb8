#pragma once
// The order being served: the input that started it, and each change of its status reported
// to the event sink (delivered and failed end it). Which arc changes it is the task's.
#include <string>
#include <utility>

#include "inference/task/event_sink.hpp"
#include "inference/task/robot_port.hpp"

namespace situate {

class CurrentOrder {
 public:
  explicit CurrentOrder(EventSink& sink) : sink_(sink) {}

  // What was heard is what is served now (order_id empty when it is no order).
  void heard(InputEvent e) { current_ = std::move(e); }
  const InputEvent& current() const { return current_; }
  // The order is now `status` (an arc's order: in_progress, delivered, failed...), reported
  // with `reason`; delivered and failed end it.
  void update(const std::string& status, std::string reason);
  // Nothing expected what was heard: an order fails with `reason` (reported), and is over.
  void not_understood(std::string reason);

 private:
  EventSink& sink_;
  InputEvent current_;
};

}  // namespace situate
