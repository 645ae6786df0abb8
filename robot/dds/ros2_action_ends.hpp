#pragma once
// One ROS 2 action's endpoints, what both of its ends use: the commander's action client
// (ros2_action_client.hpp) and the robot's action server (ros2_action_server.hpp). As ROS 2 maps
// an action <name> (ros2_wire.hpp): the services <name>/_action/send_goal, get_result and
// cancel_goal, and the topics <name>/_action/feedback and status.
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <cstdint>
#include <functional>
#include <string>

#include "robot/dds/ros2_node.hpp"
#include "robot/dds/ros2_wire.hpp"

namespace situate::dds::ros2 {

using Uuid = unique_identifier_msgs_msg_dds__UUID_;

// A command's id travels in its goal's UUID: the first 8 bytes, little endian (the robot side
// hands it on as the command id); the last 8 are the client's `salt`, so that two clients'
// goals of the same command id differ.
Uuid uuid_of(std::uint64_t command_id, std::uint64_t salt);
std::uint64_t command_id_of(const Uuid& u);

// rmw_cyclonedds_cpp's id of a service or a client (get_unique_csid, csid_to_string): the
// participant's GUID prefix and a counter (big endian), in hex, "a1.2.f3...". A client's request
// writer and reply reader carry "clientid=<id>;" in their USER_DATA, a service's request reader
// and reply writer "serviceid=<id>;": a service then replies only once its reply writer has
// matched the reply reader of the client that asked.
std::string service_id(const Participant& p);

// Writes a GetResult reply for one request (client GUID, sequence number).
template <class Res>
using ResultReply =
    std::function<dds_return_t(const Writer<Res>&, std::uint64_t guid, std::int64_t seq)>;

struct ActionTopics {
  std::string send_goal, get_result, cancel, feedback, status;
  ActionTopics(const Node& n, const std::string& action) {
    send_goal = action_service(action, "send_goal");
    get_result = action_service(action, "get_result");
    cancel = action_service(action, "cancel_goal");
    feedback = action_topic(n.ns, action, "feedback");
    status = action_topic(n.ns, action, "status");
  }
};

}  // namespace situate::dds::ros2
