#pragma once
// Diagnosis: abduction from what is seen to what must have happened (the paper, section 3).
//
// Working backwards in time from the current observation, each node of the diagnosis tree
// adds one earlier action of the unseen agent: an action that explains an observed fact
// through a rule A -> O, a visit (move) that opens the context in which such actions
// happened, or an element of the set S of possible actions on unobserved contexts and
// unaccounted items. "A move cannot be preceded by a move": every visit is followed by at
// least one action in its context. Within one context the actions follow the order of the
// assistant's report (a symmetry the tree does not branch over).
//
// Every node where all observations are explained and the earliest action is a visit is a
// complete hypothesis; items it does not place are hypothesized lost. Hypotheses are ranked
// by the domain's weighted heuristics; ties go to the shorter route for the agent (from its
// origin, through the contexts in time order), then to the alphabetically first sequence.
#include <map>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/state.hpp"
#include "inference/tree.hpp"

namespace situate {

struct DiagnosedAction {
  Term action;                 // e.g. misplace(soda)
  std::string context;         // where it happened ("" in a domain without visits)
  std::vector<Term> produces;  // what it made true, e.g. on(soda,shelf2)
};

struct Hypothesis {
  std::vector<DiagnosedAction> actions;  // in time order (earliest first)
  std::map<std::string, std::string> placed;  // unaccounted item -> context it was put in
  std::vector<std::string> lost;              // unaccounted items placed nowhere
  std::vector<double> features;               // one per domain heuristic
  double score = 0.0;
  double route = 0.0;
};

struct DiagnosisResult {
  bool found = false;            // false: no hypothesis explains the observations
  std::string problem;           // why not, when found is false
  Hypothesis best;
  std::vector<std::string> heuristic_names;
  std::vector<std::string> unaccounted;  // items expected somewhere but not seen
  std::vector<std::string> candidates;   // the set S, as action strings (context in @)
  std::size_t hypotheses = 0;            // complete hypotheses evaluated
  InferenceTree tree;
  StageStats stats;
};

DiagnosisResult diagnose(const Domain& domain, const WorldState& state);

// The robot's picture of the world once the diagnosis is accepted: item -> location.
// Beliefs (or the report) overridden by what was seen, unaccounted items where the
// hypothesis put them; lost items are absent.
std::map<std::string, std::string> hypothesized_world(const Domain& domain, const WorldState& state,
                                                      const DiagnosisResult& diagnosis);

}  // namespace situate
