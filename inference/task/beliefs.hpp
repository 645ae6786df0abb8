#pragma once
// What the robot believes of the world (the WorldState every inference reads) and how it
// changes: what perception sees, what the robot's own moves do, what people report, the
// diagnoses accepted, the requests waiting. It knows the domain only: no robot, no task.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "inference/diagnosis.hpp"
#include "inference/domain.hpp"
#include "inference/state.hpp"
#include "inference/task/belief_board.hpp"
#include "inference/term.hpp"

namespace situate {

class Beliefs {
 public:
  // `domain` must outlive the beliefs. They start as `initial`, the robot at home when it
  // says nowhere, and beliefs of its own formed from the report when it has none.
  Beliefs(const Domain& domain, WorldState initial);

  const WorldState& state() const { return state_; }
  // Everything known now as one fact base: the domain's static facts and the state's,
  // believed_at(I,L), holding(A,I), robot_at(L), requested(I).
  FactBase knowledge() const;
  // The domain's static facts still holding and the state's facts, as they are now.
  std::vector<Term> known_facts() const;

  // ---- what the robot's own commands did
  void moved_to(const std::string& location) { state_.robot_at = location; }
  // `unit` taken where the robot is, into `arm` ("" : the first free arm of the domain).
  void grasped(const std::string& arm, const std::string& unit);
  // `unit` put down where the robot is (handed over, at a hand-over place).
  void released(const std::string& unit);
  // What a primitive that succeeded adds and deletes (inference/primitive_effects.hpp).
  void apply_known_effects(const PrimitiveSchema& prim, const Bindings& b);

  // ---- what perception and the robot report
  // The units `products` seen where the robot is mean (name_seen); `wanted` is looked for.
  std::vector<std::string> seen_units(const std::vector<std::string>& products,
                                      const std::vector<std::string>& wanted) const;
  // A sighting at `at`: an observation of it as the unseen agent left it (what the robot put
  // there left out, what it took from there kept in); the beliefs and facts follow it.
  void observe(const std::string& at, const std::vector<std::string>& seen,
               const std::vector<Term>& facts = {});
  void know(const Term& fact);
  // A fact known to hold no longer: out of the state's facts, retracted if the domain has it.
  void forget(const Term& fact);
  // The robot's own report of where it is and what it holds, when it differs from the
  // beliefs: they follow it. What differed, in words ("" when nothing did).
  std::string follow_robot(const std::string& at,
                           const std::map<std::string, std::string>& holding);
  // The robot's report taken whole (after help: it may have been restarted or moved).
  void take_robot(const std::string& at, const std::map<std::string, std::string>& holding);

  // ---- what people say, and what the inference concludes
  // `item` believed at `location` (at a hand-over place: handed over, believed nowhere).
  void set_belief(const std::string& item, const std::string& location);
  void erase_belief(const std::string& item);
  // A person says `product` is at `location` (report: and it joins the report): the unit
  // they mean is believed there. The unit.
  std::string reported(const std::string& product, const std::string& location, bool report);
  // A fact a person told (a help answer that places nothing).
  void told(const Term& fact) { state_.facts.push_back(fact); }
  // The diagnosis is accepted: the beliefs become the hypothesized world.
  void accept(const DiagnosisResult& d);
  // The unit a person means who says `item` is at `location` (`question`: the pending help
  // request's, where(U) naming it).
  std::string placed_unit(const std::string& item, const std::string& location,
                          const Term& question) const;
  // What the robot says its arms hold (arm -> product), in units.
  std::map<std::string, std::string> held_units(
      const std::map<std::string, std::string>& reported) const;

  // ---- the fleet (belief_board.hpp)
  // The fleet's shared beliefs take the place of these beliefs' shared part; where the robot
  // is, what it holds and what it serves stay its own; `reserved` are the units the other
  // robots serve or hold. The robot's own last observation stays its current one (the last).
  void adopt(const SharedBeliefs& shared, std::vector<std::string> reserved);

  // ---- requests and stock
  void request(const std::string& unit);
  void served(const std::string& unit) { std::erase(state_.requests, unit); }
  bool requested(const std::string& unit) const;
  // A request for a product is for the unit that will serve it (serving_unit).
  Term heard_as_units(Term heard) const;
  // Whether the arms hold nothing but what `command` is about.
  bool holds_only(const Term& command) const;
  // A requested unit the diagnosis finds can be nowhere while another unit of its product no
  // request names is in the hypothesized world: the customer's is that one (swap_units).
  // Why, when one was swapped.
  std::optional<std::string> serve_from_spare_units(const DiagnosisResult& d);

 private:
  const Domain& domain_;
  WorldState state_;
  FactBase static_facts_;
  // Units the robot itself put at / took from each location, so observations record what
  // the unseen agent left there.
  std::map<std::string, std::set<std::string>> placed_by_robot_;
  std::map<std::string, std::set<std::string>> taken_by_robot_;
  std::optional<Observation> last_own_;  // this robot's last observation
};

}  // namespace situate
