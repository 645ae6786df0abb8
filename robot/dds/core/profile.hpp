#pragma once
// A DDS profile: how the bridge's messages (Situate's wire types, schemas/robot.idl) are put on
// DDS. Both ends of the bridge (DdsRobot, the commander; SimNode, the robot) run one logic over
// the endpoints a profile gives them (robot/dds/core/endpoints.hpp) and never learn which profile
// it is:
//   situate  Situate's own topics (situate/...), types (situate::wire::*) and QoS (wire.hpp),
//            every topic of a robot in the DDS partition named after it. The default.
//   ros2     ROS 2's mapping of names to DDS, so that ROS 2 nodes on the same domain meet the
//            bridge: topics rt/<namespace>/<name>, services and actions on rq/.../rr/...
//            topics with rmw_cyclonedds_cpp's request header, types <package>::msg::dds_::<T>_
//            (Nav2's NavigateToPose, geometry_msgs, diagnostic_msgs, hri_msgs, std_msgs, and
//            situate_msgs where ROS 2 has no standard), no partition: the robot is told apart
//            by its ROS namespace, /<robot>. See docs/ros2.md and robot/dds/ros2/ros2_profile.cpp.
#include <optional>
#include <string>
#include <string_view>

namespace situate::dds {

enum class DdsProfile { kSituate, kRos2 };

// "situate" | "ros2".
std::string to_string(DdsProfile p);
std::optional<DdsProfile> parse_dds_profile(std::string_view name);
// The names parse_dds_profile knows, for messages: "situate, ros2".
inline constexpr const char* kDdsProfileNames = "situate, ros2";

// The ROS 2 distribution a ros2-profile robot runs: the standard interfaces are the same on each,
// Nav2's NavigateToPose result is not (Humble: std_msgs/Empty; Iron: uint16 error_code; Jazzy and
// later: error_code and string error_msg), and a reply in another layout is dropped by DDS. The
// default is Jazzy.
enum class Ros2Distro { kHumble, kIron, kJazzy };

// "humble" | "iron" | "jazzy".
std::string to_string(Ros2Distro d);
std::optional<Ros2Distro> parse_ros2_distro(std::string_view name);
// The names parse_ros2_distro knows, for messages: "humble, iron, jazzy".
inline constexpr const char* kRos2DistroNames = "humble, iron, jazzy";

// The ROS 2 namespace of robot `name` ("golem" -> "/golem"): a ROS name token allows only
// letters, digits and underscores and may not start with a digit, so any other character
// becomes '_' ("sim-42" -> "/sim_42") and a leading digit gets a '_' before it.
std::string ros2_namespace(const std::string& robot);

}  // namespace situate::dds
