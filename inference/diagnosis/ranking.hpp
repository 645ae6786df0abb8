#pragma once
// Ranking the hypotheses (the paper's "most likely" diagnosis). A hypothesis is scored by the
// domain's weighted scoring features; higher scores rank first, scores within kTie tie; ties go
// to the shorter route for the agent (from its origin, through the contexts in time order, the
// current one last; within kTie), then to the alphabetically first sequence key (the
// time-ordered "action@context " tokens, visits included).
//
// Both methods rank by this order: the paper's full tree through ranks_before() on whole
// hypotheses, the exact branch and bound through the same three keys computed incrementally.
#include <string>
#include <vector>

#include "inference/diagnosis.hpp"
#include "inference/diagnosis/problem.hpp"
#include "inference/diagnosis/step.hpp"
#include "inference/domain.hpp"

namespace situate::diagnosis {

inline constexpr double kTie = 1e-9;  // scores and routes closer than this are equal

// The time-ordered "action@context " tokens of the hypothesis's actions, visits included.
std::string sequence_key(const Hypothesis& h);

// Whether `h` ranks before `best` (whose key is `best_key`): a higher score, then a shorter
// route, then a smaller sequence key. The key of `h` is computed only on a tie.
bool ranks_before(const Hypothesis& h, const Hypothesis& best, const std::string& best_key);

// The hypothesis a path stands for: its scoring features, score and route, and when
// `with_actions` also its actions in time order and where it puts each unaccounted item
// (`placed`: per unaccounted item, its context or -1 for lost). `counts` is scratch memory the
// caller may keep between calls (the full tree evaluates every complete node).
Hypothesis hypothesis_of(const Domain& domain, const Problem& p, const Path& path,
                         const std::vector<int>& placed, bool with_actions,
                         std::vector<double>& counts);
Hypothesis hypothesis_of(const Domain& domain, const Problem& p, const Path& path,
                         const std::vector<int>& placed, bool with_actions);

}  // namespace situate::diagnosis
