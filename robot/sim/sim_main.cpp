// situate-sim: the simulated Golem-III as its own process, speaking only Cyclone DDS
// (schemas/robot.idl, QoS in robot/dds/core/wire.hpp). It runs the in-process SimWorld (the true
// world, seeded outcomes, injected failures) behind the robot's side of the DDS topics:
// commands in, results out, status on every change, a heartbeat every 100 ms from its own
// thread (so a long command never silences it). SIGINT/SIGTERM stop it cleanly: it says
// "stopping" in its status and deletes its participant, so commanders see it gone at once.
//
//   situate-sim --world FILE [--domain FILE] [--seed N] [--fail grasp|navigation|camera[:N] ...]
//               [--time-scale X] [--obstacle PLACE|any[:MS]]
//               [--dds-domain N] [--partition NAME] [--dds-profile situate|ros2]
//               [--camera-dump DIR] [--name NAME] [--at PLACE] [--shared-truth FILE]
//
// --name NAME: the robot's name, its body in the world and (unless --partition says otherwise)
// its partition; default golem. --shared-truth FILE: the world's truth is shared with the other
// robots of a fleet through FILE (robot/sim/truth.hpp), each robot its own situate-sim: what
// one takes no other finds. The first robot makes FILE from --world; the others, and a robot
// restarted, find it there (its body where it was left, holding what it held).
//
// --time-scale X: a move takes the domain's travel time (distance x time_per_distance) times X
// seconds (default 1; 0: moves arrive at once). Face, speech, status and heartbeats go on
// during a move; the emergency stop (situate/safety) and obstacles stop it at once, through
// the robot's coordinator (robot/coordinator.hpp). --obstacle puts an obstacle on the way to
// PLACE (any: every way) at start, for MS milliseconds (at most a day; without MS, or 0: until
// a control "obstacle" with arg2 "clear" on situate/sim/control removes it).
//
// --seed N switches the world to seeded outcomes with seed N. --fail injects failures at start:
// the next N (default 1) grasps, moves or searches fail (kNotGrasped, kNavigationFailed,
// kNothingSeen; a camera fault is a blind frame). Run-time faults arrive on situate/sim/control
// (see robot.idl). --camera-dump DIR writes every rendered camera frame there as a PNG.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "logging/logging.hpp"
#include "robot/dds/core/dds_log.hpp"
#include "robot/dds/core/dds_robot.hpp"
#include "robot/dds/core/entity.hpp"
#include "robot/dds/core/loopback.hpp"
#include "robot/dds/core/signal_stop.hpp"
#include "robot/sim/sim_node.hpp"
#include "robot/sim/truth.hpp"
#include "robot/sim/world.hpp"
#include "robot/vision/sim_camera.hpp"
#include "schemas/command_line.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/limits.hpp"

namespace {

using namespace situate;
using namespace situate::dds;

struct Flags {
  std::string world, domain, partition, camera_dump, log_level = "info", dds_profile = "situate",
                                                     ros2_distro = "jazzy", ros2_namespace,
                                                     name = sim::kDefaultRobot, shared_truth;
  std::vector<std::string> ros2_remap;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> fails;
  std::uint32_t dds_domain = 0;
  double time_scale = 1.0;
  std::optional<std::string> obstacle;  // PLACE|any[:MS]
  std::string at;                       // where it starts when its body is new ("": the world's)
};

int usage(const std::string& why) {
  spdlog::error("{} (try --help)", why);
  return 2;
}

std::optional<std::uint64_t> to_uint(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 18)
    return std::nullopt;
  return std::stoull(s);
}

