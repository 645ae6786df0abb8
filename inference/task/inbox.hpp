#pragma once
// The port through which what people ask reaches the dialogue manager without passing through
// the robot: orders and reports placed at a kiosk or an operator's console (the server's order
// queue). At a listening situation the dialogue manager takes the next input from its inbox,
// and only when the inbox has none, what the robot itself heard (RobotPort::listen).
#include <optional>

#include "inference/task/robot_port.hpp"

namespace situate {

class Inbox {
 public:
  virtual ~Inbox() = default;
  // The next input waiting, in the order they came; nullopt when none is. Never blocks. An
  // input taken is being served: an inbox leaves out what was withdrawn while it waited (an
  // order cancelled in the queue).
  virtual std::optional<InputEvent> next() = 0;
};

}  // namespace situate
