#include "inference/primitive_effects.hpp"

#include <algorithm>

namespace situate {

std::optional<Bindings> bind_primitive(const PrimitiveSchema& prim, const Term& action) {
  const std::vector<std::string>* names = nullptr;
  if (action.arity() == prim.params.size())
    names = &prim.params;
  else if (action.arity() == prim.label.size())
    names = &prim.label;
  else
    return std::nullopt;
  Bindings b;
  for (std::size_t i = 0; i < names->size(); ++i) {
    const Term var((*names)[i]);
    if (!match(var, action.args[i], b))
      return std::nullopt;  // the same parameter twice, differently
  }
  return b;
}

std::optional<Bindings> primitive_applies(const PrimitiveSchema& prim, const FactBase& kb,
                                          Bindings b, const std::string& robot_at) {
  if (prim.at && !robot_at.empty()) {
    const Term at(*prim.at);
    if (at.is_variable()) {
      if (!match(at, Term(robot_at), b)) return std::nullopt;  // bound elsewhere to another place
    } else if (*prim.at != robot_at) {
      return std::nullopt;
    }
  }
  std::optional<Bindings> first;
  kb.solve(prim.pre, prim.pre_not, std::move(b), [&](const Bindings& s) {
    first = s;
    return false;
  });
  return first;
}

bool kept_by_robot_state(const Term& f) {
  return (f.functor == "robot_at" && f.arity() == 1) ||
         (f.functor == "holding" && f.arity() == 2) || (f.functor == "free" && f.arity() == 1) ||
         (f.functor == "believed_at" && f.arity() == 2);
}

FactChange apply_effects(const PrimitiveSchema& prim, const Bindings& b, std::vector<Term>& facts) {
  FactChange change;
  for (const auto& d : prim.del) {
    const Term pattern = substitute(d, b);
    if (kept_by_robot_state(pattern)) continue;
    std::erase_if(facts, [&](const Term& f) {
      Bindings m;
      if (!match(pattern, f, m)) return false;
      change.deleted.push_back(f);
      return true;
    });
  }
  for (const auto& a : prim.add) {
    Term fact = substitute(a, b);
    if (!fact.is_ground() || kept_by_robot_state(fact)) continue;  // add lists are ground under pre
    if (std::find(facts.begin(), facts.end(), fact) == facts.end()) {
      change.added.push_back(fact);
      facts.push_back(std::move(fact));
    }
  }
  return change;
}

const PrimitiveSchema* primitive_for_skill(const Domain& domain, const Term& skill) {
  for (const auto& p : domain.planning.primitives)
    if (p.skill.functor == skill.functor && p.skill.arity() == skill.arity()) return &p;
  return nullptr;
}

std::optional<PerformedBy> performed_by(const Domain& domain, const Term& skill) {
  PerformedBy p{primitive_for_skill(domain, skill), {}};
  if (!p.primitive || !match(p.primitive->skill, skill, p.bindings)) return std::nullopt;
  return p;
}

}  // namespace situate
