#pragma once
// Terms in the paper's notation: atoms (`soda`), variables (`Item`, `_`) and compound terms
// (`bring(soda,shelf2)`). They name actions, observations, beliefs and the patterns of rules
// and expectations. Printing gives the contract's action strings: lower case, no spaces.
#include <compare>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "inference/result.hpp"

namespace situate {

struct Term {
  std::string functor;     // atom name, or variable name when is_variable()
  std::vector<Term> args;  // empty for atoms and variables

  Term() = default;
  explicit Term(std::string f, std::vector<Term> a = {})
      : functor(std::move(f)), args(std::move(a)) {}

  // A variable starts with an upper-case letter or '_'; `_` alone matches anything, unbound.
  bool is_variable() const;
  bool is_anonymous() const { return functor == "_"; }
  bool is_atom() const { return args.empty() && !is_variable(); }
  bool is_ground() const;
  std::size_t arity() const { return args.size(); }

  std::string str() const;
  friend bool operator==(const Term&, const Term&) = default;
  friend std::strong_ordering operator<=>(const Term& a, const Term& b);
};

// Parses one term. The error's pointer is empty; its message names the column (1-based).
Result<Term> parse_term(std::string_view text);

// Variable bindings produced by matching; small, so a flat vector.
class Bindings {
 public:
  const Term* find(std::string_view var) const;
  void bind(std::string var, Term value) {
    if (items_.empty()) items_.reserve(kFirst);  // one allocation for a rule's few variables
    items_.emplace_back(std::move(var), std::move(value));
  }
  std::size_t size() const { return items_.size(); }
  void truncate(std::size_t n) { items_.resize(n); }
  const std::vector<std::pair<std::string, Term>>& items() const { return items_; }

 private:
  static constexpr std::size_t kFirst = 4;
  std::vector<std::pair<std::string, Term>> items_;
};

// One-way matching of a pattern (with variables) against a ground term, extending `b`.
// On failure `b` is left as it was.
bool match(const Term& pattern, const Term& ground, Bindings& b);

// Replaces bound variables; unbound ones stay as they are.
Term substitute(const Term& pattern, const Bindings& b);

// The variables of a pattern, in first-occurrence order, without `_`.
std::vector<std::string> variables_of(const Term& pattern);

struct TermHash {
  std::size_t operator()(const Term& t) const noexcept;
};

}  // namespace situate