// Parses the flags; returns an exit code when the program must stop (-1: go on).
int parse(int argc, char** argv, Flags& f) {
  CLI::App app{
      "The simulated Golem-III as its own process, speaking only Cyclone DDS (schemas/robot.idl).",
      "situate-sim"};
  command_line_defaults(app);
  app.add_option("--world", f.world, "the true world (robot/sim/worlds/*.json)")
      ->required()
      ->type_name("FILE");
  app.add_option("--domain", f.domain, "the domain (default: the shipped supermarket)")
      ->type_name("FILE");
  app.add_option("--seed", f.seed,
                 "seeded outcomes with this seed (default: every move and grasp succeeds)");
  app.add_option("--fail", f.fails, "failures at start: the next N grasps, moves or searches fail")
      ->type_name("grasp|navigation|camera[:N]")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--time-scale", f.time_scale,
                 "a move takes the domain's travel time x this, in seconds (0: at once)")
      ->check(number_from_zero_to(limits::kMaxTimeScale))
      ->capture_default_str();
  app.add_option(
         "--obstacle", f.obstacle,
         "an obstacle on the way to PLACE (any: every way), for MS ms (none: until cleared)")
      ->type_name("PLACE|any[:MS]");
  app.add_option("--dds-domain", f.dds_domain, "the DDS domain id")
      ->check(whole_number_within(limits::kDdsDomain))
      ->capture_default_str();
  app.add_option("--name", f.name, "the robot's name: its body in the world, its partition")
      ->check(not_empty())
      ->capture_default_str();
  app.add_option("--partition", f.partition,
                 "the DDS partition the robot's topics are in (default: its name)")
      ->check(not_empty());
  app.add_option("--at", f.at,
                 "where the robot starts (default: where the world file says, else the "
                 "domain's home); a robot already in a shared truth stays where it is")
      ->type_name("PLACE");
  app.add_option("--shared-truth", f.shared_truth,
                 "share the world's truth with a fleet's other robots through FILE (made from "
                 "--world when it does not exist)")
      ->type_name("FILE");
  app.add_option("--dds-profile", f.dds_profile,
                 "how the robot's endpoints go on DDS: situate (its own topics in the partition) "
                 "or ros2 (ROS 2's names and types in the namespace /<partition>; docs/ros2.md)")
      ->check(CLI::IsMember({"situate", "ros2"}))
      ->type_name("situate|ros2")
      ->capture_default_str();
  app.add_option("--ros2-distro", f.ros2_distro,
                 "with ros2: the ROS 2 distribution whose Nav2 it is (its NavigateToPose result: "
                 "humble std_msgs/Empty, iron error_code, jazzy error_code and error_msg)")
      ->check(CLI::IsMember({"humble", "iron", "jazzy"}))
      ->type_name("humble|iron|jazzy")
      ->capture_default_str();
  app.add_option("--ros2-namespace", f.ros2_namespace,
                 "with ros2: the robot's ROS namespace (default /<partition>; / the root; "
                 "/site/floor2/golem)")
      ->check(CLI::Validator(
          [](const std::string& ns) {
            return ns.empty() || is_ros2_namespace(ns) ? std::string()
                                                       : "'" + ns + "' is not a ROS namespace";
          },
          "NS"))
      ->type_name("NS");
  app.add_option("--ros2-remap", f.ros2_remap,
                 "with ros2: a remapping of one of its names, FROM:=TO (diagnostics:=/diagnostics)")
      ->check(CLI::Validator(
          [](const std::string& rule) {
            return parse_ros2_remap(rule) ? std::string()
                                          : "'" + rule + "' is not FROM:=TO of the profile's names";
          },
          "FROM:=TO"))
      ->type_name("FROM:=TO")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--camera-dump", f.camera_dump, "write every rendered camera frame there as a PNG")
      ->type_name("DIR");
  app.add_option("--log-level", f.log_level,
                 "trace, debug, info, warn, error, critical or off; SITUATE_LOG_LEVEL overrides it")
      ->capture_default_str();
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (!logging::set_level(f.log_level))
    return usage("--log-level must be one of " + std::string(logging::level_names()));
  if (f.partition.empty()) f.partition = f.name;
  if (f.domain.empty()) {
    // The shipped supermarket domain: beside the executable's tree, else the source tree.
    f.domain = find_shipped_file("inference/domains/supermarket/domain.json");
    if (f.domain.empty()) return usage("the supermarket domain was not found; give --domain FILE");
  }
  return -1;
}

