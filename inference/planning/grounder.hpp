#pragma once
// Grounding: every binding of each bag entry's preconditions over the facts that could ever
// hold (relaxed reachability from the initial facts), as operators over numbered facts.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/goal_action.hpp"
#include "inference/knowledge.hpp"
#include "inference/planning/task.hpp"
#include "inference/stop.hpp"

namespace situate::planning {

// The schema's parameters bound to the arguments of `t`.
Bindings bind_params(const std::vector<std::string>& params, const Term& t);
// The action string of `t` (the schema's label parameters): release(soup).
std::string label_of(const PrimitiveSchema& s, const Term& t);

class Grounder {
 public:
  Grounder(const Domain& d, Task& t) : d_(d), t_(t) {}

  // Fills the task's facts, initial state, operators and places; "" or why it cannot be done.
  // Polls `stop` (when given) entry by entry: stopped, it returns "" with the task unfinished,
  // and the caller reads the stop's reason.
  std::string ground(const FactBase& initial, StopCheck* stop = nullptr);
  FactId find_fact(const Term& f) const;            // none: not in the universe
  PlaceId location_id(const std::string& l) const;  // none: not a location

 private:
  FactId fact_id(const Term& f);
  void expand_pattern(const Term& p, const Bindings& s, const FactBase& reach,
                      std::vector<FactId>& out);
  // The grounding of entry e under s; nullopt when it can never be done (a place that is not a
  // location, or no bag entry it could come right after).
  std::optional<GroundOp> make_op(EntryId e, const Bindings& s, const FactBase& reach);

  const Domain& d_;
  Task& t_;
  std::map<Term, FactId> ids_;
};

// The grounded task of planning `goals` from `facts` with the robot at `robot_at`: the bag B
// (every goal action decomposed into its primitives, identical ones once, in decision order),
// each arm free unless it holds something, grounded. "" or why it cannot be planned.
// Stopped by `stop` (when given) while it grounds, it returns "" with the task unfinished (the
// stop says why); the bag is whole either way.
std::string ground_task(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                        const std::vector<GoalAction>& goals, Task& task,
                        StopCheck* stop = nullptr);

}  // namespace situate::planning
