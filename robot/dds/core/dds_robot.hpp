#pragma once
// The RobotPort over Cyclone DDS: the commander side of schemas/robot.idl. It speaks to
// whatever robot publishes in its partition on its domain (the real Golem-III, or
// situate-sim) and never learns which.
//
// Contract, on top of RobotPort's:
// - Every command gets a fresh id (random high 32 bits per DdsRobot, a counter below), a
//   timeout (per kind, DdsRobotOptions) and exactly one result: the robot's, or a failure
//   made here. Results of other ids (a command that already timed out, another commander)
//   are dropped.
// - A lost robot is a failure, never a hang. The robot counts as lost when no heartbeat has
//   arrived for `lost_after`, or at once when DDS reports its heartbeat writer gone (clean
//   exit). A command waiting for its result checks every `poll`, so a caller sees a lost
//   robot at most lost_after + poll after the robot fell silent: 1.05 s with the defaults
//   (about `poll` after a clean exit). A command issued while the robot is lost or was never
//   seen waits at most `lost_after` for it to (re)appear, then fails.
// - A failure made here has kind kRobotLost and a detail starting "robot lost", or kind kOther
//   and a detail starting "timed out" (the robot is there but did not answer in time).
// - A result OUTCOME_STOPPED (the robot's reactive systems stopped or refused the command:
//   the emergency stop, an obstacle) is returned as kStopped, but only once the robot's status
//   shows its reactive systems at rest again, or `stopped_hold` has passed: a dialogue
//   manager that repeats a stopped command at once then repeats it at most once per
//   stopped_hold while the stop lasts, instead of spinning.
// - emergency_stop() reaches the robot at once (situate/safety), from any thread, whatever the
//   command in progress; the robot acts on it by itself.
// - skill() sends a domain's skill (situate/skill/command: its name, each argument as a term
//   string) and returns the robot's outcome with what it observed. Terms that come back
//   (a skill's observed facts, perception's facts) are parsed; a string that is not a ground
//   term is dropped and named in the result's detail, never taken as a fact.
// - listen() never blocks. Speech in with a meaning term is taken as it is; with only a
//   transcription it is interpreted (robot/interpretation.hpp) in the words of the domain
//   DdsRobotOptions::vocabulary when one is given: the terms it means come in, one input each;
//   words it does not know are never guessed at: the robot says the clarification question
//   (without waiting for its ack) and nothing comes in. Without a vocabulary the words come in
//   as utterance("...").
// - link(), status(), reactive() and emergency_stop() may be called from any thread.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "inference/task/robot_port.hpp"
#include "robot/dds/core/profile.hpp"
#include "robot/specification.hpp"
#include "schemas/limits.hpp"

