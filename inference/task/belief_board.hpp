#pragma once
// What a fleet's robots believe of the world together (issue 28): one belief state that every
// robot's inference reads and every robot's perception, commands and what people tell it
// change. Each robot keeps its own Beliefs for the inference it runs; between its steps it
// publishes what its step changed in the shared part of them (belief_change: the units
// believed somewhere, the reports, the observations, what was handed over, the facts) and
// adopts what the others changed. Where a robot is, what it holds and the requests it serves
// stay its own; the units the others serve or hold are reserved to them (WorldState::reserved),
// so no two robots fetch one unit. Pure: the server keeps the board behind a lock.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "inference/state.hpp"
#include "inference/term.hpp"

namespace situate {

// The part of a robot's WorldState the fleet shares.
struct SharedBeliefs {
  std::vector<Placement> report;
  std::vector<Placement> beliefs;
  bool own_beliefs = false;
  std::vector<Observation> observations;
  std::vector<std::string> handed_over;
  std::vector<Term> facts;
  std::vector<Term> retracted;
};
SharedBeliefs shared_part(const WorldState& s);

// What one step of one robot changed in the shared part.
struct BeliefChange {
  std::map<std::string, std::string> placed;  // unit -> where it is believed now
  std::set<std::string> unplaced;             // units believed nowhere now
  bool own_beliefs = false;                   // the robot formed beliefs of its own
  std::vector<Placement> reported;            // report entries added
  std::vector<Observation> observed;          // observations added
  bool observations_renamed = false;          // units renamed in them (swap_units): all of them
  std::vector<Observation> observations;      // ... then these are the whole list
  std::vector<std::string> handed_over;       // units newly handed over
  std::vector<Term> known, forgotten;         // facts added, removed
  std::vector<Term> retracted, restored;      // static facts retracted, holding again
  bool empty() const;
};
BeliefChange belief_change(const SharedBeliefs& before, const SharedBeliefs& after);

class BeliefBoard {
 public:
  // `version`: where its versions start (a board made anew after another counts on from it,
  // so that no robot takes it for one it has seen).
  explicit BeliefBoard(SharedBeliefs initial, std::uint64_t version = 0)
      : shared_(std::move(initial)), version_(version) {}

  // Robot `robot`'s step changed the shared beliefs by `change`; `claims` are the units it
  // serves or holds now (its requests and its arms). A new version when anything changed.
  void publish(const std::string& robot, const BeliefChange& change,
               std::vector<std::string> claims);
  std::uint64_t version() const { return version_; }
  const SharedBeliefs& shared() const { return shared_; }
  // The units the fleet's other robots serve or hold.
  std::vector<std::string> reserved_for(const std::string& robot) const;

 private:
  SharedBeliefs shared_;
  std::map<std::string, std::vector<std::string>> claims_;
  std::uint64_t version_ = 0;
};

}  // namespace situate
