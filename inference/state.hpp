#pragma once
// One moment of the world as the robot knows it (a state file, schemas/state.schema.json).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "inference/term.hpp"

namespace situate {

struct Placement {
  std::string item;
  std::string location;
  friend bool operator==(const Placement&, const Placement&) = default;
};

// What the robot saw at one location; `seen` reads through the domain's `observes` pattern
// (items on a shelf), or is a list of facts when the domain has none (a puddle at the door).
struct Observation {
  std::optional<std::string> at;
  std::vector<Term> seen;
};

struct WorldState {
  std::string robot_at;
  std::map<std::string, std::string> holding;  // arm -> item; arms not listed are free
  std::vector<Placement> report;   // what the human assistant said he placed, in his order
  std::vector<Placement> beliefs;  // what the robot believes now (see believed())
  // The robot has beliefs of its own, even none at all: the dialogue manager forms them from
  // the report as it starts, and once every unit is sold they are empty and mean "nothing
  // left". Without beliefs of its own (a state file that gives none), the report stands.
  bool own_beliefs = false;
  // What the robot has seen, as the agent left it; the last entry is the current observation.
  std::vector<Observation> observations;
  std::vector<std::string> requests;  // items customers are waiting for
  // Items the robot handed over at a hand-over place (Domain::is_handover): they have left the
  // world, so they are believed nowhere and no hypothesis puts them anywhere.
  std::vector<std::string> handed_over;
  // Units the fleet's other robots serve or hold (inference/task/belief_board.hpp): not this
  // robot's to serve, and in stock while another robot carries them.
  std::vector<std::string> reserved;
  std::vector<Term> facts;  // anything else known (weather(dry), ...)
  // Static facts of the domain known to hold no longer (the broom taken from the closet):
  // every stage reads the domain's facts without these.
  std::vector<Term> retracted;
};

// What the robot believes is where: its own beliefs, or the report while it has none.
inline const std::vector<Placement>& believed(const WorldState& s) {
  return s.own_beliefs || !s.beliefs.empty() ? s.beliefs : s.report;
}

}  // namespace situate
