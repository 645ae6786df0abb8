#include "server/stream_publisher.hpp"

#include <utility>

#include "schemas/json_io.hpp"
#include "server/metrics.hpp"
#include "server/stream_hub.hpp"
#include "storage/event_json.hpp"
#include "storage/row.hpp"

namespace situate::server {

using nlohmann::json;

StreamPublisher::StreamPublisher(StreamHub& hub, Metrics* metrics, RunId run_id, HelpNote help_note,
                                 std::string robot)
    : hub_(hub),
      metrics_(metrics),
      run_id_(std::move(run_id)),
      help_note_(std::move(help_note)),
      robot_(std::move(robot)) {}

void StreamPublisher::publish(const char* type, json payload) {
  json e = {{"type", type},
            {"time_ms", now_ms()},
            {"run_id", run_id_ ? run_id_() : 0},
            {"payload", std::move(payload)}};
  if (!robot_.empty()) e["robot"] = robot_;
  hub_.publish(dump_text(e));  // what the robot heard may not be UTF-8
  if (metrics_) metrics_->on_event(type);
}

void StreamPublisher::on_situation(const SituationEvent& e) {
  publish("situation", event_payload(e));
}
void StreamPublisher::on_emotion(const EmotionChange& e) {
  publish("emotion", event_payload(e));
}
void StreamPublisher::on_cycle(const CycleEvent& e) {
  publish("cycle", event_payload(e));
}
void StreamPublisher::on_help(const HelpEvent& e) {
  json payload = event_payload(e);
  if (help_note_) help_note_(e, payload);
  publish("help", std::move(payload));
}
void StreamPublisher::on_order(const OrderEvent& e) {
  publish("order", event_payload(e));
}
void StreamPublisher::on_robot(const RobotEvent& e) {
  publish("robot", event_payload(e));
}

}  // namespace situate::server
