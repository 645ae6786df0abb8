#include "inference/cycle.hpp"

#include <algorithm>

namespace situate {

CycleResult run_cycle(const Domain& domain, const WorldState& state, const CycleOptions& options) {
  CycleResult r;
  // The paper's mapping: surprise when no expectation is met; sadness as diagnosis starts; in
  // a later cycle, anger that the adverse condition persists; fear when nothing can be done.
  if (options.cycle_number <= 1) {
    r.emotions.push_back({Emotion::kSurprise, 0.8, "the world is not as expected: no expectation is met"});
    r.emotions.push_back({Emotion::kSad, 0.6, "the expectations to complete the goal are low: diagnosis starts"});
  } else {
    const double intensity = std::min(1.0, 0.4 + 0.2 * options.cycle_number);
    r.emotions.push_back({Emotion::kAngry, intensity,
                          "an adverse condition is still present: inference cycle " +
                              std::to_string(options.cycle_number) + " continues"});
  }
  r.diagnosis = diagnose(domain, state);
  if (!r.diagnosis.found) {
    r.emotions.push_back({Emotion::kFear, 1.0, "no diagnosis explains what is seen: help is needed"});
    return r;
  }
  // The facts the decision rules match are also where the planner starts: gather them once.
  const FactBase facts = decision_facts(domain, state, r.diagnosis);
  r.decision = decide(domain, facts, r.diagnosis, options.decision);
  r.planning = plan(domain, facts, state.robot_at, r.decision.chosen, options.planning);
  if (r.decision.chosen.empty()) {
    r.emotions.push_back({Emotion::kFear, 1.0, "no goal action can be taken: help is needed"});
  } else if (!r.planning.found) {
    r.emotions.push_back({Emotion::kFear, 1.0, "no plan achieves the decision: " + r.planning.problem});
  }
  return r;
}

}  // namespace situate
