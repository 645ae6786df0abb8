// The ros2 profile (robot/dds/core/profile.hpp; names, types and QoS in ros2_wire.hpp): Situate's
// messages converted to and from ROS 2 interfaces. Its endpoints are assembled here:
//   navigation goal/result       Nav2's NavigateToPose action (the goal a PoseStamped in "map")
//   perception, grasp/release,   situate_msgs' Perceive, Manipulate and Skill actions
//   a domain's skill               (conversions: ros2_actions.hpp), an action client at the
//                                  commander (ros2_action_client.hpp), an action server at the
//                                  robot (ros2_action_server.hpp)
//   face, speech out and in,     plain topics (conversions: ros2_topics.hpp; outboxes and
//   heartbeat, status,             inboxes: ros2_topic_boxes.hpp)
//   emergency stop, sim control
//   and truth
// all on one node (ros2_node.hpp). A command's id travels in its goal's UUID (the first 8 bytes,
// little endian): the robot side hands it on as the command id, and the commander matches replies
// by request (the header's client GUID and sequence number), as an rclcpp action client does
// (ros2_action_ends.hpp). Face and speech out are plain topics, with no reply in ROS 2: the
// commander acknowledges them itself once written.
#include <memory>

#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/ros2/ros2_action_client.hpp"
#include "robot/dds/ros2/ros2_action_server.hpp"
#include "robot/dds/ros2/ros2_actions.hpp"
#include "robot/dds/ros2/ros2_node.hpp"
#include "robot/dds/ros2/ros2_topic_boxes.hpp"
#include "robot/dds/ros2/ros2_topics.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"

namespace situate::dds {

namespace {

using namespace ros2;

// Action `name` (traits A) at the commander (Side ActionClient: goals out, results in) or at the
// robot (ActionServer: goals in, results out): one object is both endpoints.
template <template <class> class Side, class A, class Goals, class Results>
void open_action(const NodePtr& n, const char* name, Goals& goals, Results& results) {
  auto action = std::make_shared<Side<A>>(n, name);
  goals = action;
  results = action;
}

// The four actions at the commander (Side ActionClient, E CommanderEndpoints) or at the robot
// (ActionServer, RobotEndpoints), whose endpoints have the same names.
// Navigation speaks the robot's ROS 2 distribution (Nav2's result differs between them).
template <template <class> class Side, class E>
void open_actions(const NodePtr& n, E& e) {
  switch (n->distro) {
    case Ros2Distro::kHumble:
      open_action<Side, Navigation<Ros2Distro::kHumble>>(n, name::kNavigateToPose,
                                                         e.navigation_goals, e.navigation_results);
      break;
    case Ros2Distro::kIron:
      open_action<Side, Navigation<Ros2Distro::kIron>>(n, name::kNavigateToPose, e.navigation_goals,
                                                       e.navigation_results);
      break;
    case Ros2Distro::kJazzy:
      open_action<Side, Navigation<Ros2Distro::kJazzy>>(n, name::kNavigateToPose,
                                                        e.navigation_goals, e.navigation_results);
      break;
  }
  open_action<Side, Perception>(n, name::kPerceive, e.perception_requests, e.perception_results);
  open_action<Side, Manipulation>(n, name::kManipulate, e.manipulation_commands,
                                  e.manipulation_results);
  open_action<Side, Skill>(n, name::kSkill, e.skill_commands, e.skill_results);
}

}  // namespace

CommanderEndpoints open_ros2_commander(const EndpointPlace& where, const Listener& heartbeat,
                                       const Listener& status) {
  auto n = std::make_shared<Node>(where);
  CommanderEndpoints e;
  open_actions<ActionClient>(n, e);
  auto acks = std::make_shared<LocalAcks>();
  e.acks = acks;
  e.faces = out<situate_wire_FaceCommand, Expression>(n, name::kFace, default_qos(),
                                                      acknowledged(acks, write_face));
  e.speech_out = out<situate_wire_SpeechOut, RosString>(n, name::kSay, default_qos(),
                                                        acknowledged(acks, write_speech_out));
  e.speech_in = in<situate_wire_SpeechIn, RosSpeechIn>(
      n, name::kHeard, Qos().reliable().volatile_durability().keep_last(64), take_speech_in);
  e.heartbeats = in<situate_wire_Heartbeat, Diagnostics>(
      n, name::kDiagnostics, sensor_reader_qos(),
      [robot = n->robot](const Diagnostics& d, const dds_sample_info_t& info,
                         const Inbox<situate_wire_Heartbeat>::Each& each) {
        take_heartbeat(robot, d, info, each);
      },
      &heartbeat);
  e.status = in<situate_wire_RobotStatus, RosStatus>(n, name::kStatus, latched_qos(), take_status,
                                                     &status);
  e.truth = in<situate_wire_SimTruth, RosTruth>(n, name::kSimTruth, latched_qos(), take_truth);
  e.safety =
      out<situate_wire_SafetyCommand, RosSafety>(n, name::kSafety, latched_qos(), write_safety);
  return e;
}

RobotEndpoints open_ros2_robot(const EndpointPlace& where) {
  auto n = std::make_shared<Node>(where);
  RobotEndpoints e;
  open_actions<ActionServer>(n, e);
  e.acks = std::make_shared<NoAcks>();
  e.faces = in<situate_wire_FaceCommand, Expression>(n, name::kFace, default_qos(), take_face);
  e.speech_out =
      in<situate_wire_SpeechOut, RosString>(n, name::kSay, default_qos(), take_speech_out);
  e.speech_in =
      out<situate_wire_SpeechIn, RosSpeechIn>(n, name::kHeard, default_qos(), write_speech_in);
  e.heartbeats = out<situate_wire_Heartbeat, Diagnostics>(n, name::kDiagnostics, default_qos(),
                                                          write_heartbeat);
  e.status =
      out<situate_wire_RobotStatus, RosStatus>(n, name::kStatus, latched_qos(), write_status);
  e.truth = out<situate_wire_SimTruth, RosTruth>(n, name::kSimTruth, latched_qos(), write_truth);
  e.safety =
      in<situate_wire_SafetyCommand, RosSafety>(n, name::kSafety, latched_qos(), take_safety);
  e.control =
      in<situate_wire_SimControl, RosControl>(n, name::kSimControl, default_qos(), take_control);
  return e;
}

}  // namespace situate::dds
