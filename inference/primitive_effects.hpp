#pragma once
// A primitive action of the domain applied to a set of facts, outside the planner: the
// dialogue manager uses it to follow what a domain skill did to the world it believes, and the
// simulated robot to change its true world. The planner's own state space applies the same
// add and delete lists (inference/planning.cpp); this is the one-action form of it.
#include <optional>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/knowledge.hpp"
#include "inference/term.hpp"

namespace situate {

// Binds the primitive's parameters to the arguments of `action`: its label parameters when
// the arity is the label's (move(shelf1), release(soup)), all parameters when it is theirs
// (release(soup,shelf2)). nullopt when the arity is neither.
std::optional<Bindings> bind_primitive(const PrimitiveSchema& prim, const Term& action);

// The primitive under `b` where the robot is at `robot_at`: the parameter or variable `at` is
// bound to it (when the primitive has one), then `pre` is solved over `kb` and `pre_not`
// checked. The first solution, or nullopt when the primitive does not apply.
std::optional<Bindings> primitive_applies(const PrimitiveSchema& prim, const FactBase& kb,
                                          Bindings b, const std::string& robot_at);

// The facts a robot's own state keeps, not its fact list: where it is (robot_at/1), what each
// arm holds (holding/2, free/1) and where items are (believed_at/2). A usual skill changes
// them through the robot's own bookkeeping.
bool kept_by_robot_state(const Term& fact);

// Applies the primitive's delete list (`_` deletes every match) and then its add list to
// `facts`, under `b` (from primitive_applies), leaving out what kept_by_robot_state says the
// robot's state keeps. Returns the facts added and deleted.
struct FactChange {
  std::vector<Term> added, deleted;
};
FactChange apply_effects(const PrimitiveSchema& prim, const Bindings& b, std::vector<Term>& facts);

// The primitive whose skill is `skill` (name and arity), first in domain order; null if none.
const PrimitiveSchema* primitive_for_skill(const Domain& domain, const Term& skill);

// That primitive with its parameters bound by the ground `skill` (sweep(door) -> P = door);
// nullopt when no primitive is performed by it or its arguments do not fit the skill's pattern.
struct PerformedBy {
  const PrimitiveSchema* primitive = nullptr;
  Bindings bindings;
};
std::optional<PerformedBy> performed_by(const Domain& domain, const Term& skill);

}  // namespace situate
