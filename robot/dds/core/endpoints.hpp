#pragma once
// The bridge's endpoints as its two ends use them, whatever the profile
// (robot/dds/core/profile.hpp): each carries one of Situate's wire types (schemas/robot.idl). An
// Outbox writes samples of it, an Inbox takes them; the profile behind decides which DDS topics,
// types and QoS carry them (one topic each for situate; a ROS 2 action's services and topics, with
// the types converted, for ros2). DdsRobot (the commander) opens CommanderEndpoints, SimNode (the
// robot) RobotEndpoints: the same logic over either profile.
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "robot/dds/core/entity.hpp"
#include "robot/dds/core/profile.hpp"
#include "robot/dds/core/wire.hpp"
#include "robot/specification.hpp"

namespace situate::dds {

template <class T>
class Outbox {
 public:
  virtual ~Outbox() = default;
  // Writes `sample` (DDS keeps no pointer into it). Returns a DDS code (< 0: not written).
  virtual dds_return_t write(const T& sample) = 0;
  // True when every DDS endpoint that carries it is matched with the other end.
  virtual bool matched() const = 0;
  // The commander gave up on the command `command_id` (it timed out): a profile that can tell
  // the robot so does (ros2: the action's cancel_goal service); the situate profile cannot.
  virtual void give_up(std::uint64_t /*command_id*/) {}
};

template <class T>
class Inbox {
 public:
  using Each = std::function<void(const T&, const dds_sample_info_t&)>;
  virtual ~Inbox() = default;
  // Takes every waiting sample with data, in arrival order, calling `each` on it (the sample
  // lives only during the call). Returns how many DDS samples were taken.
  virtual std::size_t take_all(const Each& each) = 0;
  virtual bool matched() const = 0;
  // The DDS readers whose data this inbox takes: wait on these to wake when it may have some.
  virtual std::vector<dds_entity_t> readers() const = 0;

  // take_all with f(const T&) or f(const T&, const dds_sample_info_t&).
  template <class F>
  std::size_t take_each(F&& f) {
    return take_all([&f](const T& s, const dds_sample_info_t& info) {
      if constexpr (std::is_invocable_v<F&, const T&, const dds_sample_info_t&>)
        f(s, info);
      else
        f(s);
    });
  }
};

template <class T>
using OutboxPtr = std::shared_ptr<Outbox<T>>;
template <class T>
using InboxPtr = std::shared_ptr<Inbox<T>>;

// Where the endpoints go: the participant, the robot's name (the situate profile's partition,
// the ros2 profile's namespace), and the map's places (the ros2 robot side turns a goal pose back
// into the place at it; a NavigateToPose goal carries no place's name), and the ROS 2 distribution
// whose Nav2 the ros2 profile speaks to (or is), and the robot's ROS names (namespace, remappings).
struct EndpointPlace {
  const Participant& participant;
  std::string robot;
  std::map<std::string, PlacePose> places;
  Ros2Distro distro = Ros2Distro::kJazzy;
  Ros2Names ros2_names{};
};

// What the commander writes and takes. The heartbeat and status inboxes run `heartbeat` and
// `status` (listeners the commander owns) on DDS's threads.
struct CommanderEndpoints {
  OutboxPtr<situate_wire_NavigationGoal> navigation_goals;
  InboxPtr<situate_wire_NavigationResult> navigation_results;
  OutboxPtr<situate_wire_PerceptionRequest> perception_requests;
  InboxPtr<situate_wire_PerceptionResult> perception_results;
  OutboxPtr<situate_wire_ManipulationCommand> manipulation_commands;
  InboxPtr<situate_wire_ManipulationResult> manipulation_results;
  OutboxPtr<situate_wire_SkillCommand> skill_commands;
  InboxPtr<situate_wire_SkillResult> skill_results;
  OutboxPtr<situate_wire_FaceCommand> faces;
  OutboxPtr<situate_wire_SpeechOut> speech_out;
  InboxPtr<situate_wire_CommandAck> acks;
  InboxPtr<situate_wire_SpeechIn> speech_in;
  InboxPtr<situate_wire_Heartbeat> heartbeats;
  InboxPtr<situate_wire_RobotStatus> status;
  InboxPtr<situate_wire_SimTruth> truth;
  OutboxPtr<situate_wire_SafetyCommand> safety;
};

// What the robot takes and writes.
struct RobotEndpoints {
  InboxPtr<situate_wire_NavigationGoal> navigation_goals;
  OutboxPtr<situate_wire_NavigationResult> navigation_results;
  InboxPtr<situate_wire_PerceptionRequest> perception_requests;
  OutboxPtr<situate_wire_PerceptionResult> perception_results;
  InboxPtr<situate_wire_ManipulationCommand> manipulation_commands;
  OutboxPtr<situate_wire_ManipulationResult> manipulation_results;
  InboxPtr<situate_wire_SkillCommand> skill_commands;
  OutboxPtr<situate_wire_SkillResult> skill_results;
  InboxPtr<situate_wire_FaceCommand> faces;
  InboxPtr<situate_wire_SpeechOut> speech_out;
  OutboxPtr<situate_wire_CommandAck> acks;
  OutboxPtr<situate_wire_SpeechIn> speech_in;
  OutboxPtr<situate_wire_Heartbeat> heartbeats;
  OutboxPtr<situate_wire_RobotStatus> status;
  OutboxPtr<situate_wire_SimTruth> truth;
  InboxPtr<situate_wire_SafetyCommand> safety;
  InboxPtr<situate_wire_SimControl> control;
};

// Opens the endpoints of `profile`. Throws DdsError when DDS refuses one, std::invalid_argument on
// ROS names that are not (ros2).
CommanderEndpoints open_commander_endpoints(DdsProfile profile, const EndpointPlace& where,
                                            const Listener& heartbeat, const Listener& status);
RobotEndpoints open_robot_endpoints(DdsProfile profile, const EndpointPlace& where);

// The profiles' own openers (situate_profile.cpp, ros2_profile.cpp).
CommanderEndpoints open_situate_commander(const EndpointPlace& where, const Listener& heartbeat,
                                          const Listener& status);
RobotEndpoints open_situate_robot(const EndpointPlace& where);
CommanderEndpoints open_ros2_commander(const EndpointPlace& where, const Listener& heartbeat,
                                       const Listener& status);
RobotEndpoints open_ros2_robot(const EndpointPlace& where);

}  // namespace situate::dds
