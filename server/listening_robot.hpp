#pragma once
// The robot as the dialogue manager sees it in the server: every command goes to the robot
// port underneath (the simulated world now, the DDS bridge later), and listen() hears first
// what came in through the API (orders, the assistant's reports), in order, then whatever the
// robot itself heard. So the API's inputs do not depend on which robot is attached.
// Not thread-safe: the application's worker thread owns it.
#include <deque>
#include <functional>
#include <utility>

#include "inference/task/robot_port.hpp"

namespace situate::server {

class ListeningRobot final : public RobotPort {
 public:
  // `admit`, when given, is asked about each input heard through the API as it is taken:
  // false drops it (an order cancelled while it waited).
  explicit ListeningRobot(RobotPort& robot, std::function<bool(const InputEvent&)> admit = {})
      : robot_(robot), admit_(std::move(admit)) {}

  void hear(InputEvent e) { heard_.push_back(std::move(e)); }

  RobotResult move(const std::string& location) override { return robot_.move(location); }
  SearchResult search(const std::string& item) override { return robot_.search(item); }
  RobotResult grasp(const std::string& item) override { return robot_.grasp(item); }
  RobotResult release(const std::string& item) override { return robot_.release(item); }
  SkillResult skill(const std::string& name, const std::vector<Term>& args) override {
    return robot_.skill(name, args);
  }
  RobotResult say(const std::string& text) override { return robot_.say(text); }
  RobotResult face(Emotion emotion, double intensity) override {
    return robot_.face(emotion, intensity);
  }
  std::optional<RobotWhereabouts> whereabouts() override { return robot_.whereabouts(); }
  ListenResult listen() override {
    while (!heard_.empty()) {
      ListenResult r{true, std::move(heard_.front())};
      heard_.pop_front();
      if (!admit_ || admit_(r.event)) return r;
    }
    return robot_.listen();
  }

 private:
  RobotPort& robot_;
  std::function<bool(const InputEvent&)> admit_;
  std::deque<InputEvent> heard_;
};

}  // namespace situate::server
