#include "robot/dds/core/profile.hpp"

#include <cctype>

namespace situate::dds {

std::string to_string(DdsProfile p) {
  return p == DdsProfile::kRos2 ? "ros2" : "situate";
}

std::optional<DdsProfile> parse_dds_profile(std::string_view name) {
  if (name == "situate") return DdsProfile::kSituate;
  if (name == "ros2") return DdsProfile::kRos2;
  return std::nullopt;
}

std::string to_string(Ros2Distro d) {
  switch (d) {
    case Ros2Distro::kHumble:
      return "humble";
    case Ros2Distro::kIron:
      return "iron";
    case Ros2Distro::kJazzy:
      break;
  }
  return "jazzy";
}

std::optional<Ros2Distro> parse_ros2_distro(std::string_view name) {
  if (name == "humble") return Ros2Distro::kHumble;
  if (name == "iron") return Ros2Distro::kIron;
  if (name == "jazzy") return Ros2Distro::kJazzy;
  return std::nullopt;
}

std::string ros2_namespace(const std::string& robot) {
  std::string token;
  for (const char c : robot)
    token += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  if (token.empty() || std::isdigit(static_cast<unsigned char>(token.front()))) token = "_" + token;
  return "/" + token;
}

}  // namespace situate::dds
