#include "robot/coordinator.hpp"

namespace situate {

std::optional<Coordinator::Ended> Coordinator::stop(std::string by, const std::string& reason) {
  if (!motion_) return std::nullopt;
  Ended e{std::move(*motion_), false, std::move(by), ""};
  motion_.reset();
  e.reason = reason + ": the move from " + e.motion.from + " to " + e.motion.to +
             " was stopped; the robot is at " + e.motion.from;
  return e;
}

std::optional<Coordinator::Ended> Coordinator::emergency_stop(bool engage, std::string source,
                                                              Clock::time_point now) {
  estop_ = engage;
  estop_source_ = engage ? std::move(source) : std::string();
  if (!engage) return std::nullopt;
  return stop("emergency_stop", reactive_detail(now));
}

std::optional<Coordinator::Ended> Coordinator::obstacle(std::string way,
                                                        std::optional<Clock::time_point> until,
                                                        Clock::time_point now) {
  obstacle_ = Obstacle{std::move(way), until};
  if (motion_ && obstacle_->blocks(motion_->to, now)) return stop("obstacle", obstacle_->what());
  return std::nullopt;
}

std::string Coordinator::reactive(Clock::time_point now) const {
  if (estop_) return "emergency_stop";
  if (obstacle_ && (!obstacle_->until || now < *obstacle_->until)) return "obstacle";
  return "";
}

std::string Coordinator::reactive_detail(Clock::time_point now) const {
  if (estop_)
    return "the emergency stop is engaged" +
           (estop_source_.empty() ? std::string() : " (by " + estop_source_ + ")");
  if (obstacle_ && (!obstacle_->until || now < *obstacle_->until)) return obstacle_->what();
  return "";
}

std::optional<std::string> Coordinator::refusal(std::string_view command, const std::string& to,
                                                Clock::time_point now,
                                                std::string_view shown) const {
  const bool motion = command == "move";
  if (!motion && command != "grasp" && command != "release" && command != "skill")
    return std::nullopt;
  if (estop_)
    return reactive_detail(now) + ": " + std::string(shown.empty() ? command : shown) + " refused";
  if (motion && obstacle_ && obstacle_->blocks(to, now))
    return obstacle_->what() + ": the robot stays where it is";
  return std::nullopt;
}

std::optional<Coordinator::Ended> Coordinator::poll(Clock::time_point now) {
  if (obstacle_ && obstacle_->until && now >= *obstacle_->until) obstacle_.reset();
  if (!motion_) return std::nullopt;
  if (estop_) return stop("emergency_stop", reactive_detail(now));
  if (obstacle_ && obstacle_->blocks(motion_->to, now)) return stop("obstacle", obstacle_->what());
  if (now < motion_->end) return std::nullopt;
  Ended e{std::move(*motion_), true, "", ""};
  motion_.reset();
  return e;
}

std::optional<Coordinator::Clock::time_point> Coordinator::next_change() const {
  std::optional<Clock::time_point> t;
  if (motion_) t = motion_->end;
  if (obstacle_ && obstacle_->until && (!t || *obstacle_->until < *t)) t = obstacle_->until;
  return t;
}

}  // namespace situate
