#pragma once
// The exact method: the best hypothesis under the ranking, without building every ordering.
//
// With contexts, a hypothesis's score depends only on the choices: each observed fact's
// explanation, and for each unaccounted item one explanation at one unobserved context, or lost.
// Count, prior and support features add up per choice; the distribution feature
// sum_g |h_g - r_g| is bounded below by excess + max(0, deficit - M) (counts only grow, and each
// of the M facts still to come lowers the deficit by at most one). With one penalised
// distribution feature (weight w < 0) and one fact per action, a tighter bound: each remaining
// choice scores at most its best value + w unless it closes a deficit (then at most value - w),
// and at most deficit_g choices close one in group g (at most the whole deficit in all): the best
// gains under those caps are added.
//
// Branch and bound over the choices (observed facts, then items in report order; options tried
// best-first by their value given the current counts) keeps the incumbent under the ranking's
// full order (score, route, key); a subtree is cut when its bound is below the best score by more
// than kTie, or, when it can only tie and travel obeys the triangle inequality, when the route
// through the contexts it already visits is longer than the incumbent's (routes.hpp), or, when it
// visits the incumbent's contexts and can add none, when no completion's key can be smaller
// (key_bound.hpp). Routes are
// computed only for hypotheses that tie on score, each first against a cheap lower bound and
// then only up to the incumbent's length. Two unreported items (equal rank) never share a
// context, as in the tree.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "inference/diagnosis/key_bound.hpp"
#include "inference/diagnosis/problem.hpp"
#include "inference/diagnosis/routes.hpp"
#include "inference/diagnosis/step.hpp"
#include "inference/domain.hpp"
#include "inference/stop.hpp"
#include "inference/tree.hpp"

namespace situate::diagnosis {

class BranchAndBound {
 public:
  BranchAndBound(const Domain& domain, const Problem& p) : domain_(domain), p_(p) {}

  // Sets up the choices and the route table; false when the method does not apply (no
  // contexts, or a route table that does not apply), or when `stop` stopped it.
  bool prepare(StopCheck& stop);

  // Searches every assignment, cutting by the bounds; false when stopped from outside or after
  // `budget` nodes (0: no budget). Stopped with an incumbent, chosen_path() is the incumbent's.
  // Its first incumbent is an answer (StopCheck::answered).
  bool run(StopCheck& stop, std::size_t budget = 0);
  bool over_budget() const { return over_budget_; }

  // The chosen hypothesis as a tree path (backwards in time), and where it puts each
  // unaccounted item (`placed`: its context or -1).
  Path chosen_path(std::vector<int>& placed);

  // After a run that was stopped: the incumbent's score (none before the first assignment), and
  // an upper bound on every assignment's score: the incumbent's, and the bounds of the subtrees
  // left unexplored (the one being searched when the stop came included).
  std::optional<double> score_found() const;
  double score_bound() const;
  // Before any choice: an upper bound on every assignment's score.
  double root_bound() const;

  const StageStats& stats() const { return stats_; }
  std::size_t assignments() const { return leaves_; }  // complete assignments reached
  std::size_t memory_bytes() const;

 private:
  struct Option {
    int context = -1;                       // -1: the item is lost
    const Explanation* e = nullptr;         // null when lost
    double value = 0.0;                     // weighted count, prior and support features
    std::vector<std::pair<int, int>> incs;  // (distribution slot, group) per produced fact
    std::string token;                      // "action@context " in the sequence key
    int token_index = -1;                   // its place in option_tokens_ (-1 when lost)
    int group = -1;                         // the one group it adds to (refined bound only)
  };
  struct Choice {
    int item = -1;  // unaccounted item, or -1 for an observed fact
    int dup = -1;   // for items sharing their report rank: the rank's index, else -1
    std::vector<Option> options;
    double base = 0.0;                          // refined bound: best value not closing a deficit
    std::vector<std::pair<int, double>> gains;  // and per group, the gain of closing one there,
                                                // dearest first
  };
  struct DistSlot {  // a distribution feature, its groups as the problem numbers them
    double weight = 0.0;
    std::vector<int> reported{};  // per group
  };
  struct Incumbent {
    double score = 0.0;
    std::vector<int> choice{};
    PointSet mask{};
    double route = 0.0;
    bool route_known = false;
    std::string key{};
    std::vector<int> order{};  // the contexts it visits in time order, the end last
    bool key_known = false;
  };