// "grasp", "navigation:3", "camera" -> an injection.
bool inject_flag(sim::SimWorld& w, const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  int times = 1;
  if (colon != std::string::npos) {
    auto n = to_uint(spec.substr(colon + 1));
    if (!n || *n == 0 || *n > 1000000) return false;
    times = static_cast<int>(*n);
  }
  if (kind == "grasp")
    w.inject("grasp", FailureKind::kNotGrasped, times);
  else if (kind == "navigation")
    w.inject("move", FailureKind::kNavigationFailed, times);
  else if (kind == "camera")
    w.inject("search", FailureKind::kNothingSeen, times);
  else
    return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  logging::init("situate-sim");
  Flags flags;
  if (const int rc = parse(argc, argv, flags); rc >= 0) return rc;
  logging::set_style({.timestamps = true});  // it runs: its lines carry the time

  auto domain = load_domain_file(flags.domain);
  if (!domain) {
    spdlog::error("{}", domain.error().str());
    return 2;
  }
  auto spec = sim::load_world_file(flags.world, *domain);
  if (!spec) {
    spdlog::error("{}", spec.error().str());
    return 2;
  }
  if (!flags.at.empty()) {
    if (!domain->location(flags.at)) return usage("--at: unknown place '" + flags.at + "'");
    spec->robots_at[flags.name] = flags.at;
  }
  if (flags.seed) {
    spec->seeded_outcomes = true;
    spec->seed = *flags.seed;
  }
  // One robot's world of its own, or the truth a fleet shares.
  std::shared_ptr<sim::TruthHost> truth;
  if (flags.shared_truth.empty()) {
    truth = std::make_shared<sim::LocalTruth>(sim::initial_truth(*domain, *spec));
  } else {
    auto file = sim::TruthFile::open(flags.shared_truth, sim::initial_truth(*domain, *spec));
    if (!file) {
      spdlog::error("{}", file.error().str());
      return 2;
    }
    truth = std::move(file).value();
  }
  // The simulated Golem-III sees through its camera: rendered frames, recognized (robot/vision).
  sim::SimWorld world(*domain, std::move(spec).value(), std::move(truth), flags.name,
                      vision::rendering_camera(*domain));
  if (!flags.camera_dump.empty()) world.dump_frames(flags.camera_dump);
  for (const auto& f : flags.fails)
    if (!inject_flag(world, f))
      return usage("--fail takes grasp, navigation or camera, optionally :N");

  std::string obstacle_way;
  std::chrono::milliseconds obstacle_stays{0};
  if (flags.obstacle) {
    const auto colon = flags.obstacle->find(':');
    obstacle_way = flags.obstacle->substr(0, colon);
    if (colon != std::string::npos) {
      auto ms = to_uint(flags.obstacle->substr(colon + 1));
      if (!ms || *ms > 86400000) return usage("--obstacle takes PLACE|any[:MS], MS 0..86400000");
      obstacle_stays = std::chrono::milliseconds(*ms);
    }
    if (obstacle_way == "any")
      obstacle_way.clear();
    else if (!domain->location(obstacle_way))
      return usage("--obstacle: unknown place '" + obstacle_way +
                   "' (a place of the domain, or any)");
  }

  const std::string uri = ensure_loopback_config();
  if (uri.empty()) {
    spdlog::error("CYCLONEDDS_URI is unset and deploy/cyclonedds-loopback.xml was not found");
    return 2;
  }

  dds::route_cyclone_log();
  const std::atomic<bool>& stop = stop_on_signals();
  try {
    sim::SimNodeOptions options;
    options.time_scale = flags.time_scale;
    options.profile = parse_dds_profile(flags.dds_profile).value_or(DdsProfile::kSituate);
    options.ros2_distro = parse_ros2_distro(flags.ros2_distro).value_or(Ros2Distro::kJazzy);
    options.ros2_names = {flags.ros2_namespace, flags.ros2_remap};
    sim::SimNode node(world, *domain, flags.dds_domain, flags.partition, options);
    if (flags.obstacle) node.obstacle(obstacle_way, obstacle_stays);
    spdlog::info("robot '{}' on DDS domain {}, partition {}, profile {}{} ({}){}", flags.name,
                 flags.dds_domain, flags.partition, flags.dds_profile,
                 options.profile == DdsProfile::kRos2 ? " (" + flags.ros2_distro + ")" : "", uri,
                 flags.shared_truth.empty() ? "" : ", truth shared in " + flags.shared_truth);
    node.run(stop);
  } catch (const std::exception& e) {  // DdsError, or no DDS configuration
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::info("stopped");
  return 0;
}
