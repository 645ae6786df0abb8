#include "schemas/domain_io.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include "inference/unit.hpp"
#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"

namespace situate {
namespace {

using nlohmann::json;

// The reader stops at the first fault. With dozens of checks, one exception type thrown by
// fail() and caught in parse_domain keeps each check to a line; it never leaves this file.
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

bool is_variable_name(std::string_view s) {
  return !s.empty() && (s[0] == '_' || (s[0] >= 'A' && s[0] <= 'Z'));
}

bool contains(const std::vector<std::string>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// The variables of all `terms`, without `_`.
std::set<std::string> variables_of_all(const std::vector<Term>& terms) {
  std::set<std::string> out;
  for (const auto& t : terms)
    for (auto& v : variables_of(t)) out.insert(std::move(v));
  return out;
}

// "customer, shelf1, shelf2" (the first few), to help fix a wrong reference.
std::string known_names(const Index& index) {
  constexpr std::size_t kShown = 12;
  std::string out;
  std::size_t n = 0;
  for (const auto& [name, unused] : index) {
    if (n == kShown) return out + ", ...";
    if (n++) out += ", ";
    out += name;
  }
  return out;
}

// Why a primitive's skill is refused; the skill's name follows.
constexpr const char* kNotPerformable =
    "is not a usual robot skill (navigate/1, perceive/0-1, grasp/1, release/1, say/1) and the "
    "domain's skills do not declare ";

std::string number(double v) {
  return json(v).dump();
}

class DomainReader {
 public:
  explicit DomainReader(const std::string& source) : source_(source) {}

  Domain read(const json& j) {
    Domain d;
    d.name = j.at("name").get<std::string>();
    d.description = j.value("description", "");
    read_locations(j.at("locations"), d);
    if (j.contains("travel_costs")) read_travel_costs(j["travel_costs"], d);
    if (j.contains("categories")) read_categories(j["categories"], d);
    if (j.contains("items")) read_items(j["items"], d);
    read_catalogue(j, d);
    read_robot(j.at("robot"), d);
    d.facts = terms(j, "facts", Ptr{}, Use::kFact);
    read_skills(j, d);
    read_perceivable(j, d);
    read_failure_kinds(j, d);
    read_diagnosis(j.at("diagnosis"), d.diagnosis);
    read_decision(j.at("decision"), d.decision);
    read_planning(j.at("planning"), d);
    // These need the goal actions and primitives, read after the decision section.
    check_decision_goals(d.decision, d.planning);
    check_success_attributes(d);
    return d;
  }

 private:
  // kFact: ground; kPattern: anything but a bare variable; kAny: any term (`_` counts all).
  enum class Use { kFact, kPattern, kAny };

  [[noreturn]] void fail(const Ptr& p, std::string message) const {
    throw Fault{Error{source_, p.s, std::move(message)}};
  }

  Term term(const json& j, const Ptr& p, Use use = Use::kPattern) const {
    auto t = parse_term_at(j.get<std::string>(), source_, p.s);
    if (!t) throw Fault{t.error()};
    if (use == Use::kFact && !t->is_ground()) {
      fail(p, "a fact must be ground (no variables): '" + t->str() + "'");
    }
    if (use == Use::kPattern && t->is_variable()) {
      fail(p,
           "a bare variable '" + t->str() + "' is not allowed here; write a term such as on(I,N)");
    }
    return std::move(t).value();
  }

  // The terms under `key` of `obj`, or none when the key is absent.
  std::vector<Term> terms(const json& obj, const char* key, const Ptr& p,
                          Use use = Use::kPattern) const {
    std::vector<Term> out;
    if (!obj.contains(key)) return out;
    const json& list = obj[key];
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(term(list[i], p / key / i, use));
    return out;
  }

  // Registers entry `i` of `list` under `id` (its field `field`); ids are unique per kind.
  void add_id(Index& index, const std::string& id, std::size_t i, const Ptr& list, const char* kind,
              const char* field = "id") const {
    const auto [it, fresh] = index.emplace(id, i);
    if (!fresh) {
      fail(list / i / field, std::string("duplicate ") + kind + " '" + id + "' (first at " +
                                 (list / it->second).s + ")");
    }
  }

  void require_known(const Index& index, const std::string& name, const Ptr& p,
                     const char* kind) const {
    if (index.find(name) == index.end()) {
      fail(p,
           std::string("unknown ") + kind + " '" + name + "' (known: " + known_names(index) + ")");
    }
  }

  // --- Places and things ----------------------------------------------------------------

  void read_locations(const json& list, Domain& d) {
    const Ptr p{"/locations"};
    for (std::size_t i = 0; i < list.size(); ++i) {
      Location loc;
      loc.id = list[i].at("id").get<std::string>();
      add_id(locations_, loc.id, i, p, "location");
      const json& pos = list[i].at("position");
      loc.position = Eigen::Vector2d(pos[0].get<double>(), pos[1].get<double>());
      d.locations.push_back(std::move(loc));
    }
  }

  void read_travel_costs(const json& list, Domain& d) {
    const Ptr p{"/travel_costs"};
    std::map<std::pair<std::string, std::string>, std::size_t> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto from = list[i].at("from").get<std::string>();
      const auto to = list[i].at("to").get<std::string>();
      require_known(locations_, from, p / i / "from", "location");
      require_known(locations_, to, p / i / "to", "location");
      if (from == to) fail(p / i / "to", "a travel cost from '" + from + "' to itself");
      // Costs hold both ways, so a pair may be given once.
      const auto key = std::minmax(from, to);
      const auto [it, fresh] = seen.emplace(std::make_pair(key.first, key.second), i);
      if (!fresh) {
        fail(p / i, "the travel cost between '" + from + "' and '" + to + "' is already given at " +
                        (p / it->second).s);
      }
      const double cost = list[i].at("cost").get<double>();
      d.travel_costs[{from, to}] = cost;
      d.travel_costs[{to, from}] = cost;
    }
  }

  void read_categories(const json& list, Domain& d) {
    const Ptr p{"/categories"};
    for (std::size_t i = 0; i < list.size(); ++i) {
      Category c;
      c.id = list[i].at("id").get<std::string>();
      add_id(categories_, c.id, i, p, "category");
      c.location = list[i].at("location").get<std::string>();
      require_known(locations_, c.location, p / i / "location", "location");
      d.categories.push_back(std::move(c));
    }
  }

  void read_items(const json& list, Domain& d) {
    const Ptr p{"/items"};
    for (std::size_t i = 0; i < list.size(); ++i) {
      Item item;
      item.id = list[i].at("id").get<std::string>();
      if (has_unit_suffix(item.id))
        fail(p / i / "id", "an item id may not end in '.' and digits ('" + item.id +
                               "'): that names a unit of a product (soda.2)");
      add_id(items_, item.id, i, p, "item");
      item.category = list[i].at("category").get<std::string>();
      require_known(categories_, item.category, p / i / "category", "category");
      if (list[i].contains("attributes")) {
        for (const auto& [name, value] : list[i]["attributes"].items()) {
          item.attributes[name] = value.get<double>();
        }
      }
      d.items.push_back(std::move(item));
    }
  }

  void read_catalogue(const json& j, Domain& d) {
    if (!j.contains("catalogue")) {
      for (const auto& item : d.items) d.catalogue.push_back(item.id);
      return;
    }
    const json& list = j["catalogue"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      auto id = list[i].get<std::string>();
      require_known(items_, id, Ptr{"/catalogue"} / i, "item");
      if (contains(d.catalogue, id))
        fail(Ptr{"/catalogue"} / i, "item '" + id + "' is listed twice");
      d.catalogue.push_back(std::move(id));
    }
  }

  void read_skills(const json& j, Domain& d) {
    if (!j.contains("skills")) return;
    const json& list = j["skills"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Ptr p = Ptr{"/skills"} / i;
      SkillSpec s;
      s.name = list[i].at("name").get<std::string>();
      if (usual_skill(s.name, 0) || usual_skill(s.name, 1))
        fail(p / "name",
             "'" + s.name + "' is a usual skill of every robot; it needs no declaration");
      if (d.skill(s.name)) fail(p / "name", "skill '" + s.name + "' is declared twice");
      if (list[i].contains("params")) s.params = list[i]["params"].get<std::vector<std::string>>();
      s.description = list[i].value("description", "");
      d.skills.push_back(std::move(s));
    }
  }

  void read_failure_kinds(const json& j, Domain& d) {
    if (!j.contains("failure_kinds")) return;
    const json& list = j["failure_kinds"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Ptr p = Ptr{"/failure_kinds"} / i / "name";
      auto name = list[i].at("name").get<std::string>();
      if (parse_failure_kind(name))
        fail(p, "'" + name + "' is a usual failure kind; it needs no declaration");
      if (d.declares_failure(FailureKind(name)))
        fail(p, "failure kind '" + name + "' is declared twice");
      d.failure_kinds.emplace_back(std::move(name), list[i].value("description", ""));
    }
  }

  void read_perceivable(const json& j, Domain& d) {
    if (!j.contains("perceivable")) return;
    const json& list = j["perceivable"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Ptr p = Ptr{"/perceivable"} / i;
      Perceivable v;
      v.pattern = term(list[i].at("fact"), p / "fact");
      if (list[i].contains("at")) {
        v.at = list[i]["at"].get<std::string>();
        const auto vars = variables_of(v.pattern);
        if (!contains(vars, *v.at))
          fail(p / "at", "'" + *v.at + "' is not a variable of '" + v.pattern.str() + "'");
      }
      d.perceivable.push_back(std::move(v));
    }
  }

  // The skill that performs a primitive: given, or the default (PrimitiveSchema::skill). A
  // skill that is neither a usual one nor declared is refused, the default too (a primitive
  // `search` without a skill is no perception: the robot would be asked for a skill `search`
  // it does not have); its arguments may only use the primitive's parameters and the
  // variables its pre binds.
  void bind_skill(Domain& d, PrimitiveSchema& prim, const json& j, std::size_t i) {
    const Ptr p = Ptr{"/planning/primitives"} / i;
    if (j.contains("event")) prim.event = term(j["event"], p / "event");
    if (j.contains("on_failure"))
      for (const auto& [kind, event] : j["on_failure"].items()) {
        const Ptr kp = p / "on_failure" / kind;
        if (!d.declares_failure(FailureKind(kind)))
          fail(kp,
               "'" + kind +
                   "' is neither a usual failure kind nor one the domain declares (failure_kinds)");
        prim.failure_events.emplace(kind, term(event, kp));
      }
    if (!j.contains("skill")) {
      if (prim.moves_robot_to) {
        prim.skill = Term("navigate", {Term(*prim.moves_robot_to)});
        return;
      }
      std::vector<Term> args;
      for (const auto& v : prim.label) args.emplace_back(v);
      prim.skill = Term(prim.name, std::move(args));
      if (!usual_skill(prim.name, prim.skill.arity()) && !d.skill(prim.name))
        fail(p / "skill",
             "primitive '" + prim.name + "' names no skill, and its default '" + prim.skill.str() +
                 "' (its own name over its label) " + kNotPerformable + "'" + prim.name +
                 "'; give the skill that performs it (\"skill\": \"perceive(I)\", ...) "
                 "or declare it under skills");
      return;
    }
    prim.skill = term(j["skill"], p / "skill");
    if (!usual_skill(prim.skill.functor, prim.skill.arity()) && !d.skill(prim.skill.functor))
      fail(p / "skill",
           "'" + prim.skill.str() + "' " + kNotPerformable + "'" + prim.skill.functor + "'");
    auto bound = variables_of_all(prim.pre);
    bound.insert(prim.params.begin(), prim.params.end());
    if (prim.at && is_variable_name(*prim.at)) bound.insert(*prim.at);
    for (const auto& v : variables_of(prim.skill))
      if (!bound.count(v))
        fail(p / "skill", "variable '" + v + "' of the skill '" + prim.skill.str() +
                              "' is neither a parameter of primitive '" + prim.name +
                              "' nor bound by its pre");
  }

  void read_robot(const json& j, Domain& d) {
    const Ptr p{"/robot"};
    const json& arms = j.at("arms");
    for (std::size_t i = 0; i < arms.size(); ++i) {
      auto arm = arms[i].get<std::string>();
      if (contains(d.robot.arms, arm)) fail(p / "arms" / i, "arm '" + arm + "' is listed twice");
      d.robot.arms.push_back(std::move(arm));
    }
    d.robot.home = j.at("home").get<std::string>();
    require_known(locations_, d.robot.home, p / "home", "location");
    if (j.contains("handover")) {
      const json& h = j.at("handover");
      for (std::size_t i = 0; i < h.size(); ++i) {
        auto place = h[i].get<std::string>();
        require_known(locations_, place, p / "handover" / i, "location");
        if (contains(d.robot.handover, place))
          fail(p / "handover" / i, "'" + place + "' is listed twice");
        d.robot.handover.push_back(std::move(place));
      }
    }
  }

  // --- Diagnosis ------------------------------------------------------------------------

  void read_diagnosis(const json& j, DiagnosisSpec& s) {
    const Ptr p{"/diagnosis"};
    s.agent = j.at("agent").get<std::string>();
    if (j.contains("visit")) s.visit = term(j["visit"], p / "visit");
    if (j.contains("contexts")) {
      const json& list = j["contexts"];
      for (std::size_t i = 0; i < list.size(); ++i) {
        auto c = list[i].get<std::string>();
        require_known(locations_, c, p / "contexts" / i, "location");
        if (contains(s.contexts, c))
          fail(p / "contexts" / i, "context '" + c + "' is listed twice");
        s.contexts.push_back(std::move(c));
      }
    }
    if (s.visit && s.contexts.empty()) {
      fail(p / "visit", "a visit needs the contexts the agent goes to (diagnosis.contexts)");
    }
    if (j.contains("origin")) {
      s.origin = j["origin"].get<std::string>();
      require_known(locations_, *s.origin, p / "origin", "location");
    }
    if (j.contains("observes")) s.observes = term(j["observes"], p / "observes");

    const json& rules = j.at("rules");
    for (std::size_t i = 0; i < rules.size(); ++i) {
      const json& r = rules[i];
      const Ptr rp = p / "rules" / i;
      DiagnosisRule rule;
      rule.action = term(r.at("action"), rp / "action");
      rule.produces = terms(r, "produces", rp);
      rule.requires_ = terms(r, "requires", rp);
      rule.unless = terms(r, "unless", rp);
      rule.supported_by = terms(r, "supported_by", rp);
      rule.prior = r.value("prior", 0.0);
      s.rules.push_back(std::move(rule));
    }

    const json& features = j.at("heuristics");  // the paper's word for the scoring features
    for (std::size_t i = 0; i < features.size(); ++i) {
      const json& f = features[i];
      const Ptr fp = p / "heuristics" / i;
      ScoringFeature feature;
      feature.name = f.at("name").get<std::string>();
      feature.weight = f.at("weight").get<double>();
      // The schema lets exactly one of these through.
      if (f.contains("count")) {
        feature.kind = ScoringFeature::Kind::kCount;
        feature.patterns = terms(f, "count", fp, Use::kAny);
      } else if (f.contains("distribution")) {
        feature.kind = ScoringFeature::Kind::kDistribution;
        feature.patterns.push_back(term(f["distribution"], fp / "distribution", Use::kAny));
      } else if (f.contains("prior")) {
        feature.kind = ScoringFeature::Kind::kPrior;
      } else {
        feature.kind = ScoringFeature::Kind::kSupport;
      }
      s.scoring.push_back(std::move(feature));
    }
    if (j.contains("max_tree_nodes")) s.max_tree_nodes = j["max_tree_nodes"].get<std::size_t>();
  }

  // --- Decision making ------------------------------------------------------------------

  void read_decision(const json& j, DecisionSpec& s) {
    const Ptr p{"/decision"};
    for (const auto& [name, value] : j.at("bonuses").items()) s.bonuses[name] = value.get<double>();
    s.one_action_per_object = j.value("one_action_per_object", true);
    if (j.contains("weigh")) {
      const std::string w = j.at("weigh").get<std::string>();
      if (w == "bonus")
        s.weighing = DecisionSpec::Weighing::kBonus;
      else if (w == "bonus_less_cost")
        s.weighing = DecisionSpec::Weighing::kBonusLessCost;
      else
        fail(p / "weigh", "unknown weighing '" + w + "' (known: bonus, bonus_less_cost)");
    }
    if (j.contains("cost_weight")) {
      if (s.weighing != DecisionSpec::Weighing::kBonusLessCost)
        fail(p / "cost_weight", "cost_weight needs \"weigh\": \"bonus_less_cost\"");
      s.cost_weight = j.at("cost_weight").get<double>();
    }
    const json& rules = j.at("rules");
    for (std::size_t i = 0; i < rules.size(); ++i) {
      const json& r = rules[i];
      const Ptr rp = p / "rules" / i;
      DecisionRule rule;
      rule.name = r.at("name").get<std::string>();
      rule.premises = terms(r, "if", rp);
      rule.unless = terms(r, "unless", rp);
      rule.goal = term(r.at("then"), rp / "then");
      rule.bonus = r.at("bonus").get<std::string>();
      if (s.bonuses.find(rule.bonus) == s.bonuses.end()) {
        std::string known;
        for (const auto& [name, unused] : s.bonuses) known += (known.empty() ? "" : ", ") + name;
        fail(rp / "bonus", "unknown bonus '" + rule.bonus + "' (known: " + known + ")");
      }
      // A goal variable the premises do not bind would reach the planner unbound.
      const auto bound = variables_of_all(rule.premises);
      for (const auto& v : variables_of(rule.goal)) {
        if (bound.count(v) == 0) {
          fail(rp / "then", "variable '" + v + "' of '" + rule.goal.str() +
                                "' is not bound by the rule's premises (if)");
        }
      }
      s.rules.push_back(std::move(rule));
    }
  }

  void check_decision_goals(const DecisionSpec& s, const PlanningSpec& planning) const {
    for (std::size_t i = 0; i < s.rules.size(); ++i) {
      const Term& goal = s.rules[i].goal;
      const Ptr p = Ptr{"/decision/rules"} / i / "then";
      const auto it = goal_actions_.find(goal.functor);
      if (it == goal_actions_.end()) {
        fail(p, "unknown goal action '" + goal.functor + "' (known: " + known_names(goal_actions_) +
                    ")");
      }
      const auto& params = planning.goal_actions[it->second].params;
      if (params.size() != goal.arity()) {
        fail(p, "goal action '" + goal.functor + "' takes " + std::to_string(params.size()) +
                    " arguments, '" + goal.str() + "' gives " + std::to_string(goal.arity()));
      }
    }
  }

  // --- Planning -------------------------------------------------------------------------

  // Parameter names, each once.
  std::vector<std::string> read_params(const json& list, const Ptr& p) const {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < list.size(); ++i) {
      auto name = list[i].get<std::string>();
      if (contains(out, name)) fail(p / i, "parameter '" + name + "' appears twice");
      out.push_back(std::move(name));
    }
    return out;
  }

