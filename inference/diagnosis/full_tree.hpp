#pragma once
// The paper's diagnosis tree. Working backwards in time from the current observation, each node
// adds one earlier action of the unseen agent: an action that explains an observed fact through a
// rule A -> O, a visit (move) that opens the context in which such actions happened, or an
// element of the set S of possible actions on unobserved contexts and unaccounted items. "A move
// cannot be preceded by a move": every visit is followed by at least one action in its context.
// Every context is visited at most once; an observed context's segment holds exactly its observed
// facts (in the order seen), an observed empty context is never visited, and the current
// observation's segment is the latest. Within one context the actions follow the order of the
// assistant's report, strictly (a symmetry the tree does not branch over; so two unreported
// items, which share the last rank, never share a context). In a domain without contexts (the
// puddle) the tree explains the facts seen one by one, in any order of rules.
//
// Every node where all observations are explained and the earliest action is a visit is a
// complete hypothesis; items it does not place are hypothesized lost. The tree is the reference
// method (search: every complete hypothesis ranked, up to a node budget) and, beside the exact
// method, the picture shown to the operator (display, then graft of the chosen path).
#include <cstdint>
#include <string>
#include <vector>

#include "inference/diagnosis.hpp"
#include "inference/diagnosis/problem.hpp"
#include "inference/diagnosis/step.hpp"
#include "inference/domain.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::diagnosis {

class FullTree {
 public:
  // Builds into `tree`, which it does not own.
  FullTree(const Domain& domain, const Problem& p, InferenceTree& tree);

  // The whole tree up to `budget` nodes, every complete hypothesis ranked (ranking.hpp); the best
  // is marked chosen. False when stopped from outside (then the best so far is, if any).
  // Its first best hypothesis is an answer (StopCheck::answered).
  bool search(std::size_t budget, StopCheck& stop);

  // The tree for display only, up to `budget` nodes: complete nodes are marked, none is chosen,
  // and a cut costs no exactness.
  void display(std::size_t budget);

  // Finds `path` (backwards in time) in the tree, adding the nodes the cut left out, and marks it
  // complete with `h` and chosen.
  void graft(const Path& path, const Hypothesis& h);

  bool found() const { return have_best_; }
  const Hypothesis& best() const { return best_; }
  const StageStats& stats() const { return stats_; }
  std::size_t hypotheses() const { return hypotheses_; }  // complete nodes reached

 private:
  void grow(std::size_t budget, bool display);  // from the root, the path empty
  bool budget_left();
  TreeNode step_node(std::int32_t parent, const Step& s) const;
  void descend(std::int32_t parent, const Step& s);
  void open_segment(std::int32_t parent, int c);
  void expand(std::int32_t id);
  void expand_free(std::int32_t id);
  bool all_observed_explained() const;
  void mark_complete(std::int32_t id, const Hypothesis& h);
  void evaluate(std::int32_t id);

  const Domain& domain_;
  const DiagnosisSpec& spec_;
  const Problem& p_;
  InferenceTree& tree_;
  StopCheck* stop_ = nullptr;  // polled in search; the display tree is bounded by its budget
  std::size_t budget_ = 0;
  bool display_ = false;
  StageStats stats_;
  std::size_t hypotheses_ = 0;

  // The path being expanded, and what it has done so far.
  Path path_;
  std::vector<bool> visited_;   // per context
  std::vector<int> placed_;     // per unaccounted item: its context, or -1
  int open_ = -1;               // the context of the segment being filled, or -1
  int open_pos_ = 0;            // actions in it so far
  int last_rank_ = 0;           // the report rank of its latest placed item
  std::vector<double> counts_;  // hypothesis_of's scratch, reused by every evaluation

  bool have_best_ = false;
  Hypothesis best_;
  std::string best_key_;
  std::int32_t best_node_ = -1;
};

}  // namespace situate::diagnosis
