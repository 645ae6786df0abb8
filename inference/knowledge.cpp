#include "inference/knowledge.hpp"

namespace situate {

bool FactBase::holds(const Term& pattern, const Bindings& b) const {
  const Term p = substitute(pattern, b);
  if (p.is_ground()) return contains(p);
  Bindings scratch = b;
  // Facts are ordered by functor first, so only the facts of one predicate are scanned.
  for (auto it = facts_.lower_bound(Term(p.functor));
       it != facts_.end() && it->functor == p.functor; ++it)
    if (match(p, *it, scratch)) return true;
  return false;
}

bool FactBase::solve_from(const std::vector<Term>& positive, std::size_t i,
                          const std::vector<Term>& negative, Bindings& b,
                          const std::function<bool(const Bindings&)>& visit) const {
  if (i == positive.size()) {
    for (const auto& n : negative)
      if (holds(n, b)) return true;  // this solution fails; keep looking
    return visit(b);
  }
  const Term p = substitute(positive[i], b);
  if (p.is_ground()) return contains(p) ? solve_from(positive, i + 1, negative, b, visit) : true;
  for (auto it = facts_.lower_bound(Term(p.functor));
       it != facts_.end() && it->functor == p.functor; ++it) {
    const std::size_t mark = b.size();
    if (match(p, *it, b)) {
      if (!solve_from(positive, i + 1, negative, b, visit)) return false;
      b.truncate(mark);
    }
  }
  return true;
}

void FactBase::solve(const std::vector<Term>& positive, const std::vector<Term>& negative,
                     Bindings b, const std::function<bool(const Bindings&)>& visit) const {
  solve_from(positive, 0, negative, b, visit);
}

void FactBase::solve_conditions(const std::vector<Term>& conditions, Bindings b,
                                const std::function<bool(const Bindings&)>& visit) const {
  std::vector<Term> pos, neg;
  for (const auto& c : conditions) {
    if (c.functor == "not" && c.arity() == 1)
      neg.push_back(c.args[0]);
    else
      pos.push_back(c);
  }
  solve(pos, neg, std::move(b), visit);
}

std::vector<Bindings> FactBase::all_solutions(const std::vector<Term>& positive,
                                              const std::vector<Term>& negative,
                                              const Bindings& b) const {
  std::vector<Bindings> out;
  solve(positive, negative, b, [&](const Bindings& s) {
    out.push_back(s);
    return true;
  });
  return out;
}

}  // namespace situate
