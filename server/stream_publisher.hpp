#pragma once
// The stream's observer of the events (GET /api/v1/stream): each event becomes the JSON the
// WebSocket subscribers take, {"type", "time_ms", "run_id", "payload"}, published on the hub
// and counted in the metrics (situate_events_total by type).
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "inference/task/event_sink.hpp"

namespace situate::server {

class Metrics;
class StreamHub;

class StreamPublisher final : public EventSink {
 public:
  // The run the events belong to, read as each is published.
  using RunId = std::function<std::int64_t()>;
  // What the application adds to a help event's payload (its id in the store, its timeout).
  using HelpNote = std::function<void(const HelpEvent&, nlohmann::json& payload)>;

  // `hub` and `metrics` (may be null) must outlive the publisher. `robot`: whose events these
  // are, in every message ("robot"), so a dashboard tells the fleet's robots apart.
  StreamPublisher(StreamHub& hub, Metrics* metrics, RunId run_id, HelpNote help_note = {},
                  std::string robot = "");

  // An event the application itself tells (an order accepted, failed at a reset).
  void publish(const char* type, nlohmann::json payload);

  void on_situation(const SituationEvent& e) override;
  void on_emotion(const EmotionChange& e) override;
  void on_cycle(const CycleEvent& e) override;
  void on_help(const HelpEvent& e) override;
  void on_order(const OrderEvent& e) override;
  void on_robot(const RobotEvent& e) override;

 private:
  StreamHub& hub_;
  Metrics* metrics_;
  RunId run_id_;
  HelpNote help_note_;
  std::string robot_;
};

}  // namespace situate::server
