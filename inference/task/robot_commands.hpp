#pragma once
// The robot's commands: each sent through the RobotPort, its outcome as the task sees it (the
// event an expectation may meet, or a failure of a kind), reported as a robot event; the
// beliefs follow what it did. The task graph is not its business.
#include <string>

#include "inference/domain.hpp"
#include "inference/emotion.hpp"
#include "inference/task/beliefs.hpp"
#include "inference/task/event_sink.hpp"
#include "inference/task/robot_port.hpp"
#include "inference/term.hpp"

namespace situate {

struct CommandOutcome {
  FailureKind failure = FailureKind::kNone;
  Term event;          // what the task sees: done(...), an event of the domain, failed(K)
  std::string detail;  // why it failed, in plain words
  bool ok() const { return failure == FailureKind::kNone; }
};

// failed(K), the event of a failure of kind K.
Term failed_event(const FailureKind& k);
// A command that could not be given at all (unknown, not ground): kOther with `why`.
CommandOutcome not_given(std::string why);
// A term in plain words, inside a trace or a question: i_will_bring_you(soda.2) -> "i will
// bring you soda". What the robot says for a say(T) is T's sentence (inference/phrasing.hpp).
std::string spoken(const Domain& domain, const Term& t);

class RobotCommands {
 public:
  // All four must outlive the commands.
  RobotCommands(const Domain& domain, RobotPort& robot, Beliefs& beliefs, EventSink& sink);

  // A primitive of the domain: its parameters bound by `command` (and, where it does not give
  // them, by where the robot is and by its preconditions over what the robot knows), performed
  // by the skill the domain binds it to; on success what it adds and deletes is known.
  CommandOutcome run_primitive(const PrimitiveSchema& prim, const Term& command);
  // A robot skill (usual or the domain's own), reported as `shown` (the command given).
  CommandOutcome run_skill(const Term& skill, const Term& shown);
  // Says `words`, reported as the command `shown`.
  void say(const Term& shown, const std::string& words);
  // The face at an intensity (one frame of a gesture); not reported.
  void face(Emotion emotion, double intensity) { robot_.face(emotion, intensity); }

  // The robot's own report of where it is and what it holds (RobotPort::whereabouts), when it
  // differs from the beliefs: they follow, and a robot event "unbidden" says what differed.
  // True when the beliefs changed.
  bool notice_unbidden();
  // The robot's report taken whole, if it gives one (it may have been restarted or moved).
  void take_whereabouts();

 private:
  void reported(const Term& command, const RobotResult& r);

  const Domain& domain_;
  RobotPort& robot_;
  Beliefs& beliefs_;
  EventSink& sink_;
};

}  // namespace situate
