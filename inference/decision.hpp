#pragma once
// Decision making: which goal actions to take (the paper, section 3).
//
// The decision rules turn premises about the diagnosis (misplace(I), on(I,N)), the world as
// now hypothesized (believed_at(I,L)), and what is known (requested(I), belongs(I,H)) into
// candidate goal actions, each with its bonus (beta for bring, gamma for rearrange). The
// decision tree has one level per object, in the order the diagnosis abduced them (the most
// recent first); at each level the robot takes one of that object's candidates or none, so
// no two actions fall on the same object. A path is worth the sum of its bonuses; the best
// path is the decision (or, when the domain weighs costs, the sum of each bonus less its
// weighed expected cost: DecisionSpec::Weighing). Ties go to the first path in tree order
// (candidates in rule order, "none" last). Small trees are built whole; in larger ones the score is
// separable by level (one term per object), so the best option of each level on its own is the
// decision: linear in the candidates instead of the product of the level sizes (or 2^n subsets for
// the original's power set), and the same decision (tests/inference/decision_separable_test.cpp).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "inference/diagnosis.hpp"
#include "inference/domain.hpp"
#include "inference/goal_action.hpp"
#include "inference/knowledge.hpp"
#include "inference/state.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate {

struct DecisionResult {
  std::vector<GoalAction> candidates;
  std::vector<std::string> objects;  // tree levels
  std::vector<GoalAction> chosen;    // in tree order
  double score = 0.0;
  InferenceTree tree;
  StageStats stats;
};

// What the decision rules are matched against; also the planner's starting knowledge.
FactBase decision_facts(const Domain& domain, const WorldState& state,
                        const DiagnosisResult& diagnosis);

// The object a goal action acts on (its goal action schema's `object` parameter), e.g. soda.
std::string object_of(const Domain& domain, const Term& goal);

std::vector<GoalAction> candidate_goal_actions(const Domain& domain, const FactBase& facts);

// Under Weighing::kBonusLessCost, each candidate's expected cost and value (see GoalAction);
// under the paper's weighing, nothing.
void weigh_candidates(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                      std::vector<GoalAction>& candidates);

struct DecisionOptions {
  std::size_t full_tree_limit = 4096;  // build the whole tree up to this many paths
  std::string robot_at;  // where the robot is, for Weighing::kBonusLessCost (decide(state) sets it)
  StopCondition stop;    // polled by the power set baseline (the others are linear or bounded)
};

DecisionResult decide(const Domain& domain, const WorldState& state,
                      const DiagnosisResult& diagnosis, const DecisionOptions& options = {});
// The same on facts already gathered by decision_facts() (the cycle reuses them to plan).
DecisionResult decide(const Domain& domain, const FactBase& facts, const DiagnosisResult& diagnosis,
                      const DecisionOptions& options = {});

// The original implementation's way, as a baseline: grade every subset of the candidates.
// Stopped by options.stop: stats.exhausted = false, the best subset graded so far.
DecisionResult decide_exhaustive(const Domain& domain, const WorldState& state,
                                 const DiagnosisResult& diagnosis,
                                 const DecisionOptions& options = {});

}  // namespace situate