  void require_param(const std::vector<std::string>& params, const std::string& name, const Ptr& p,
                     const std::string& owner) const {
    if (!contains(params, name)) {
      std::string known;
      for (const auto& q : params) known += (known.empty() ? "" : ", ") + q;
      fail(p, "'" + name + "' is not a parameter of " + owner + " (parameters: " + known + ")");
    }
  }

  ValueSpec value_spec(const json& j, const Ptr& p, const PrimitiveSchema& prim) const {
    ValueSpec v;
    if (j.is_number()) {
      v.constant = j.get<double>();
      return v;
    }
    v.attribute = j.at("attribute").get<std::string>();
    v.of = j.at("of").get<std::string>();
    require_param(prim.params, v.of, p / "of", "primitive '" + prim.name + "'");
    v.fallback = j.at("default").get<double>();
    return v;
  }

  // After the skills and failure kinds: each primitive's skill and failure events refer to them.
  void read_planning(const json& j, Domain& d) {
    PlanningSpec& s = d.planning;
    const Ptr p{"/planning"};
    s.risk_weight = j.at("risk_weight").get<double>();
    s.time_per_distance = j.at("time_per_distance").get<double>();
    if (j.contains("max_nodes")) s.max_nodes = j["max_nodes"].get<std::size_t>();
    if (j.contains("max_memory_mb")) s.max_memory_mb = j["max_memory_mb"].get<std::size_t>();
    if (j.contains("carry")) {
      s.carry_fact = j["carry"].at("fact").get<std::string>();
      s.carry_weight = j["carry"].at("weight").get<double>();
    }

    const json& prims = j.at("primitives");
    for (std::size_t i = 0; i < prims.size(); ++i) {
      s.primitives.push_back(read_primitive(prims[i], i));
      bind_skill(d, s.primitives.back(), prims[i], i);
    }
    for (std::size_t i = 0; i < prims.size(); ++i) check_primitive(s.primitives[i], i);
    check_immediately_after_cycles(s.primitives);

    const json& goals = j.at("goal_actions");
    for (std::size_t i = 0; i < goals.size(); ++i)
      s.goal_actions.push_back(read_goal_action(goals[i], i));
  }

