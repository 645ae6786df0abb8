#include "storage/event_json.hpp"

namespace situate {

using nlohmann::json;

json event_payload(const SituationEvent& e) {
  return {{"task", e.task},
          {"situation", e.situation},
          {"kind", to_string(e.kind)},
          {"depth", e.depth},
          {"reason", e.reason}};
}

json event_payload(const EmotionChange& e) {
  return {{"from", to_string(e.from)},
          {"to", to_string(e.to)},
          {"intensity", e.intensity},
          {"reason", e.reason},
          {"gesture", e.gesture}};
}

json event_payload(const CycleEvent& e) {
  json diagnosis = json::array(), decision = json::array(), plan = json::array();
  for (const auto& a : e.result.diagnosis.best.actions) diagnosis.push_back(a.action.str());
  for (const auto& g : e.result.decision.chosen) decision.push_back(g.action.str());
  for (const auto& s : e.result.planning.plan.steps) plan.push_back(s.label);
  return {{"number", e.number},   {"task", e.task},      {"situation", e.situation},
          {"trigger", e.trigger}, {"ok", e.result.ok()}, {"diagnosis", diagnosis},
          {"decision", decision}, {"plan", plan},        {"microseconds", e.result.microseconds()}};
}

json event_payload(const HelpEvent& e) {
  json j = {{"request_id", e.request.id},       {"task", e.request.task},
            {"situation", e.request.situation}, {"question", e.request.question.str()},
            {"reason", e.request.reason},       {"answered", e.answered}};
  if (e.answered) j["answer"] = e.answer.str();
  return j;
}

json event_payload(const OrderEvent& e) {
  return {{"order_id", e.order_id.str()},
          {"content", e.content.str()},
          {"status", e.status},
          {"reason", e.reason}};
}

json event_payload(const RobotEvent& e) {
  return {{"command", e.command}, {"failure", to_string(e.failure)}, {"detail", e.detail}};
}

}  // namespace situate
