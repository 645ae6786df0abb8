#pragma once
// Explanations: the actions of the unseen agent that would have produced a fact seen (rules
// A -> O of the domain's diagnosis), with what each contributes to the scoring.
#include <optional>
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

// How a thing seen at a context is a fact: through the domain's observes pattern (on(I,N)),
// with the visit's variable bound to the context and the pattern's first other variable to the
// thing; the thing itself when the domain has no such pattern. Made once per diagnosis, since
// it is asked for every item at every context.
class SeenFact {
 public:
  explicit SeenFact(const DiagnosisSpec& spec);
  // The fact `seen` is at `context`.
  Term at(const Term& seen, const std::string& context) const;
  // The thing a fact of the pattern is about (I of on(I,N)); null when `fact` is not of the
  // pattern, or the pattern has no context and thing.
  std::optional<Term> thing(const Term& fact) const;
  // The visit's variable (context_variable).
  const std::string& context_var() const { return ctx_var_; }

 private:
  const DiagnosisSpec& spec_;
  std::string ctx_var_;
  std::string thing_var_;  // "" without a pattern, or when it binds nothing but the context
};

}  // namespace situate::diagnosis
