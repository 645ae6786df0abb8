#pragma once
// The simulator's DDS node: the robot's side of schemas/robot.idl around a SimWorld, what
// situate-sim runs and what the in-process DDS tests run (library situate_sim). It builds on
// the DDS layer (robot/dds/core); the DDS layer knows nothing of it. It takes commands off their
// topics, executes them on the world (a domain's own skills through SimWorld::skill), writes each
// result with the command's id, republishes the status after every change, turns what people said
// in the world into speech in, and beats every kHeartbeatPeriod from its own thread, so a long
// command never silences it.
//
// Motion goes through the robot's coordinator (robot/coordinator.hpp, the autonomous reactive
// systems): a move takes the domain's travel time x time_scale seconds, during which the face,
// speech, status and heartbeat keep flowing and other commands wait their turn; the emergency
// stop (situate/safety) and obstacles (situate/sim/control "obstacle", or obstacle() here) stop
// it at once, and its result is written when it arrives or is stopped.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "robot/dds/core/profile.hpp"
#include "robot/sim/world.hpp"

namespace situate::sim {

struct SimNodeOptions {
  // A move takes SimWorld::travel_time() x this, in seconds; 0: it arrives at once.
  double time_scale = 0.0;
  // How the robot's endpoints go on DDS (robot/dds/core/profile.hpp).
  dds::DdsProfile profile = dds::DdsProfile::kSituate;
  // With ros2: the ROS 2 distribution whose Nav2 it is (its NavigateToPose result's layout).
  dds::Ros2Distro ros2_distro = dds::Ros2Distro::kJazzy;
  // With ros2: its namespace and remappings (robot/dds/core/profile.hpp); by default /<robot>.
  dds::Ros2Names ros2_names{};
};

class SimNode {
 public:
  // Opens a participant on `dds_domain` (after ensure_loopback_config()) with the robot's
  // endpoints in options.profile: every topic in partition `robot` (situate) or in the ROS
  // namespace /<robot> (ros2). Throws DdsError when DDS refuses, std::runtime_error when no DDS
  // configuration can be found. `world` and `domain` must outlive it.
  SimNode(SimWorld& world, const Domain& domain, std::uint32_t dds_domain, const std::string& robot,
          const SimNodeOptions& options = {});
  ~SimNode();  // stops and joins the threads; the robot disappears from DDS at once
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  // Serves commands until `stop` becomes true (checked every 50 ms); publishes "stopping" then.
  void run(const std::atomic<bool>& stop);
  // The same on a thread of its own, until the destructor.
  void start();
  // An obstacle on the way to `way` ("": every way) for `stays` (0: until cleared); a move
  // under way on it stops at once. clear_obstacle() removes it. Any thread.
  void obstacle(const std::string& way, std::chrono::milliseconds stays);
  void clear_obstacle();
  // Tests: stop or resume the heartbeat while still serving (a robot that hangs).
  void set_heartbeat(bool on) { beating_.store(on); }
  // The world is served from the node's thread; hold this lock to touch it from another
  // (hear, inject, put, or read its log) while the node runs.
  std::unique_lock<std::mutex> lock_world() { return std::unique_lock(world_mu_); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::mutex world_mu_;
  std::atomic<bool> beating_{true};
  std::atomic<bool> stop_{false};
  std::thread beat_, serve_;
};

}  // namespace situate::sim
