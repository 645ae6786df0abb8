#pragma once
// The ros2 profile's plain topics (robot/dds/ros2/ros2_profile.cpp): each Situate message that goes
// on a topic of its own, converted to its ROS 2 type (write_*: build it and write it) and back
// (take_*: call `each` on what it means). The names and QoS are in ros2_wire.hpp.
//   face              hri_msgs/Expression (expression: the emotion's name among hri_msgs'
//                     constants, arousal: its intensity)
//   speech out        std_msgs/String
//   speech in         situate_msgs/SpeechIn
//   heartbeat         diagnostic_msgs/DiagnosticArray (ros2::kHeartbeatStatus)
//   status, emergency stop, sim control and truth: situate_msgs/RobotStatus, SafetyCommand,
//                     SimControl, SimTruth, which mirror Situate's own field by field
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <optional>
#include <string>
#include <string_view>

#include "inference/emotion.hpp"
#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"

namespace situate::dds::ros2 {

using Expression = hri_msgs_msg_dds__Expression_;
using RosString = std_msgs_msg_dds__String_;
using Diagnostics = diagnostic_msgs_msg_dds__DiagnosticArray_;
using RosStatus = situate_msgs_msg_dds__RobotStatus_;
using RosSpeechIn = situate_msgs_msg_dds__SpeechIn_;
using RosSafety = situate_msgs_msg_dds__SafetyCommand_;
using RosControl = situate_msgs_msg_dds__SimControl_;
using RosTruth = situate_msgs_msg_dds__SimTruth_;

// hri_msgs/Expression's name of an emotion: NEUTRAL "neutral", HAPPY "happy", SURPRISED
// "surprised", SAD "sad", ANGRY "angry", SCARED "scared" (Situate's surprise and fear); and the
// emotion an expression names (none for the others of hri_msgs, such as "disgusted").
std::string expression_of(Emotion e);
std::optional<Emotion> emotion_of_expression(std::string_view expression);

// An expression taken is a static face of command 0, neutral when it names no Situate emotion.
dds_return_t write_face(const situate_wire_FaceCommand& f, const Writer<Expression>& w);
void take_face(const Expression& e, const dds_sample_info_t& info,
               const Inbox<situate_wire_FaceCommand>::Each& each);

// Speech out taken is of command 0.
dds_return_t write_speech_out(const situate_wire_SpeechOut& s, const Writer<RosString>& w);
void take_speech_out(const RosString& r, const dds_sample_info_t& info,
                     const Inbox<situate_wire_SpeechOut>::Each& each);

dds_return_t write_speech_in(const situate_wire_SpeechIn& s, const Writer<RosSpeechIn>& w);
void take_speech_in(const RosSpeechIn& r, const dds_sample_info_t& info,
                    const Inbox<situate_wire_SpeechIn>::Each& each);

// A DiagnosticArray is taken as the heartbeats of robot `robot` among its statuses (a robot's
// diagnostics may carry others, and a /diagnostics remapped to be shared other robots'): a status
// whose hardware_id is `robot`, named "heartbeat" or "<node>: heartbeat" (as diagnostic_updater
// names its tasks).
dds_return_t write_heartbeat(const situate_wire_Heartbeat& h, const Writer<Diagnostics>& w);
void take_heartbeat(const std::string& robot, const Diagnostics& d, const dds_sample_info_t& info,
                    const Inbox<situate_wire_Heartbeat>::Each& each);

dds_return_t write_status(const situate_wire_RobotStatus& s, const Writer<RosStatus>& w);
void take_status(const RosStatus& r, const dds_sample_info_t& info,
                 const Inbox<situate_wire_RobotStatus>::Each& each);

dds_return_t write_safety(const situate_wire_SafetyCommand& c, const Writer<RosSafety>& w);
void take_safety(const RosSafety& r, const dds_sample_info_t& info,
                 const Inbox<situate_wire_SafetyCommand>::Each& each);

dds_return_t write_truth(const situate_wire_SimTruth& t, const Writer<RosTruth>& w);
void take_truth(const RosTruth& r, const dds_sample_info_t& info,
                const Inbox<situate_wire_SimTruth>::Each& each);

// Sim control goes only to the robot (the commander has no outbox of it).
void take_control(const RosControl& r, const dds_sample_info_t& info,
                  const Inbox<situate_wire_SimControl>::Each& each);

}  // namespace situate::dds::ros2
