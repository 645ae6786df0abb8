#pragma once
// The ros2 profile's node (robot/dds/ros2/ros2_profile.cpp): what one end of the bridge is to ROS
// 2, its namespace, its one publisher and subscriber (ROS 2 uses no partition), and a topic's
// writer or reader on them. Its actions (ros2_action_ends.hpp) and plain topics
// (ros2_topic_boxes.hpp) are made of these.
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"

namespace situate::dds::ros2 {

using RosTime = builtin_interfaces_msg_dds__Time_;

// The time now as ROS 2 stamps a message (builtin_interfaces/Time, the system clock).
inline RosTime ros_now() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
}

// The node's one publisher and subscriber: ROS 2 uses no partition. Its endpoints' names are
// `names`' (the robot's namespace, remapped).
struct Node {
  const Participant& participant;
  std::string robot;
  Ros2Resolver names;
  std::map<std::string, PlacePose> places;
  Ros2Distro distro;  // whose Nav2 (its NavigateToPose result's layout)
  Publisher pub;
  Subscriber sub;
  explicit Node(const EndpointPlace& w)
      : participant(w.participant),
        robot(w.robot),
        names(w.robot, w.ros2_names),
        places(w.places),
        distro(w.distro),
        pub(w.participant, Qos()),
        sub(w.participant, Qos()) {}
};
using NodePtr = std::shared_ptr<Node>;

template <class R>
struct RosWriter {
  Topic<R> topic;
  Writer<R> writer;
  RosWriter(const Node& n, const std::string& name, const Qos& qos)
      : topic(n.participant, name, qos), writer(n.pub, topic, qos) {}
  std::uint32_t matched() const { return writer.matched(); }
};
template <class R>
struct RosReader {
  Topic<R> topic;
  Reader<R> reader;
  RosReader(const Node& n, const std::string& name, const Qos& qos,
            const Listener* listener = nullptr)
      : topic(n.participant, name, qos), reader(n.sub, topic, qos, listener) {}
  std::uint32_t matched() const { return reader.matched(); }
};

}  // namespace situate::dds::ros2
