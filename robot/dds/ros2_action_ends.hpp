#pragma once
// One ROS 2 action's endpoints, what both of its ends use: the commander's action client and the
// robot's action server (ros2_profile.cpp). As ROS 2 maps an action <name> (ros2_wire.hpp): the
// services <name>/_action/send_goal, get_result and cancel_goal, and the topics
// <name>/_action/feedback and status.
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <cstdint>
#include <functional>

#include "robot/dds/ros2_wire.hpp"

namespace situate::dds::ros2 {

using Uuid = unique_identifier_msgs_msg_dds__UUID_;

// A command's id travels in its goal's UUID: the first 8 bytes, little endian (the robot side
// hands it on as the command id); the last 8 are the client's `salt`, so that two clients'
// goals of the same command id differ.
Uuid uuid_of(std::uint64_t command_id, std::uint64_t salt);
std::uint64_t command_id_of(const Uuid& u);

// Writes a GetResult reply for one request (client GUID, sequence number).
template <class Res>
using ResultReply =
    std::function<dds_return_t(const Writer<Res>&, std::uint64_t guid, std::int64_t seq)>;

}  // namespace situate::dds::ros2
