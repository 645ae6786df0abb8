#include "robot/dds/core/profile.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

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

namespace {

bool is_token(std::string_view t) {
  if (t.empty() || std::isdigit(static_cast<unsigned char>(t.front()))) return false;
  return std::all_of(t.begin(), t.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}
// Tokens separated by single slashes ("a", "a/b"), none empty.
bool is_relative_name(std::string_view n) {
  for (;;) {
    const auto slash = n.find('/');
    if (!is_token(n.substr(0, slash))) return false;
    if (slash == std::string_view::npos) return true;
    n.remove_prefix(slash + 1);
  }
}

}  // namespace

bool is_ros2_namespace(std::string_view ns) {
  return ns == "/" || (ns.size() > 1 && ns.front() == '/' && is_relative_name(ns.substr(1)));
}

std::optional<std::pair<std::string, std::string>> parse_ros2_remap(std::string_view rule) {
  const auto at = rule.find(":=");
  if (at == std::string_view::npos) return std::nullopt;
  const std::string_view from = rule.substr(0, at), to = rule.substr(at + 2);
  const bool known = std::any_of(ros2::kNames.begin(), ros2::kNames.end(),
                                 [&](const char* n) { return from == n; });
  const bool name =
      to.size() > 1 && to.front() == '/' ? is_relative_name(to.substr(1)) : is_relative_name(to);
  if (!known || !name) return std::nullopt;
  return std::pair{std::string(from), std::string(to)};
}

Ros2Resolver::Ros2Resolver(const std::string& robot, const Ros2Names& names) {
  if (names.ns.empty())
    ns_ = ros2_namespace(robot);
  else if (!is_ros2_namespace(names.ns))
    throw std::invalid_argument("'" + names.ns + "' is not a ROS 2 namespace");
  else
    ns_ = names.ns == "/" ? "" : names.ns;
  for (const std::string& rule : names.remap) {
    auto r = parse_ros2_remap(rule);
    if (!r)
      throw std::invalid_argument("'" + rule +
                                  "' is not a remapping NAME:=TO of the profile's names");
    remap_[r->first] = r->second;
  }
}

std::string Ros2Resolver::resolve(const std::string& name) const {
  const auto it = remap_.find(name);
  const std::string& to = it == remap_.end() ? name : it->second;
  return to.front() == '/' ? to : ns_ + "/" + to;
}

}  // namespace situate::dds
