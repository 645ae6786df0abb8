#include "inference/diagnosis/explanation.hpp"

#include <algorithm>

namespace situate::diagnosis {

std::vector<Explanation> explain(const DiagnosisSpec& spec, const std::string& ctx_var,
                                 const FactBase& kb, const Term& fact, const std::string& context) {
  std::vector<Explanation> out;
  for (const auto& rule : spec.rules) {
    for (const auto& produced : rule.produces) {
      Bindings b;
      if (!ctx_var.empty() && !context.empty()) b.bind(ctx_var, Term(context));
      if (!match(produced, fact, b)) continue;
      kb.solve(rule.requires_, rule.unless, b, [&](const Bindings& s) {
        Explanation e;
        e.action = substitute(rule.action, s);
        if (!e.action.is_ground()) return true;
        for (const auto& p : rule.produces) {
          Term t = substitute(p, s);
          if (t.is_ground()) e.produces.push_back(std::move(t));
        }
        e.prior = rule.prior;
        for (const auto& f : rule.supported_by)
          if (kb.holds(f, s)) ++e.support;
        const bool dup = std::any_of(out.begin(), out.end(),
                                     [&](const Explanation& x) { return x.action == e.action; });
        if (!dup) out.push_back(std::move(e));
        return true;
      });
    }
  }
  return out;
}

std::string context_variable(const DiagnosisSpec& spec) {
  if (!spec.visit) return {};
  const auto vars = variables_of(*spec.visit);
  return vars.empty() ? std::string{} : vars.front();
}

Term seen_fact(const DiagnosisSpec& spec, const std::string& ctx_var, const Term& seen,
               const std::string& context) {
  if (!spec.observes) return seen;
  // observes is e.g. on(I,N): the seen thing binds its first non-context variable.
  Bindings b;
  if (!ctx_var.empty()) b.bind(ctx_var, Term(context));
  for (const auto& v : variables_of(*spec.observes)) {
    if (v == ctx_var) continue;
    b.bind(v, seen);
    break;
  }
  return substitute(*spec.observes, b);
}

}  // namespace situate::diagnosis
