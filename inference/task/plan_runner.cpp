#include "inference/task/plan_runner.hpp"

#include <utility>

namespace situate {

void PlanRunner::start(std::vector<PlanStep> steps) {
  steps_ = std::move(steps);
  next_ = 0;
  events_.clear();
  for_task_ = false;
}

void PlanRunner::start_for_task(std::vector<PlanStep> steps, Term achieved) {
  steps_ = std::move(steps);
  next_ = 0;
  for_task_ = true;
  achieved_ = std::move(achieved);
}

Result<PlanRunner::Step> PlanRunner::perform(const Domain& domain, RobotCommands& commands) const {
  const PlanStep& step = steps_.at(next_);
  auto parsed = parse_term(step.label);
  if (!parsed) return Error{"", "", "cannot read the plan step '" + step.label + "'"};
  // The contract's action string (release(soup)) is shown; the action with every parameter
  // (release(soup,shelf2)) is performed.
  const PrimitiveSchema* prim = domain.primitive(step.action.functor);
  if (!prim)
    return Error{
        "", "",
        "the plan step '" + step.action.str() + "' is no primitive of domain " + domain.name};
  return Step{std::move(parsed).value(), prim, commands.run_primitive(*prim, step.action)};
}

void PlanRunner::advance(const Term& event) {
  if (!for_task_) events_.push_back(event);
  ++next_;
}

std::vector<Term> PlanRunner::take_events() {
  return std::exchange(events_, {});
}

void PlanRunner::end() {
  steps_.clear();
  for_task_ = false;
}

void PlanRunner::drop() {
  steps_.clear();
  next_ = 0;
}

void PlanRunner::clear() {
  drop();
  for_task_ = false;
}

void PlanRunner::restore(Saved s) {
  steps_ = std::move(s.steps);
  next_ = s.next;
  for_task_ = s.for_task;
  achieved_ = std::move(s.achieved);
}

}  // namespace situate