  PrimitiveSchema read_primitive(const json& j, std::size_t i) {
    const Ptr list{"/planning/primitives"};
    const Ptr p = list / i;
    PrimitiveSchema prim;
    prim.name = j.at("name").get<std::string>();
    add_id(primitives_, prim.name, i, list, "primitive", "name");
    const std::string owner = "primitive '" + prim.name + "'";
    prim.params = read_params(j.at("params"), p / "params");
    primitive_params_[prim.name] = prim.params.size();
    if (j.contains("label")) {
      const json& label = j["label"];
      for (std::size_t k = 0; k < label.size(); ++k) {
        auto name = label[k].get<std::string>();
        require_param(prim.params, name, p / "label" / k, owner);
        prim.label.push_back(std::move(name));
      }
    } else {
      prim.label = prim.params;
    }
    if (j.contains("moves_robot_to")) {
      prim.moves_robot_to = j["moves_robot_to"].get<std::string>();
      require_param(prim.params, *prim.moves_robot_to, p / "moves_robot_to", owner);
    }
    if (j.contains("at")) prim.at = j["at"].get<std::string>();
    prim.pre = terms(j, "pre", p);
    prim.pre_not = terms(j, "pre_not", p);
    prim.add = terms(j, "add", p);
    prim.del = terms(j, "del", p);
    if (j.contains("not_after")) prim.not_after = j["not_after"].get<std::vector<std::string>>();
    if (j.contains("immediately_after"))
      prim.immediately_after = term(j["immediately_after"], p / "immediately_after");
    prim.repeatable = j.value("repeatable", false);
    prim.success = value_spec(j.at("success"), p / "success", prim);
    prim.time = value_spec(j.at("time"), p / "time", prim);
    if (j.contains("reward")) prim.reward = value_spec(j.at("reward"), p / "reward", prim);
    return prim;
  }

