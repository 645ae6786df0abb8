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
#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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

namespace ros2 {
// The names of the robot's topics, services and actions relative to its namespace (remappable:
// parse_ros2_remap).
namespace name {
inline constexpr const char* kNavigateToPose = "navigate_to_pose";  // Nav2's action
inline constexpr const char* kPerceive = "perceive";                // situate_msgs/action/Perceive
inline constexpr const char* kManipulate = "manipulate";       // situate_msgs/action/Manipulate
inline constexpr const char* kSkill = "skill";                 // situate_msgs/action/Skill
inline constexpr const char* kFace = "robot_face/expression";  // hri_msgs/Expression
inline constexpr const char* kSay = "speech/say";              // std_msgs/String
inline constexpr const char* kHeard = "speech/heard";          // situate_msgs/SpeechIn
inline constexpr const char* kDiagnostics = "diagnostics";     // diagnostic_msgs/DiagnosticArray
inline constexpr const char* kStatus = "robot_status";         // situate_msgs/RobotStatus
inline constexpr const char* kSafety = "emergency_stop";       // situate_msgs/SafetyCommand
inline constexpr const char* kSimControl = "sim/control";      // situate_msgs/SimControl
inline constexpr const char* kSimTruth = "sim/truth";          // situate_msgs/SimTruth
}  // namespace name
inline constexpr std::array<const char*, 12> kNames = {
    name::kNavigateToPose, name::kPerceive, name::kManipulate, name::kSkill,
    name::kFace,           name::kSay,      name::kHeard,      name::kDiagnostics,
    name::kStatus,         name::kSafety,   name::kSimControl, name::kSimTruth};
}  // namespace ros2

// A ROS 2 robot's names as its nodes see them: its namespace and the remappings of the profile's
// names, as `--ros-args -r from:=to` gives them to a node.
struct Ros2Names {
  // The robot's namespace: "" the robot's name as one (ros2_namespace()), "/" the root (where a
  // stock single-robot Nav2 runs), or absolute ("/site/floor2/golem").
  std::string ns;
  // from:=to (parse_ros2_remap).
  std::vector<std::string> remap;
};

// True for "/" and an absolute namespace of ROS name tokens ("/site/floor2/golem"; a token is
// letters, digits and underscores, not starting with a digit).
bool is_ros2_namespace(std::string_view ns);
// A remapping "from:=to": `from` one of ros2::kNames, `to` a ROS name, relative to the robot's
// namespace ("status") or absolute ("/diagnostics"). nullopt when it is not one.
std::optional<std::pair<std::string, std::string>> parse_ros2_remap(std::string_view rule);

// The fully qualified ROS names of robot `robot`'s endpoints. Throws std::invalid_argument on a
// namespace or remapping that is not one.
class Ros2Resolver {
 public:
  Ros2Resolver(const std::string& robot, const Ros2Names& names);
  // The namespace, "" for the root.
  const std::string& ns() const { return ns_; }
  // The fully qualified name of the profile's `name` ("/golem/diagnostics"), remapped.
  std::string resolve(const std::string& name) const;

 private:
  std::string ns_;
  std::map<std::string, std::string> remap_;
};

}  // namespace situate::dds
