#pragma once
// A goal action: what decision making chooses and planning decomposes (the paper, section 3).
// Its own header, so that the two stages share the type without including each other.
#include <optional>
#include <string>

#include "inference/term.hpp"

namespace situate {

struct GoalAction {
  Term action;         // e.g. bring(soda,shelf2)
  std::string object;  // the object it acts on, e.g. soda
  double bonus = 0.0;
  std::string rule;  // the decision rule that proposed it
  // Weighing kBonusLessCost: the planner's admissible estimate of its cost alone (infinity:
  // no plan), and what the decision counts, bonus - cost_weight x expected_cost.
  std::optional<double> expected_cost{};
  std::optional<double> value{};  // what the decision sums when set; else the bonus
  double worth() const { return value.value_or(bonus); }
};

}  // namespace situate
