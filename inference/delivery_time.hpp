#pragma once
// How long one delivery takes, from the domain's travel and action times: what a queue of
// orders tells a customer about the wait. Pure: the domain and where the item is believed.
//
// The delivery is the domain's first goal action that ends at a hand-over place (a step names
// one of RobotSpec::handover: bring(I,From) ... release(I,customer)). Its object is the item;
// each other parameter is the place the item is believed at. Its steps are timed as the planner
// times them (a primitive's time, a move's plus travel x time_per_distance), from the
// hand-over place the robot serves from; no risk, no carrying cost: an estimate, not a plan.
#include <optional>
#include <string>

#include "inference/domain.hpp"

namespace situate {

// The time (the domain's time units: seconds at time scale 1) to deliver `item` believed at
// `from`; nullopt when the domain has no hand-over place or no goal action that ends at one.
std::optional<double> delivery_time(const Domain& domain, const std::string& item,
                                    const std::string& from);

}  // namespace situate
