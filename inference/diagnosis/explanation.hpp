#pragma once
// Explanations: the actions of the unseen agent that would have produced a fact seen (rules
// A -> O of the domain's diagnosis), with what each contributes to the scoring.
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/knowledge.hpp"
#include "inference/term.hpp"

namespace situate::diagnosis {

struct Explanation {
  Term action;
  std::vector<Term> produces;
  double prior = 0.0;
  int support = 0;
  // Per scoring feature, computed once: whether a count feature matches the action, and the groups
  // of a distribution feature its produced facts fall in.
  std::vector<char> matches;
  std::vector<std::vector<int>> groups;
};

// The explanations of `fact` seen in `context` (bound to the visit's variable, if any).
std::vector<Explanation> explain(const DiagnosisSpec& spec, const std::string& ctx_var,
                                 const FactBase& kb, const Term& fact, const std::string& context);

// The variable a visit binds, e.g. N in move(N).
std::string context_variable(const DiagnosisSpec& spec);

// The fact a seen thing is at `context`, through the domain's observes pattern (on(I,N)); the
// seen term itself when there is none.
Term seen_fact(const DiagnosisSpec& spec, const std::string& ctx_var, const Term& seen,
               const std::string& context);

}  // namespace situate::diagnosis
