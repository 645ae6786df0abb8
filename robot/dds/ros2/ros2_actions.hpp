#pragma once
// The ros2 profile's actions (robot/dds/ros2/ros2_profile.cpp): each of Situate's commands that has
// a result goes as a ROS 2 action, converted by these.
//   navigation goal/result       Nav2's NavigateToPose (the goal a PoseStamped in "map"), its
//                                  result as the robot's ROS 2 distribution has it
//   perception, grasp/release,   situate_msgs' Perceive, Manipulate and Skill
//   a domain's skill
// An action's traits A name its Situate command and result (Command, Outcome), its DDS types
// (SendGoalRequest, SendGoalResponse, GetResultRequest, GetResultResponse, FeedbackMessage) and
// convert:
//   fill_goal(const Command&, SendGoalRequest&)           the commander's goal
//   outcome(id, const GetResultResponse&, each)           the result as Situate's
//   rejected(id, each)                                    a goal the robot rejected
//   command(const SendGoalRequest&, const Node&, each)    the goal as Situate's; false: reject
//   status_of(const Outcome&)                             the GoalStatus the result ends it in
//   reply(const Outcome&, status) -> ResultReply          the result, owned until asked for
// The action client (ros2_action_client.hpp) and server (ros2_action_server.hpp) run them.
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <cstdint>
#include <functional>

#include "robot/dds/ros2/ros2_action_ends.hpp"
#include "robot/dds/ros2/ros2_node.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"

namespace situate::dds::ros2 {

// What a conversion calls on what a message means (the value lives only during the call).
template <class T>
using OnEach = std::function<void(const T&)>;

// What every action's traits have after its Command and Outcome: its DDS types, named after the
// prefix P that idlc gives them (P_SendGoal_Request_, ...), and its conversions (defined in
// ros2_actions.cpp).
#define SITUATE_ROS2_ACTION_CONVERSIONS                                                           \
  static void fill_goal(const Command& c, SendGoalRequest& q);                                    \
  static void outcome(std::uint64_t id, const GetResultResponse& r, const OnEach<Outcome>& each); \
  static void rejected(std::uint64_t id, const OnEach<Outcome>& each);                            \
  static bool command(const SendGoalRequest& q, const Node& n, const OnEach<Command>& each);      \
  static int status_of(const Outcome& o);                                                         \
  static ResultReply<GetResultResponse> reply(const Outcome& o, int status)
#define SITUATE_ROS2_ACTION_TRAITS(P)                \
  using SendGoalRequest = P##_SendGoal_Request_;     \
  using SendGoalResponse = P##_SendGoal_Response_;   \
  using GetResultRequest = P##_GetResult_Request_;   \
  using GetResultResponse = P##_GetResult_Response_; \
  using FeedbackMessage = P##_FeedbackMessage_;      \
  SITUATE_ROS2_ACTION_CONVERSIONS

// Nav2's NavigateToPose of ROS 2 distribution D. A goal carries a pose, not a place: the robot
// side takes the goal as the place at its pose on the robot's map (within 1 cm), and rejects a
// goal at no place. Only the result differs between distributions (NavigateToPoseReply): where
// it carries nothing (Humble) the goal's status alone says how the move ended, and where it has
// no message (Humble, Iron) an aborted move's detail is made of the status and the error code.
template <Ros2Distro D>
struct Navigation {
  using Command = situate_wire_NavigationGoal;
  using Outcome = situate_wire_NavigationResult;
  using SendGoalRequest = nav2_msgs_action_dds__NavigateToPose_SendGoal_Request_;
  using SendGoalResponse = nav2_msgs_action_dds__NavigateToPose_SendGoal_Response_;
  using GetResultRequest = nav2_msgs_action_dds__NavigateToPose_GetResult_Request_;
  using GetResultResponse = NavigateToPoseReply<D>;
  using FeedbackMessage = nav2_msgs_action_dds__NavigateToPose_FeedbackMessage_;
  SITUATE_ROS2_ACTION_CONVERSIONS;
};
extern template struct Navigation<Ros2Distro::kHumble>;
extern template struct Navigation<Ros2Distro::kIron>;
extern template struct Navigation<Ros2Distro::kJazzy>;

// situate_msgs' Perceive.
struct Perception {
  using Command = situate_wire_PerceptionRequest;
  using Outcome = situate_wire_PerceptionResult;
  SITUATE_ROS2_ACTION_TRAITS(situate_msgs_action_dds__Perceive);
};

// situate_msgs' Manipulate: a grasp or a release.
struct Manipulation {
  using Command = situate_wire_ManipulationCommand;
  using Outcome = situate_wire_ManipulationResult;
  SITUATE_ROS2_ACTION_TRAITS(situate_msgs_action_dds__Manipulate);
};

// situate_msgs' Skill: a domain's own skill.
struct Skill {
  using Command = situate_wire_SkillCommand;
  using Outcome = situate_wire_SkillResult;
  SITUATE_ROS2_ACTION_TRAITS(situate_msgs_action_dds__Skill);
};

#undef SITUATE_ROS2_ACTION_TRAITS
#undef SITUATE_ROS2_ACTION_CONVERSIONS

}  // namespace situate::dds::ros2
