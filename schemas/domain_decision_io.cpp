// The domain's decision-making section: bonuses, weighing, the rules, and their goals checked
// against the planning section's goal actions.
#include "schemas/domain_reader.hpp"

namespace situate::domain_reading {

void DomainReader::read_decision(const json& j, DecisionSpec& s) {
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

void DomainReader::check_decision_goals(const DecisionSpec& s, const PlanningSpec& planning) const {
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

}  // namespace situate::domain_reading
