#pragma once
// One daily-life inference cycle: diagnosis, then decision making, then planning, with the
// emotions the paper ties to each moment. Pure: same inputs, same result.
#include <vector>

#include "inference/decision.hpp"
#include "inference/diagnosis.hpp"
#include "inference/emotion.hpp"
#include "inference/planning.hpp"

namespace situate {

struct CycleOptions {
  int cycle_number = 1;  // 1 for the first cycle after losing ground; later ones show anger
  DiagnosisOptions diagnosis;
  DecisionOptions decision;
  PlanningOptions planning;
  // Deadline and cancel flag for the whole cycle: every stage whose own `stop` is not set
  // gets this one, and the cycle checks it between stages. A stopped cycle ends where it was
  // (CycleResult::stopped says why) with fear, like a cycle that found no plan.
  StopCondition stop;
  // The diagnosis's share of the cycle's deadline when it has none of its own: once it has a
  // hypothesis it stops at this fraction of the time left, so that planning keeps the rest (the
  // anytime planner answers its best plan by the deadline), and answers its best hypothesis so
  // far; without one it may go on to the cycle's deadline (DiagnosisOptions::answer_by).
  double diagnosis_share = 0.5;
};

struct CycleResult {
  DiagnosisResult diagnosis;
  DecisionResult decision;
  PlanningResult planning;
  std::vector<EmotionEvent> emotions;
  StopReason stopped = StopReason::kNone;  // a deadline or cancellation stopped the cycle
  bool ok() const { return diagnosis.found && planning.found; }
  double microseconds() const {
    return diagnosis.stats.microseconds + decision.stats.microseconds + planning.stats.microseconds;
  }
};

CycleResult run_cycle(const Domain& domain, const WorldState& state,
                      const CycleOptions& options = {});

}  // namespace situate
