#pragma once
// A plan under execution, one step at a time: its steps, the next one, what the steps done
// gave, and the plan put aside while the robot is lost. Reviewing each step against the task
// (an expectation met again, a recovery, the next cycle) is the interpreter's.
#include <cstddef>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/planning.hpp"
#include "inference/result.hpp"
#include "inference/task/robot_commands.hpp"
#include "inference/term.hpp"

namespace situate {

class PlanRunner {
 public:
  // A step performed: the contract's action string (release(soup)), the primitive and what the
  // robot's command gave.
  struct Step {
    Term command;
    const PrimitiveSchema* primitive = nullptr;
    CommandOutcome outcome;
  };
  // What an interruption puts aside and help takes up again (the events done stay kept).
  struct Saved {
    std::vector<PlanStep> steps;
    std::size_t next = 0;
    bool for_task = false;
    Term achieved;
  };

  // A cycle's plan, from its first step: the events its steps give are kept, for the task to
  // catch up through once it is done.
  void start(std::vector<PlanStep> steps);
  // The plan of a plan or infer command: once done, the command produces `achieved`.
  void start_for_task(std::vector<PlanStep> steps, Term achieved);

  bool for_task() const { return for_task_; }
  const Term& achieved() const { return achieved_; }
  bool done() const { return next_ >= steps_.size(); }
  std::size_t next_index() const { return next_; }
  std::size_t size() const { return steps_.size(); }
  const std::vector<PlanStep>& steps() const { return steps_; }

  // Performs the next step through `commands` (not done() first). An error when the step is
  // no primitive of `domain` or its action string does not read.
  Result<Step> perform(const Domain& domain, RobotCommands& commands) const;
  // The step performed succeeded with `event`: the next is due.
  void advance(const Term& event);
  // The events the cycle plan's steps gave so far, taken.
  std::vector<Term> take_events();

  // The plan is over (done, or ended by a failure): no steps, no command waiting on it; the
  // index stays where it got to.
  void end();
  // The plan is dropped: no steps, the index back at the start.
  void drop();
  // Dropped, and no command waits on it.
  void clear();

  Saved save() const { return {steps_, next_, for_task_, achieved_}; }
  void restore(Saved s);

 private:
  std::vector<PlanStep> steps_;
  std::size_t next_ = 0;
  std::vector<Term> events_;  // what the steps of the cycle's plan done so far gave
  bool for_task_ = false;     // the plan belongs to a plan or infer command, not to a cycle
  Term achieved_;             // what the task plan's command produces once the plan is done
};

}  // namespace situate
