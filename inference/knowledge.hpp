#pragma once
// A set of ground facts and conjunctive queries over it: the knowledge every stage consults
// (the domain's static facts, what the robot knows, what a diagnosis hypothesizes).
#include <functional>
#include <set>
#include <vector>

#include "inference/term.hpp"

namespace situate {

class FactBase {
 public:
  void add(Term fact) { facts_.insert(std::move(fact)); }
  bool erase(const Term& fact) { return facts_.erase(fact) > 0; }
  bool contains(const Term& fact) const { return facts_.count(fact) > 0; }
  std::size_t size() const { return facts_.size(); }
  const std::set<Term>& facts() const { return facts_; }

  // Is some fact matched by `pattern` under `b`? (`b` is not extended.)
  bool holds(const Term& pattern, const Bindings& b) const;

  // Every extension of `b` that satisfies all `positive` literals and none of `negative`
  // (negation as failure, checked once the positive ones have bound their variables).
  // `visit` returns false to stop early.
  void solve(const std::vector<Term>& positive, const std::vector<Term>& negative, Bindings b,
             const std::function<bool(const Bindings&)>& visit) const;

  std::vector<Bindings> all_solutions(const std::vector<Term>& positive,
                                      const std::vector<Term>& negative, const Bindings& b) const;

  // The same for conditions as a task writes them: not(X) is the negative literal X.
  void solve_conditions(const std::vector<Term>& conditions, Bindings b,
                        const std::function<bool(const Bindings&)>& visit) const;

 private:
  bool solve_from(const std::vector<Term>& positive, std::size_t i,
                  const std::vector<Term>& negative, Bindings& b,
                  const std::function<bool(const Bindings&)>& visit) const;
  std::set<Term> facts_;
};

}  // namespace situate
