#pragma once
// The grounded planning task: the bag B of primitive actions the goal actions decompose into,
// each entry's groundings as operators over a numbered universe of facts, the places and their
// travel times, and the weights of the cost (inference/planning.hpp says what a plan costs).
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/planning/ids.hpp"
#include "inference/term.hpp"

namespace situate::planning {

struct BagEntry {
  Term term;
  std::string label;
  const PrimitiveSchema* schema = nullptr;
  bool is_move = false;
};

struct GroundOp {
  EntryId entry;
  std::vector<FactId> pre, pre_not, add, del;
  PlaceId at;       // where the robot must be, or none
  PlaceId move_to;  // where a move takes it, or none
  EntryId after;    // the bag entry that must come right before, or none
  double success = 1.0, time = 0.0, reward = 0.0;
};

struct Task {
  IdVector<EntryId, BagEntry> bag;
  IdVector<OpId, GroundOp> ops;
  IdVector<EntryId, std::vector<OpId>> ops_of_entry;
  IdVector<FactId, Term> facts;  // the fact universe
  std::vector<FactId> initial;
  IdVector<PlaceId, std::string> locations;
  IdVector<PlaceId, IdVector<PlaceId, double>> travel;  // [from][to]
  IdVector<FactId, bool> carried;                       // facts that count as carried
  std::vector<FactId> resources;  // free(A) for each arm A: what a pickup consumes
  PlaceId robot;                  // where the robot is at the start, or none
  double risk = 0.0, tpd = 1.0, carry = 0.0;
};

}  // namespace situate::planning
