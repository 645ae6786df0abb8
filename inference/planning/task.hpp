#pragma once
// The grounded planning task: the bag B of primitive actions the goal actions decompose into,
// each entry's groundings as operators over a numbered universe of facts, the places and their
// travel times, and the weights of the cost (inference/planning.hpp says what a plan costs).
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/term.hpp"

namespace situate::planning {

struct BagEntry {
  Term term;
  std::string label;
  const PrimitiveSchema* schema = nullptr;
  bool is_move = false;
};

struct GroundOp {
  int entry = -1;
  std::vector<int> pre, pre_not, add, del;
  int at = -1;       // location index the robot must be at, or -1
  int move_to = -1;  // location index a move goes to, or -1
  int after = -1;    // bag entry that must come right before, -1 none, -2 impossible
  double success = 1.0, time = 0.0, reward = 0.0;
};

struct Task {
  std::vector<BagEntry> bag;
  std::vector<GroundOp> ops;
  std::vector<std::vector<int>> ops_of_entry;
  std::vector<Term> facts;  // the fact universe
  std::vector<int> initial;
  std::vector<std::string> locations;
  std::vector<std::vector<double>> travel;  // [from][to]
  std::vector<bool> carried;                // facts that count as carried
  std::vector<int> resources;               // free(A) for each arm A: what a pickup consumes
  int robot = -1;
  double risk = 0.0, tpd = 1.0, carry = 0.0;
};

}  // namespace situate::planning
