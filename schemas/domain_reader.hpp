#pragma once
// The domain file's reader, inside schemas/ only: parse_domain (domain_io.cpp) runs it after
// the schema. Its parts live by concept: places and things (domain_places_io.cpp), skills and
// what the robot reports (domain_skills_io.cpp), what it says (domain_phrases_io.cpp),
// diagnosis, decision making and planning (domain_{diagnosis,decision,planning}_io.cpp). The reader
// stops at the first fault.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "inference/domain.hpp"
#include "inference/result.hpp"
#include "schemas/json_io.hpp"

namespace situate::domain_reading {

using nlohmann::json;

// With dozens of checks, one exception type thrown by fail() and caught in parse_domain keeps
// each check to a line; it never leaves the reader.
struct Fault {
  Error error;
};

// A JSON pointer being built: Ptr("/planning") / "primitives" / 2 -> "/planning/primitives/2".
struct Ptr {
  std::string s;
  Ptr operator/(std::string_view token) const { return {pointer_join(s, token)}; }
  Ptr operator/(std::size_t index) const { return {pointer_join(s, index)}; }
};

// Name -> index of its entry, for unique ids and for resolving references.
using Index = std::map<std::string, std::size_t, std::less<>>;

inline bool is_variable_name(std::string_view s) {
  return !s.empty() && (s[0] == '_' || (s[0] >= 'A' && s[0] <= 'Z'));
}

inline bool contains(const std::vector<std::string>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// The variables of all `terms`, without `_`.
inline std::set<std::string> variables_of_all(const std::vector<Term>& terms) {
  std::set<std::string> out;
  for (const auto& t : terms)
    for (auto& v : variables_of(t)) out.insert(std::move(v));
  return out;
}

// "customer, shelf1, shelf2" (the first few), to help fix a wrong reference.
std::string known_names(const Index& index);

class DomainReader {
 public:
  explicit DomainReader(const std::string& source) : source_(source) {}

  Domain read(const json& j);

 private:
  // kFact: ground; kPattern: anything but a bare variable; kAny: any term (`_` counts all).
  enum class Use { kFact, kPattern, kAny };

  [[noreturn]] void fail(const Ptr& p, std::string message) const;
  Term term(const json& j, const Ptr& p, Use use = Use::kPattern) const;
  // The terms under `key` of `obj`, or none when the key is absent.
  std::vector<Term> terms(const json& obj, const char* key, const Ptr& p,
                          Use use = Use::kPattern) const;
  // Registers entry `i` of `list` under `id` (its field `field`); ids are unique per kind.
  void add_id(Index& index, const std::string& id, std::size_t i, const Ptr& list, const char* kind,
              const char* field = "id") const;
  void require_known(const Index& index, const std::string& name, const Ptr& p,
                     const char* kind) const;

  // Places and things (domain_places_io.cpp).
  void read_locations(const json& list, Domain& d);
  void read_travel_costs(const json& list, Domain& d);
  void read_categories(const json& list, Domain& d);
  void read_items(const json& list, Domain& d);
  void read_catalogue(const json& j, Domain& d);
  void read_robot(const json& j, Domain& d);

  // Skills, failure kinds, what perception sees (domain_skills_io.cpp).
  void read_skills(const json& j, Domain& d);
  void read_failure_kinds(const json& j, Domain& d);
  void read_perceivable(const json& j, Domain& d);
  void bind_skill(Domain& d, PrimitiveSchema& prim, const json& j, std::size_t i);

  // What the robot says (domain_phrases_io.cpp).
  void read_phrases(const json& j, Domain& d);

  // Diagnosis (domain_diagnosis_io.cpp) and decision making (domain_decision_io.cpp).
  void read_diagnosis(const json& j, DiagnosisSpec& s);
  void read_decision(const json& j, DecisionSpec& s);
  void check_decision_goals(const DecisionSpec& s, const PlanningSpec& planning) const;

  // Planning (domain_planning_io.cpp).
  std::vector<std::string> read_params(const json& list, const Ptr& p) const;
  void require_param(const std::vector<std::string>& params, const std::string& name, const Ptr& p,
                     const std::string& owner) const;
  ValueSpec value_spec(const json& j, const Ptr& p, const PrimitiveSchema& prim) const;
  void read_planning(const json& j, Domain& d);
  PrimitiveSchema read_primitive(const json& j, std::size_t i);
  void check_primitive(const PrimitiveSchema& prim, std::size_t i) const;
  void check_arity(const Term& t, const Ptr& p) const;
  void check_immediately_after_cycles(const std::vector<PrimitiveSchema>& prims) const;
  GoalActionSchema read_goal_action(const json& j, std::size_t i);
  void check_success_attributes(const Domain& d) const;

  const std::string& source_;
  Index locations_, categories_, items_, primitives_, goal_actions_;
  std::map<std::string, std::size_t, std::less<>> primitive_params_;  // name -> arity
};

}  // namespace situate::domain_reading