  // Checks that need every primitive's name.
  void check_primitive(const PrimitiveSchema& prim, std::size_t i) const {
    const Ptr p = Ptr{"/planning/primitives"} / i;
    const std::string owner = "primitive '" + prim.name + "'";
    for (std::size_t k = 0; k < prim.not_after.size(); ++k) {
      require_known(primitives_, prim.not_after[k], p / "not_after" / k, "primitive");
    }
    if (prim.immediately_after) {
      const Term& after = *prim.immediately_after;
      const Ptr ap = p / "immediately_after";
      require_known(primitives_, after.functor, ap, "primitive");
      check_arity(after, ap);
      for (const auto& v : variables_of(after)) require_param(prim.params, v, ap, owner);
    }
    // Variables of pre bind existentially; add, del and `at` may use them or the parameters.
    auto bound = variables_of_all(prim.pre);
    bound.insert(prim.params.begin(), prim.params.end());
    if (prim.at) {
      if (is_variable_name(*prim.at)) {
        if (bound.count(*prim.at) == 0) {
          fail(p / "at",
               "'" + *prim.at + "' is neither a parameter of " + owner + " nor bound by its pre");
        }
      } else {
        require_known(locations_, *prim.at, p / "at", "location");
      }
    }
    for (const char* key : {"add", "del"}) {
      const auto& list = std::string_view(key) == "add" ? prim.add : prim.del;
      for (std::size_t k = 0; k < list.size(); ++k) {
        for (const auto& v : variables_of(list[k])) {
          if (bound.count(v) == 0) {
            fail(p / key / k, "variable '" + v + "' of '" + list[k].str() +
                                  "' is neither a parameter of " + owner + " nor bound by its pre");
          }
        }
      }
    }
  }

