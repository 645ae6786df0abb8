#include "inference/cycle.hpp"

#include <algorithm>

namespace situate {

CycleResult run_cycle(const Domain& domain, const WorldState& state, const CycleOptions& options) {
  CycleResult r;
  // The paper's mapping: surprise when no expectation is met; sadness as diagnosis starts; in
  // a later cycle, anger that the adverse condition persists; fear when nothing can be done.
  if (options.cycle_number <= 1) {
    r.emotions.push_back(
        {Emotion::kSurprise, 0.8, "the world is not as expected: no expectation is met"});
    r.emotions.push_back(
        {Emotion::kSad, 0.6, "the expectations to complete the goal are low: diagnosis starts"});
  } else {
    const double intensity = std::min(1.0, 0.4 + 0.2 * options.cycle_number);
    r.emotions.push_back({Emotion::kAngry, intensity,
                          "an adverse condition is still present: inference cycle " +
                              std::to_string(options.cycle_number) + " continues"});
  }
  // The cycle's stop condition reaches every stage that has none of its own.
  auto with_stop = [&](auto stage_options) {
    if (!stage_options.stop.active()) stage_options.stop = options.stop;
    return stage_options;
  };
  StopCheck stop(options.stop);
  // A stage stopped by its own condition says so; between stages the cycle's is checked.
  auto stopped = [&](StopReason stage) {
    r.stopped = stage != StopReason::kNone
                    ? stage
                    : (stop.stopped_now() ? stop.reason() : StopReason::kNone);
    if (r.stopped == StopReason::kNone) return false;
    r.emotions.push_back(
        {Emotion::kFear, 1.0,
         std::string("the inference cycle was stopped (") + to_string(r.stopped) + ")"});
    return true;
  };
  if (stopped(StopReason::kNone)) return r;
  // The diagnosis answers by its share of the deadline, or goes on to the whole deadline while
  // it has no hypothesis at all (without one, there is nothing to plan for).
  DiagnosisOptions diagnosis_options = options.diagnosis;
  if (!diagnosis_options.stop.active()) {
    diagnosis_options.stop = options.stop;
    if (!diagnosis_options.answer_by)
      diagnosis_options.answer_by =
          options.stop.share(std::clamp(options.diagnosis_share, 0.0, 1.0)).deadline;
  }
  r.diagnosis = diagnose(domain, state, diagnosis_options);
  if (stopped(r.diagnosis.found ? StopReason::kNone : r.diagnosis.stopped)) return r;
  if (!r.diagnosis.found) {
    r.emotions.push_back(
        {Emotion::kFear, 1.0, "no diagnosis explains what is seen: help is needed"});
    return r;
  }
  // The facts the decision rules match are also where the planner starts: gather them once.
  const FactBase facts = decision_facts(domain, state, r.diagnosis);
  DecisionOptions decision_options = with_stop(options.decision);
  decision_options.robot_at = state.robot_at;
  r.decision = decide(domain, facts, r.diagnosis, decision_options);
  if (stopped(StopReason::kNone)) return r;
  r.planning = plan(domain, facts, state.robot_at, r.decision.chosen, with_stop(options.planning));
  if (!r.planning.found && stopped(r.planning.stopped_by)) return r;
  if (r.decision.chosen.empty()) {
    r.emotions.push_back({Emotion::kFear, 1.0, "no goal action can be taken: help is needed"});
  } else if (!r.planning.found) {
    r.emotions.push_back(
        {Emotion::kFear, 1.0, "no plan achieves the decision: " + r.planning.problem});
  }
  return r;
}

}  // namespace situate
