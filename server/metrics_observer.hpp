#pragma once
// The metrics' observer of the events: emotions, cycles (how many, how long, answered or not)
// and order statuses (server/metrics.hpp).
#include "inference/emotion.hpp"
#include "inference/task/event_fan_out.hpp"
#include "server/metrics.hpp"

namespace situate::server {

class MetricsObserver final : public EventObserver {
 public:
  explicit MetricsObserver(Metrics& metrics) : metrics_(metrics) {}  // outlives the observer

  void on_emotion(const EmotionChange& e) override { metrics_.on_emotion(to_string(e.to)); }
  void on_cycle(const CycleEvent& e) override {
    metrics_.on_cycle(e.result.ok(), e.result.microseconds() / 1e6);
  }
  void on_order(const OrderEvent& e) override { metrics_.on_order(e.status); }

 private:
  Metrics& metrics_;
};

}  // namespace situate::server
