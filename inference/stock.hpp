#pragma once
// Stock: the units of the products in the world (inference/unit.hpp names them). Units of one
// product are interchangeable: which name a unit seen on a shelf gets is the engine's choice
// (name_seen), and a customer's request for a product is served by one of its units
// (serving_unit). The robot and the people around it speak of products; units live in the
// robot's beliefs and in the diagnosis, decision and planning over them.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "inference/domain.hpp"
#include "inference/knowledge.hpp"
#include "inference/state.hpp"
#include "inference/unit.hpp"

namespace situate {

// Every unit the state names that is not its product's first (soda.2, soda.3): in the report,
// the beliefs, the arms, the observations, the requests, and what was handed over.
std::vector<std::string> further_units(const Domain& domain, const WorldState& state);

// The domain's static facts (Domain::static_facts) with the same facts for every further unit
// of the state: item(U), category(U,C), belongs(U,L), as for its product.
FactBase static_facts(const Domain& domain, const WorldState& state);

// Names what perception reported at `at`, product by product (seen may repeat a product: three
// sodas), as units of the state, in the order seen. Each seen product takes, in turn: a unit of
// `first` (what is searched for), then units the state's requests name, among those believed at
// `at`; then the rest believed at `at` (the beliefs, or the report when there are none, in
// their order); then units believed nowhere, then units believed elsewhere (in the same order of
// preference); then new units, after the highest index the state knows. Never a unit the robot
// holds or has handed over. Ids that are no item of the domain are left as they are.
std::vector<std::string> name_seen(const Domain& domain, const WorldState& state,
                                   const std::string& at, const std::vector<std::string>& seen,
                                   const std::vector<std::string>& first = {});

// The unit that serves a request for `product`: one no request names yet, believed somewhere
// that is not a hand-over place, the one with the shortest way from the robot to it and on to a
// hand-over place (the first in the beliefs' order of equals); else one held by the robot, else
// one believed nowhere but not handed over; else a new unit (which nothing believes anywhere).
std::string serving_unit(const Domain& domain, const WorldState& state, std::string_view product);

// Units of one product are interchangeable: `a` and `b` trade names everywhere in the state but
// its requests (a request for `a` is then for the unit that was called `b`).
void swap_units(WorldState& state, const std::string& a, const std::string& b);

// How many units of each product the robot believes are in the world it works in: believed at
// a place that is not a hand-over place, or held.
std::map<std::string, int> units_in_stock(const Domain& domain, const WorldState& state);

}  // namespace situate
