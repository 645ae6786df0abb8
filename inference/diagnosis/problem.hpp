#pragma once
// The diagnosis problem, read only once built: what was seen, context by context in time order,
// with every fact's explanations; the unaccounted items (expected somewhere, seen nowhere) with
// their explanations at each unobserved context; the set S of candidate actions; and what the
// scoring needs (each explanation annotated per scoring feature, the reported distribution).
// Both methods, the paper's full tree and the exact branch and bound, read it.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "inference/diagnosis/explanation.hpp"
#include "inference/domain.hpp"
#include "inference/knowledge.hpp"
#include "inference/state.hpp"
#include "inference/stop.hpp"

namespace situate::diagnosis {

class Problem {
 public:
  Problem(const Domain& d, const WorldState& s);

  // Reads the observations and explains them; false (and `error`) when no rule explains a fact
  // seen, or (with `error` empty) when `stop` stopped it. It reserves on `stop` the time that
  // freeing what it holds will take, so that a diagnosis stopped at a deadline ends by it.
  bool build(StopCheck& stop);

  // An item's rank in the assistant's report; unreported items come after, all on one rank.
  int rank_of(const std::string& item) const;
  int context_index(const std::string& id) const;  // -1: not a context
  Bindings context_binding(int c) const;           // the visit's variable bound to context c
  Term visit_action(int c) const;                  // the visit of context c, e.g. move(shelf2)

  const DiagnosisSpec& spec;
  const WorldState& state;
  FactBase kb;            // the domain's static facts, the state's units and facts
  std::string ctx_var;    // the visit's variable (N in move(N)), or ""
  bool segments = false;  // contexts and visits: the segmented tree; else the free one
  std::string error;

  // With segments, per context: observed?, the facts seen (latest observation, report order),
  // each fact's explanations; the current context (the last observation's), or -1.
  std::vector<bool> observed;
  std::vector<std::vector<Term>> facts;
  std::vector<std::vector<std::vector<Explanation>>> fact_expl;
  int current = -1;
  std::vector<std::string> unaccounted;                          // in report order
  std::vector<int> unaccounted_rank;                             // rank_of each
  std::vector<std::vector<std::vector<Explanation>>> item_expl;  // [item][context], unobserved only
  std::vector<std::string> candidates;  // the set S, as action strings (context in @)
  std::vector<bool> initially_visited;  // contexts seen empty: never visited
  // Without segments: every fact seen and its explanations.
  std::vector<Term> free_facts;
  std::vector<std::vector<Explanation>> free_expl;

  // Per distribution feature: the reported count per group (the reported groups first, in
  // their order, then the others as the explanations name them).
  std::vector<std::vector<double>> dist_rep;

 private:
  void prepare_segments(StopCheck& stop);
  void prepare_free(StopCheck& stop);
  // A distribution feature's pattern and the variable whose value is the group.
  struct GroupPattern {
    Term pattern;
    std::string var;  // "": one group, "*"
    // The group of `fact`, "" when it does not match.
    std::string key(const Term& fact) const;
  };
  void annotate(Explanation& e);
  int dist_group(std::size_t h, const std::string& key);
  bool annotate_explanations(StopCheck& stop);  // false when stopped
  // Counts `more` explanations held, and reserves their freeing (and the exact method's options
  // made from them) on `stop`: 0.6 us each, from 0.2-0.5 us measured on this machine (98,000
  // at 100 shelves took 19-40 ms to free), and at least a quarter of the time the build has
  // taken so far, so that the reserve grows on a slower machine (freeing took an eighth to a
  // sixth of the build's time here, the exact method's options included, whatever the speed).
  void held(StopCheck& stop, std::size_t more);
  static constexpr std::int64_t kFreeNsPerExplanation = 600;
  static constexpr double kFreeShareOfBuild = 0.25;
  std::size_t explanations_ = 0;
  std::size_t helds_ = 0;  // calls, to read the clock every so often
  StopCondition::Clock::time_point started_{};
  StopCondition::Clock::duration build_reserve_{};  // the quarter, as last measured

  std::vector<std::unordered_map<std::string, int>> dist_index_;  // per feature: group -> index
  SeenFact seen_;
  std::vector<GroupPattern> groups_;           // per scoring feature (a distribution's, else empty)
  std::unordered_map<std::string, int> rank_;  // each reported item's first place in the report
};

}  // namespace situate::diagnosis
