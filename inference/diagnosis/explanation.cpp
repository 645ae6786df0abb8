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

SeenFact::SeenFact(const DiagnosisSpec& spec) : spec_(spec), ctx_var_(context_variable(spec)) {
  if (!spec.observes) return;
  for (const auto& v : variables_of(*spec.observes))
    if (v != ctx_var_) {
      thing_var_ = v;
      break;
    }
}

Term SeenFact::at(const Term& seen, const std::string& context) const {
  if (!spec_.observes) return seen;
  Bindings b;
  if (!ctx_var_.empty()) b.bind(ctx_var_, Term(context));
  if (!thing_var_.empty()) b.bind(thing_var_, seen);
  return substitute(*spec_.observes, b);
}

std::optional<Term> SeenFact::thing(const Term& fact) const {
  if (thing_var_.empty() || ctx_var_.empty()) return std::nullopt;
  Bindings b;
  if (!match(*spec_.observes, fact, b)) return std::nullopt;
  const Term* t = b.find(thing_var_);
  return t ? std::optional<Term>(*t) : std::nullopt;
}

}  // namespace situate::diagnosis