  // `t` names a primitive; its argument count must match that primitive's parameters.
  void check_arity(const Term& t, const Ptr& p) const {
    const std::size_t want = primitive_params_.at(t.functor);
    if (want != t.arity()) {
      fail(p, "primitive '" + t.functor + "' takes " + std::to_string(want) + " arguments, '" +
                  t.str() + "' gives " + std::to_string(t.arity()));
    }
  }

  // "A right after B" chains must end: each primitive has at most one immediately_after, so
  // following them from each primitive either stops or comes back round.
  void check_immediately_after_cycles(const std::vector<PrimitiveSchema>& prims) const {
    const std::size_t n = prims.size();
    std::vector<std::size_t> next(n, n);  // n: no constraint
    for (std::size_t i = 0; i < n; ++i) {
      if (prims[i].immediately_after) next[i] = primitives_.at(prims[i].immediately_after->functor);
    }
    for (std::size_t start = 0; start < n; ++start) {
      std::vector<std::size_t> path;
      std::size_t at = start;
      while (at != n && std::find(path.begin(), path.end(), at) == path.end()) {
        path.push_back(at);
        at = next[at];
      }
      if (at == n) continue;
      // `at` is on a cycle; report it from its first primitive in file order.
      std::vector<std::size_t> cycle(std::find(path.begin(), path.end(), at), path.end());
      std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
      std::string names;
      for (const std::size_t k : cycle) names += prims[k].name + " -> ";
      names += prims[cycle.front()].name;
      fail(Ptr{"/planning/primitives"} / cycle.front() / "immediately_after",
           "the immediately_after constraints form a cycle (" + names +
               "): no plan can satisfy them");
    }
  }

