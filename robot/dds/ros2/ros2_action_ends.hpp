#pragma once
// One ROS 2 action's endpoints, described once for both of its ends: the commander's action
// client (ros2_action_client.hpp) and the robot's action server (ros2_action_server.hpp) open
// theirs from here, so that the two always agree. As ROS 2 maps an action <name> (ros2_wire.hpp):
//   send_goal, get_result,    the services <name>/_action/<service>: requests on
//   cancel_goal               rq<ns>/<name>/_action/<service>Request, replies on
//                             rr<ns>/<name>/_action/<service>Reply, ROS 2's default QoS with the
//                             end's id in USER_DATA (service_qos)
//   feedback                  the topic rt<ns>/<name>/_action/feedback, ROS 2's default QoS
//   status                    the topic rt<ns>/<name>/_action/status, latched (keep last 1)
// The client writes the services' requests and reads their replies, the feedback and the
// status; the server reads the requests and writes the rest. A request's header is its client's
// GUID (the instance handle of its request writer, as rmw_cyclonedds_cpp's) and a sequence
// number, and its reply carries the same: so the client matches a reply to its request.
//
// An action A names its DDS types (ros2_actions.hpp): SendGoalRequest, SendGoalResponse,
// GetResultRequest, GetResultResponse and FeedbackMessage; cancel_goal and status are
// action_msgs' for every action.
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>

#include "robot/dds/ros2/ros2_node.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"

namespace situate::dds::ros2 {

using Uuid = unique_identifier_msgs_msg_dds__UUID_;
using CancelRequest = action_msgs_srv_dds__CancelGoal_Request_;
using CancelResponse = action_msgs_srv_dds__CancelGoal_Response_;
using GoalStatusArray = action_msgs_msg_dds__GoalStatusArray_;

// A command's id travels in its goal's UUID: the first 8 bytes, little endian (the robot side
// hands it on as the command id); the last 8 are the client's `salt`, so that two clients'
// goals of the same command id differ.
Uuid uuid_of(std::uint64_t command_id, std::uint64_t salt);
std::uint64_t command_id_of(const Uuid& u);

enum class End { kClient, kServer };

// ROS 2's default QoS with the USER_DATA of a new client (End::kClient: "clientid=<id>;") or
// service ("serviceid=<id>;") of participant `p`, as rmw_cyclonedds_cpp's: an id of its own, made
// of the participant's GUID prefix and a counter. A service replies only once its reply writer
// has matched the reply reader of the client that asked (ros2_action_server.hpp).
Qos service_qos(End end, const Participant& p);

// What end `At` has of a topic that end `Writes` writes: a writer there, a reader elsewhere.
template <End Writes, End At, class R>
using TopicEnd = std::conditional_t<Writes == At, RosWriter<R>, RosReader<R>>;

// One service of an action at end `At`: the client writes the requests, the server the replies.
// Each of an action's services is a client or a service of its own, with its own id (its QoS),
// as rclcpp_action's.
template <End At, class Request, class Reply>
struct ServiceEnds {
  Qos qos;
  TopicEnd<End::kClient, At, Request> requests;
  TopicEnd<End::kServer, At, Reply> replies;
  // `service`: its fully qualified name ("/golem/navigate_to_pose/_action/send_goal").
  ServiceEnds(const Node& n, const std::string& service)
      : qos(service_qos(At, n.participant)),
        requests(n, request_topic(service), qos),
        replies(n, reply_topic(service), qos) {}
  // True when both topics are matched with the other end.
  bool matched() const { return requests.matched() > 0 && replies.matched() > 0; }
};

// An action's three services and two topics at end `At`; `action` one of ros2::name's (in the
// node's namespace, remapped).
template <End At, class A>
struct ActionEnds {
  ServiceEnds<At, typename A::SendGoalRequest, typename A::SendGoalResponse> send_goal;
  ServiceEnds<At, typename A::GetResultRequest, typename A::GetResultResponse> get_result;
  ServiceEnds<At, CancelRequest, CancelResponse> cancel_goal;
  TopicEnd<End::kServer, At, typename A::FeedbackMessage> feedback;
  TopicEnd<End::kServer, At, GoalStatusArray> status;
  ActionEnds(const Node& n, const std::string& action)
      : send_goal(n, action_service(n.names.resolve(action), "send_goal")),
        get_result(n, action_service(n.names.resolve(action), "get_result")),
        cancel_goal(n, action_service(n.names.resolve(action), "cancel_goal")),
        feedback(n, topic(n.names.resolve(action) + "/_action/feedback"), default_qos()),
        status(n, topic(n.names.resolve(action) + "/_action/status"), latched_qos()) {}
};

// A reply to request `q`: its header (the client's GUID and the request's sequence number).
template <class Reply, class Request>
Reply reply_to(const Request& q) {
  Reply r{};
  r.client_guid = q.client_guid;
  r.sequence_number = q.sequence_number;
  return r;
}

// Writes a GetResult reply for one request (client GUID, sequence number).
template <class Res>
using ResultReply =
    std::function<dds_return_t(const Writer<Res>&, std::uint64_t guid, std::int64_t seq)>;

}  // namespace situate::dds::ros2
