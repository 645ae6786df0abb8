#pragma once
// The dialogue manager's events as JSON: the payloads the events table stores and the
// WebSocket stream can push. `type` is the CONTRACT's event type (emotion, situation, cycle,
// order, help, robot). The cycle payload is a summary; the cycle row holds the trees.
#include <nlohmann/json.hpp>
#include <string>

#include "inference/task/event_sink.hpp"

namespace situate {

nlohmann::json event_payload(const SituationEvent& e);
nlohmann::json event_payload(const EmotionChange& e);
nlohmann::json event_payload(const CycleEvent& e);  // without the trees
nlohmann::json event_payload(const HelpEvent& e);
nlohmann::json event_payload(const OrderEvent& e);
nlohmann::json event_payload(const RobotEvent& e);

inline const char* event_type(const SituationEvent&) {
  return "situation";
}
inline const char* event_type(const EmotionChange&) {
  return "emotion";
}
inline const char* event_type(const CycleEvent&) {
  return "cycle";
}
inline const char* event_type(const HelpEvent&) {
  return "help";
}
inline const char* event_type(const OrderEvent&) {
  return "order";
}
inline const char* event_type(const RobotEvent&) {
  return "robot";
}

}  // namespace situate
