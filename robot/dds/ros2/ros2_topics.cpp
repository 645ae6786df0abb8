// The ros2 profile's plain topics (ros2_topics.hpp): Situate's messages as their ROS 2 types and
// back.
#include "robot/dds/ros2/ros2_topics.hpp"

#include <array>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "robot/dds/ros2/ros2_node.hpp"

namespace situate::dds::ros2 {

namespace {

std::string value_of(const diagnostic_msgs_msg_dds__DiagnosticStatus_& s, const char* key) {
  for (std::uint32_t i = 0; i < s.values._length; ++i)
    if (from_wire(s.values._buffer[i].key) == key) return from_wire(s.values._buffer[i].value);
  return "";
}
std::uint64_t number(const std::string& s) {
  try {
    return s.empty() ? 0 : std::stoull(s);
  } catch (const std::exception&) {
    return 0;
  }
}

// A RobotStatus as the other one (Situate's and situate_msgs' have the same fields), its arms in
// `arms`.
template <class To, class Arm, class From>
To copied_status(const From& s, std::vector<Arm>& arms) {
  for (std::uint32_t i = 0; i < s.arms._length; ++i)
    arms.push_back({s.arms._buffer[i].arm, s.arms._buffer[i].holding});
  To r{};
  r.robot = s.robot;
  r.at = s.at;
  r.arms._length = r.arms._maximum = static_cast<std::uint32_t>(arms.size());
  r.arms._buffer = arms.data();
  r.state = s.state;
  r.busy_command_id = s.busy_command_id;
  r.destination = s.destination;
  r.reactive = s.reactive;
  r.reactive_detail = s.reactive_detail;
  return r;
}

}  // namespace

std::string expression_of(Emotion e) {
  switch (e) {
    case Emotion::kSurprise:
      return "surprised";
    case Emotion::kFear:
      return "scared";
    case Emotion::kNeutral:
    case Emotion::kHappy:
    case Emotion::kSad:
    case Emotion::kAngry:
      break;
  }
  return to_string(e);  // neutral, happy, sad, angry: hri_msgs' names too
}
std::optional<Emotion> emotion_of_expression(std::string_view expression) {
  if (expression == "surprised") return Emotion::kSurprise;
  if (expression == "scared") return Emotion::kFear;
  const auto e = parse_emotion(expression);
  // Situate's own names of these two are not hri_msgs'.
  if (!e || *e == Emotion::kSurprise || *e == Emotion::kFear) return std::nullopt;
  return e;
}

dds_return_t write_face(const situate_wire_FaceCommand& f, const Writer<Expression>& w) {
  const std::string name = expression_of(from_wire(f.emotion));
  Expression e{};
  e.header.stamp = ros_now();
  e.header.frame_id = wire_str("");
  e.expression = wire_str(name);
  e.arousal = static_cast<float>(f.intensity);
  e.confidence = 1.0F;
  return w.write(e);
}
void take_face(const Expression& e, const dds_sample_info_t& info,
               const Inbox<situate_wire_FaceCommand>::Each& each) {
  const auto emotion = emotion_of_expression(from_wire(e.expression));
  situate_wire_FaceCommand f{0, to_wire(emotion.value_or(Emotion::kNeutral)), e.arousal,
                             situate_wire_GESTURE_STATIC};
  each(f, info);
}

dds_return_t write_speech_out(const situate_wire_SpeechOut& s, const Writer<RosString>& w) {
  RosString r{s.text};
  return w.write(r);
}
void take_speech_out(const RosString& r, const dds_sample_info_t& info,
                     const Inbox<situate_wire_SpeechOut>::Each& each) {
  situate_wire_SpeechOut s{0, r.data};
  each(s, info);
}

dds_return_t write_speech_in(const situate_wire_SpeechIn& s, const Writer<RosSpeechIn>& w) {
  RosSpeechIn r{s.utterance_id, s.transcript, s.meaning, s.order_id, s.confidence};
  return w.write(r);
}
void take_speech_in(const RosSpeechIn& r, const dds_sample_info_t& info,
                    const Inbox<situate_wire_SpeechIn>::Each& each) {
  situate_wire_SpeechIn s{r.utterance_id, r.transcript, r.meaning, r.order_id, r.confidence};
  each(s, info);
}

dds_return_t write_heartbeat(const situate_wire_Heartbeat& h, const Writer<Diagnostics>& w) {
  const std::string seq = std::to_string(h.seq), period = std::to_string(h.period_ms),
                    stamp = std::to_string(h.stamp_ns);
  std::array<diagnostic_msgs_msg_dds__KeyValue_, 3> values{
      {{wire_str("seq"), wire_str(seq)},
       {wire_str("period_ms"), wire_str(period)},
       {wire_str("stamp_ns"), wire_str(stamp)}}};
  diagnostic_msgs_msg_dds__DiagnosticStatus_ s{};
  s.level = 0;  // OK
  s.name = wire_str(kHeartbeatStatus);
  s.message = wire_str("alive");
  s.hardware_id = h.robot;
  s.values._length = s.values._maximum = static_cast<std::uint32_t>(values.size());
  s.values._buffer = values.data();
  Diagnostics d{};
  d.header.stamp = ros_now();
  d.header.frame_id = wire_str("");
  d.status._length = d.status._maximum = 1;
  d.status._buffer = &s;
  return w.write(d);
}
void take_heartbeat(const std::string& robot, const Diagnostics& d, const dds_sample_info_t& info,
                    const Inbox<situate_wire_Heartbeat>::Each& each) {
  static const std::string kTask = std::string(": ") + kHeartbeatStatus;
  for (std::uint32_t i = 0; i < d.status._length; ++i) {
    const auto& s = d.status._buffer[i];
    const std::string name = from_wire(s.name);
    const bool heartbeat = name == kHeartbeatStatus ||
                           (name.size() > kTask.size() &&
                            name.compare(name.size() - kTask.size(), kTask.size(), kTask) == 0);
    if (!heartbeat || from_wire(s.hardware_id) != robot) continue;
    situate_wire_Heartbeat h{s.hardware_id, number(value_of(s, "seq")),
                             static_cast<std::int64_t>(number(value_of(s, "stamp_ns"))),
                             static_cast<std::uint32_t>(number(value_of(s, "period_ms")))};
    each(h, info);
  }
}

// situate_msgs' messages that mirror Situate's own field by field.
dds_return_t write_status(const situate_wire_RobotStatus& s, const Writer<RosStatus>& w) {
  std::vector<situate_msgs_msg_dds__ArmState_> arms;
  return w.write(copied_status<RosStatus>(s, arms));
}
void take_status(const RosStatus& r, const dds_sample_info_t& info,
                 const Inbox<situate_wire_RobotStatus>::Each& each) {
  std::vector<situate_wire_ArmState> arms;
  each(copied_status<situate_wire_RobotStatus>(r, arms), info);
}

dds_return_t write_safety(const situate_wire_SafetyCommand& c, const Writer<RosSafety>& w) {
  RosSafety r{c.emergency_stop, c.source, c.reason};
  return w.write(r);
}
void take_safety(const RosSafety& r, const dds_sample_info_t& info,
                 const Inbox<situate_wire_SafetyCommand>::Each& each) {
  situate_wire_SafetyCommand c{r.emergency_stop, r.source, r.reason};
  each(c, info);
}

dds_return_t write_truth(const situate_wire_SimTruth& t, const Writer<RosTruth>& w) {
  RosTruth r{t.robot, t.contents_json, t.facts_json, t.handed_over_json};
  return w.write(r);
}
void take_truth(const RosTruth& r, const dds_sample_info_t& info,
                const Inbox<situate_wire_SimTruth>::Each& each) {
  situate_wire_SimTruth t{r.robot, r.contents_json, r.facts_json, r.handed_over_json};
  each(t, info);
}

void take_control(const RosControl& r, const dds_sample_info_t& info,
                  const Inbox<situate_wire_SimControl>::Each& each) {
  situate_wire_SimControl c{r.verb, r.arg, r.arg2, r.arg3, r.times};
  each(c, info);
}

}  // namespace situate::dds::ros2