  GoalActionSchema read_goal_action(const json& j, std::size_t i) {
    const Ptr list{"/planning/goal_actions"};
    const Ptr p = list / i;
    GoalActionSchema g;
    g.name = j.at("name").get<std::string>();
    add_id(goal_actions_, g.name, i, list, "goal action", "name");
    if (primitives_.count(g.name) != 0) {
      fail(p / "name", "goal action '" + g.name + "' has the name of a primitive");
    }
    const std::string owner = "goal action '" + g.name + "'";
    g.params = read_params(j.at("params"), p / "params");
    g.object = j.at("object").get<std::string>();
    require_param(g.params, g.object, p / "object", owner);
    g.where = terms(j, "where", p);
    g.steps = terms(j, "steps", p);
    auto bound = variables_of_all(g.where);
    bound.insert(g.params.begin(), g.params.end());
    for (std::size_t k = 0; k < g.steps.size(); ++k) {
      const Term& step = g.steps[k];
      const Ptr sp = p / "steps" / k;
      require_known(primitives_, step.functor, sp, "primitive");
      check_arity(step, sp);
      for (const auto& v : variables_of(step)) {
        if (bound.count(v) == 0) {
          fail(sp, "variable '" + v + "' of step '" + step.str() + "' is neither a parameter of " +
                       owner + " nor bound by its where");
        }
      }
    }
    return g;
  }

