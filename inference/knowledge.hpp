#pragma once
// A set of ground facts and conjunctive queries over it: the knowledge every stage consults
// (the domain's static facts, what the robot knows, what a diagnosis hypothesizes).
#include <functional>
#include <set>
#include <unordered_set>
#include <vector>

#include "inference/term.hpp"

namespace situate {

// The facts are kept in order (functor first, so that a predicate's facts are together for the
// queries that scan them) and also hashed, for the ground questions (is belongs(soda,shelf2)
// a fact?) that a diagnosis asks for every item at every shelf.
class FactBase {
 public:
  FactBase() = default;
  FactBase(const FactBase& other) : facts_(other.facts_) { reindex(); }
  FactBase& operator=(const FactBase& other) {
    if (this != &other) {
      facts_ = other.facts_;
      reindex();
    }
    return *this;
  }
  // A set moved keeps its nodes, so the index still points into them.
  FactBase(FactBase&&) noexcept = default;
  FactBase& operator=(FactBase&&) noexcept = default;
  ~FactBase() = default;

  void add(Term fact) {
    const auto [it, fresh] = facts_.insert(std::move(fact));
    if (fresh) index_.insert(&*it);
  }
  bool erase(const Term& fact) {
    const auto it = facts_.find(fact);
    if (it == facts_.end()) return false;
    index_.erase(&*it);
    facts_.erase(it);
    return true;
  }
  bool contains(const Term& fact) const { return index_.count(&fact) > 0; }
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
  void reindex() {
    index_.clear();
    index_.reserve(facts_.size());
    for (const auto& f : facts_) index_.insert(&f);
  }
  struct Hash {
    std::size_t operator()(const Term* t) const noexcept { return TermHash{}(*t); }
  };
  struct Same {
    bool operator()(const Term* a, const Term* b) const { return *a == *b; }
  };
  std::set<Term> facts_;
  std::unordered_set<const Term*, Hash, Same> index_;  // into facts_'s nodes
};

}  // namespace situate