  Option make_option(int c, const Explanation* e);
  bool search_order(StopCheck& stop);
  bool prepare_refined_bound(StopCheck& stop);
  bool prepare_suffix_bounds(StopCheck& stop);
  std::pair<std::vector<int>, std::string> smallest_key(const std::vector<int>& choice,
                                                        const PointSet& W, double route_min);
  bool key_may_beat(std::size_t next);
  double incumbent_route();
  const std::string& incumbent_key();
  double distribution_score() const;
  double bound(std::size_t i) const;
  double refined_bound(std::size_t i);
  void apply(const Option& o, int sign);
  void leaf();
  bool allowed(const Choice& ch, const Option& o) const;
  void place(const Choice& ch, const Option& o, int sign);
  void branch(std::size_t i);
  bool halted() const { return over_budget_ || (stop_ && stop_->reason() != StopReason::kNone); }

  const Domain& domain_;
  const Problem& p_;
  Routes routes_;
  StopCheck* stop_ = nullptr;
  std::size_t budget_ = 0;  // nodes, 0: none
  bool over_budget_ = false;
  StageStats stats_;

  std::vector<DistSlot> slots_;
  std::vector<Choice> choices_;           // in the order searched
  std::vector<std::size_t> token_order_;  // the choices in their own order (facts, then items)
  std::vector<std::size_t> rank_;         // per choice searched: its place in that order
  std::vector<PointSet> suffix_points_;   // the points the choices from i on may visit
  std::vector<std::string> visit_;        // per context, its visit token
  KeyBound key_bound_;
  std::vector<KeyBound::Token> placed_tokens_;
  // Every option's token, choice by choice in the order searched, and where each choice's
  // tokens begin: the tokens the choices from i on may add are those from tokens_from_[i] on.
  std::vector<KeyBound::Token> option_tokens_;
  std::vector<std::size_t> tokens_from_;
  std::vector<int> placed_token_;  // per choice made: its option's token_index
  bool refined_ = false;
  // The refined bound's tables: per group, every choice that can gain there, dearest first and
  // equal gains by choice (so that the choices from i on are found by halving within a run of
  // equal gains, not stepped to); and its scratch.
  struct GroupGain {
    double gain;
    std::size_t choice;
    std::size_t run_end;  // the end of this entry's run of equal gains in its list
  };
  // The first entry of `list` at or after `at` whose choice is i or later (its size: none).
  static std::size_t from_choice(const std::vector<GroupGain>& list, std::size_t at, std::size_t i);
  std::vector<std::vector<GroupGain>> by_group_;
  std::vector<double> gains_;  // per remaining choice, its dearest gain in a group still short
  std::vector<double> suffix_value_, suffix_base_;
  std::vector<std::vector<int>> suffix_facts_;
  // The search's state along the current assignment.
  std::vector<std::vector<std::pair<double, std::size_t>>> order_;  // per depth, reused
  std::vector<std::vector<int>> counts_;
  std::vector<int> excess_, deficit_;
  std::vector<int> ctx_items_;
  std::vector<char> dup_used_;
  std::size_t dup_groups_ = 0;
  PointSet base_mask_{}, mask_{};
  std::vector<int> choice_;
  double value_ = 0.0;
  std::size_t leaves_ = 0;
  bool have_inc_ = false;
  double unexplored_ = -std::numeric_limits<double>::infinity();  // bounds left when stopped
  double root_bound_ = std::numeric_limits<double>::infinity();
  Incumbent inc_;
};

}  // namespace situate::diagnosis