namespace situate::dds {

// The largest DDS domain id every Situate program accepts (--dds-domain): Cyclone's default port
// mapping (7400 + 250 x domain + ...) leaves room for 0..230 on UDP's ports. From the one table
// of limits (schemas/limits.hpp), so that the server never passes its simulator a domain the
// simulator refuses.
inline constexpr std::uint32_t kMaxDomainId = static_cast<std::uint32_t>(limits::kDdsDomain.max);

struct DdsRobotOptions {
  std::uint32_t domain = 0;  // DDS domain id, 0..kMaxDomainId
  // How the bridge's messages go on DDS (robot/dds/core/profile.hpp): situate (the default) or
  // ros2.
  DdsProfile profile = DdsProfile::kSituate;
  // With ros2: the ROS 2 distribution of the robot's Nav2 (its NavigateToPose result's layout).
  Ros2Distro ros2_distro = Ros2Distro::kJazzy;
  // With ros2: the robot's namespace and remappings (profile.hpp); by default /<partition>.
  Ros2Names ros2_names{};
  // The robot's name: with situate its topics live in this partition, with ros2 in the ROS
  // namespace /<name> (ros2_namespace()).
  std::string partition = "golem";
  std::chrono::milliseconds lost_after{1000};
  std::chrono::milliseconds poll{50};
  std::chrono::milliseconds move_timeout{120000};
  std::chrono::milliseconds search_timeout{15000};
  std::chrono::milliseconds manipulation_timeout{30000};
  std::chrono::milliseconds skill_timeout{60000};
  std::chrono::milliseconds face_timeout{2000};
  std::chrono::milliseconds speech_timeout{20000};
  std::chrono::milliseconds stopped_hold{1000};
  // Interpretation of transcriptions (see listen()); must outlive the DdsRobot. Null: none.
  const Domain* vocabulary = nullptr;
  // Specification: each symbolic place's pose in the map frame (place_poses(domain)), sent
  // with every navigation goal; a place not listed goes with pose 0 and the robot's own map.
  std::map<std::string, PlacePose> places;
};

enum class RobotLink { kNeverSeen, kAlive, kLost };
std::string to_string(RobotLink l);

// The robot's latest published status.
struct RobotStatusView {
  std::string robot, at, state;
  std::vector<std::pair<std::string, std::string>> arms;  // arm, item held ("" free)
  std::string destination;                                // of the move under way ("" none)
  std::uint64_t busy_command_id = 0;
  // The robot's autonomous reactive systems: "", "emergency_stop", "obstacle"; and why.
  std::string reactive, reactive_detail;
};

class DdsRobot : public RobotPort {
 public:
  // Opens a participant on options.domain (after ensure_loopback_config()). Throws DdsError
  // when DDS refuses, std::runtime_error when no DDS configuration can be found,
  // std::invalid_argument on ROS names that are not (options.ros2_names).
  explicit DdsRobot(DdsRobotOptions options = {});
  ~DdsRobot() override;
  DdsRobot(const DdsRobot&) = delete;
  DdsRobot& operator=(const DdsRobot&) = delete;

  RobotResult move(const std::string& location) override;
  SearchResult search(const std::string& item) override;
  RobotResult grasp(const std::string& item) override;
  RobotResult release(const std::string& item) override;
  SkillResult skill(const std::string& name, const std::vector<Term>& args) override;
  RobotResult say(const std::string& text) override;
  RobotResult face(Emotion emotion, double intensity) override;
  ListenResult listen() override;
  // From the robot's latest status while it is alive, when that status is current: nullopt
  // while a move, grasp, release or skill of this commander is under way, when the robot wrote
  // its latest status before the result of the last of them (by the robot's own time stamps:
  // it could show the robot as it was before that command), while a move is under way (a
  // status then shows where it came from), and when it is lost or never seen. A change that
  // no command of this commander made (moved by hand, or by another commander) comes with a
  // new status, so it is always reported.
  std::optional<RobotWhereabouts> whereabouts() override;

  // The emergency stop (situate/safety): engaged, the robot stops a move under way at once
  // and refuses motion and manipulation (kStopped) until released. False when DDS refused
  // the write. `source` names who stopped it.
  bool emergency_stop(bool engage, const std::string& source = "situate-server",
                      const std::string& reason = "");
  // The robot's reactive state from its latest status ("" when none acts, or no status yet).
  std::string reactive() const;

  RobotLink link() const;
  // Time since the last heartbeat; nullopt when none has arrived.
  std::optional<std::chrono::milliseconds> silence() const;
  std::optional<RobotStatusView> status() const;
  // A simulator's true world as it last published it (a JSON object {location: [items]}),
  // nullopt for a real robot or before the first. Call from one thread at a time (either).
  std::optional<std::string> sim_truth();
  // The same publication's true facts (a JSON array of term strings, every true fact besides
  // items at places and the robot's place and arms; see SimTruth in schemas/robot.idl).
  std::optional<std::string> sim_truth_facts();
  // And what has left the world at a hand-over place (a JSON object {item: units}).
  std::optional<std::string> sim_truth_handed_over();
  // Blocks until the robot is alive and every command topic is matched both ways, or timeout.
  bool wait_for_robot(std::chrono::milliseconds timeout);
  const DdsRobotOptions& options() const { return options_; }

 private:
  struct Impl;
  DdsRobotOptions options_;
  std::unique_ptr<Impl> impl_;  // keeps the DDS C headers out of this header
};

}  // namespace situate::dds
