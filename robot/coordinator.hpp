#pragma once
// Autonomous reactive systems (IOCA, the paper's Figure 5): below the dialogue manager, the
// coordinator owns the robot's motion and stops it at once, without waiting on anyone, when
// the emergency stop is engaged or an obstacle is on the way. What it did goes up as a
// stopped result with its reason (FailureKind::kStopped on the wire: OUTCOME_STOPPED) and as
// the robot's reactive state in its status (reactive(): "", "emergency_stop", "obstacle").
//
// - A move runs over time, from start() to its end; poll() ends it: arrived when its time is
//   up, stopped when a reactive system acts. A stopped move leaves the robot at the place it
//   came from: the world is symbolic (there is no place between two places), so the robot's
//   place and the world's truth stay what they were before the move.
// - While the emergency stop is engaged, every motion, manipulation and domain skill (sweep,
//   plug: they act on the world) is refused at once (refusal()); engaging it stops a running
//   move at once. Perception, the face and speech go on.
// - An obstacle lies on the way to one place, or on every way (""), until a time or until it
//   is cleared. A move on a blocked way is refused; an obstacle that appears on the way of a
//   running move stops it.
// The emergency stop wins over an obstacle in reactive(). Pure and single-threaded: the time is
// always passed in, so a real robot's bridge runs the same code as the simulator and tests.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace situate {

class Coordinator {
 public:
  using Clock = std::chrono::steady_clock;

  struct Motion {
    std::uint64_t command_id = 0;
    std::string from, to;
    Clock::time_point start, end;
  };
  // How a motion ended: arrived, or stopped with the reason (and which reactive system).
  struct Ended {
    Motion motion;
    bool arrived = false;
    std::string by;      // "" when arrived; "emergency_stop", "obstacle"
    std::string reason;  // "" when arrived
  };

  // The emergency stop: engaging it stops the running move (returned); releasing it lets
  // motion go on (nothing resumes by itself: the commander repeats what was stopped).
  std::optional<Ended> emergency_stop(bool engage, std::string source, Clock::time_point now);
  // An obstacle on the way to `way` ("" every way) until `until` (nullopt: until cleared).
  // Returns the running move it stops, if it lies on its way.
  std::optional<Ended> obstacle(std::string way, std::optional<Clock::time_point> until,
                                Clock::time_point now);
  void clear_obstacle() { obstacle_.reset(); }

  bool engaged() const { return estop_; }
  // "", "emergency_stop" or "obstacle"; with the reason a person can read.
  std::string reactive(Clock::time_point now) const;
  std::string reactive_detail(Clock::time_point now) const;

  // Why the command ("move", "grasp", "release", or "skill": a domain skill) may not start
  // now; nullopt: it may. `to` is a move's destination; `shown` names the command in the
  // reason ("sweep(door)"; "": the command word). An obstacle blocks ways only: it refuses
  // moves, never manipulation or skills.
  std::optional<std::string> refusal(std::string_view command, const std::string& to,
                                     Clock::time_point now, std::string_view shown = {}) const;

  // Starts a motion (the caller checked refusal() first). One at a time: a running one is
  // replaced, so callers start only when !moving().
  void start(Motion m) { motion_ = std::move(m); }
  bool moving() const { return motion_.has_value(); }
  const std::optional<Motion>& motion() const { return motion_; }

  // Ends the running motion when its time is up (arrived) or a reactive system stops it; an
  // expired obstacle is cleared here.
  std::optional<Ended> poll(Clock::time_point now);
  // When poll() next has something to do (the motion's end, the obstacle's expiry); nullopt:
  // nothing is timed.
  std::optional<Clock::time_point> next_change() const;

 private:
  struct Obstacle {
    std::string way;
    std::optional<Clock::time_point> until;
    bool blocks(const std::string& to, Clock::time_point now) const {
      return (way.empty() || way == to) && (!until || now < *until);
    }
    std::string what() const {
      return way.empty() ? "an obstacle blocks the way" : "an obstacle blocks the way to " + way;
    }
  };
  std::optional<Ended> stop(std::string by, const std::string& reason);

  bool estop_ = false;
  std::string estop_source_;
  std::optional<Obstacle> obstacle_;
  std::optional<Motion> motion_;
};

}  // namespace situate