  // An item attribute read as a success probability must be one.
  void check_success_attributes(const Domain& d) const {
    for (const auto& prim : d.planning.primitives) {
      const std::string& attr = prim.success.attribute;
      if (attr.empty()) continue;
      for (std::size_t i = 0; i < d.items.size(); ++i) {
        const auto it = d.items[i].attributes.find(attr);
        if (it != d.items[i].attributes.end() && !(it->second >= 0.0 && it->second <= 1.0)) {
          fail(Ptr{"/items"} / i / "attributes" / attr,
               "'" + attr + "' is the success probability of primitive '" + prim.name +
                   "', so it must be between 0 and 1, found " + number(it->second));
        }
      }
    }
  }

  const std::string& source_;
  Index locations_, categories_, items_, primitives_, goal_actions_;
  std::map<std::string, std::size_t, std::less<>> primitive_params_;  // name -> arity
};

}  // namespace

Result<Domain> parse_domain(const nlohmann::json& j, const std::string& source) {
  if (auto e = validate(j, schemas::domain_schema_json, source)) return *e;
  try {
    return DomainReader(source).read(j);
  } catch (const Fault& f) {
    return f.error;
  } catch (const nlohmann::json::exception& e) {
    // The schema admitted something the reader did not expect: a bug, but still a value.
    return Error{source, "", std::string("cannot read the domain: ") + e.what()};
  }
}

Result<Domain> load_domain_file(const std::string& path) {
  auto j = read_json_file(path);
  if (!j) return j.error();
  return parse_domain(*j, path);
}

}  // namespace situate
