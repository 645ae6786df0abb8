#include "schemas/domain_json.hpp"

#include <fstream>

namespace situate {
namespace {

using nlohmann::json;

json terms_json(const std::vector<Term>& terms) {
  json out = json::array();
  for (const auto& t : terms) out.push_back(t.str());
  return out;
}

json strings_json(const std::vector<std::string>& list) {
  json out = json::array();
  for (const auto& s : list) out.push_back(s);
  return out;
}

json robot_json(const RobotSpec& r) {
  json j = {{"arms", strings_json(r.arms)}, {"home", r.home}};
  if (!r.handover.empty()) j["handover"] = strings_json(r.handover);
  return j;
}

// A constant is written as a number; a per-item value as {attribute, of, default}.
json value_json(const ValueSpec& v) {
  if (v.attribute.empty()) return v.constant;
  return {{"attribute", v.attribute}, {"of", v.of}, {"default", v.fallback}};
}

json diagnosis_json(const DiagnosisSpec& s) {
  json j = {{"agent", s.agent}, {"max_tree_nodes", s.max_tree_nodes}};
  if (s.visit) j["visit"] = s.visit->str();
  if (!s.contexts.empty()) j["contexts"] = strings_json(s.contexts);
  if (s.origin) j["origin"] = *s.origin;
  if (s.observes) j["observes"] = s.observes->str();
  json rules = json::array();
  for (const auto& r : s.rules) {
    json jr = {
        {"action", r.action.str()}, {"produces", terms_json(r.produces)}, {"prior", r.prior}};
    if (!r.requires_.empty()) jr["requires"] = terms_json(r.requires_);
    if (!r.unless.empty()) jr["unless"] = terms_json(r.unless);
    if (!r.supported_by.empty()) jr["supported_by"] = terms_json(r.supported_by);
    rules.push_back(std::move(jr));
  }
  j["rules"] = std::move(rules);
  json hs = json::array();
  for (const auto& h : s.scoring) {
    json jh = {{"name", h.name}, {"weight", h.weight}};
    switch (h.kind) {
      case ScoringFeature::Kind::kCount:
        jh["count"] = terms_json(h.patterns);
        break;
      case ScoringFeature::Kind::kDistribution:
        jh["distribution"] = h.patterns.at(0).str();
        break;
      case ScoringFeature::Kind::kPrior:
        jh["prior"] = true;
        break;
      case ScoringFeature::Kind::kSupport:
        jh["support"] = true;
        break;
    }
    hs.push_back(std::move(jh));
  }
  j["heuristics"] = std::move(hs);
  return j;
}

json decision_json(const DecisionSpec& s) {
  json bonuses = json::object();
  for (const auto& [name, value] : s.bonuses) bonuses[name] = value;
  json rules = json::array();
  for (const auto& r : s.rules) {
    json jr = {{"name", r.name},
               {"if", terms_json(r.premises)},
               {"then", r.goal.str()},
               {"bonus", r.bonus}};
    if (!r.unless.empty()) jr["unless"] = terms_json(r.unless);
    rules.push_back(std::move(jr));
  }
  json j = {{"bonuses", std::move(bonuses)},
            {"one_action_per_object", s.one_action_per_object},
            {"rules", std::move(rules)}};
  if (s.weighing == DecisionSpec::Weighing::kBonusLessCost) {
    j["weigh"] = "bonus_less_cost";
    j["cost_weight"] = s.cost_weight;
  }
  return j;
}

json primitive_json(const PrimitiveSchema& p) {
  json j = {{"name", p.name},
            {"params", strings_json(p.params)},
            {"label", strings_json(p.label)},
            {"repeatable", p.repeatable},
            {"success", value_json(p.success)},
            {"time", value_json(p.time)},
            {"reward", value_json(p.reward)}};
  if (p.moves_robot_to) j["moves_robot_to"] = *p.moves_robot_to;
  if (p.at) j["at"] = *p.at;
  if (!p.pre.empty()) j["pre"] = terms_json(p.pre);
  if (!p.pre_not.empty()) j["pre_not"] = terms_json(p.pre_not);
  if (!p.add.empty()) j["add"] = terms_json(p.add);
  if (!p.del.empty()) j["del"] = terms_json(p.del);
  if (!p.not_after.empty()) j["not_after"] = strings_json(p.not_after);
  if (p.immediately_after) j["immediately_after"] = p.immediately_after->str();
  if (!p.skill.functor.empty()) j["skill"] = p.skill.str();
  if (p.event) j["event"] = p.event->str();
  if (!p.failure_events.empty()) {
    json on = json::object();
    for (const auto& [kind, event] : p.failure_events) on[kind] = event.str();
    j["on_failure"] = std::move(on);
  }
  return j;
}

json planning_json(const PlanningSpec& s) {
  json prims = json::array();
  for (const auto& p : s.primitives) prims.push_back(primitive_json(p));
  json goals = json::array();
  for (const auto& g : s.goal_actions) {
    json jg = {{"name", g.name},
               {"params", strings_json(g.params)},
               {"object", g.object},
               {"steps", terms_json(g.steps)}};
    if (!g.where.empty()) jg["where"] = terms_json(g.where);
    goals.push_back(std::move(jg));
  }
  return {{"risk_weight", s.risk_weight},
          {"time_per_distance", s.time_per_distance},
          {"max_nodes", s.max_nodes},
          {"max_memory_mb", s.max_memory_mb},
          {"carry", {{"fact", s.carry_fact}, {"weight", s.carry_weight}}},
          {"primitives", std::move(prims)},
          {"goal_actions", std::move(goals)}};
}

}  // namespace

json domain_to_json(const Domain& d) {
  json locations = json::array();
  for (const auto& l : d.locations)
    locations.push_back({{"id", l.id}, {"position", {l.position.x(), l.position.y()}}});
  // Costs are stored both ways; each pair is written once, from the smaller id.
  json travel = json::array();
  for (const auto& [pair, cost] : d.travel_costs)
    if (pair.first < pair.second)
      travel.push_back({{"from", pair.first}, {"to", pair.second}, {"cost", cost}});
  json categories = json::array();
  for (const auto& c : d.categories) categories.push_back({{"id", c.id}, {"location", c.location}});
  json items = json::array();
  for (const auto& it : d.items) {
    json ji = {{"id", it.id}, {"category", it.category}};
    if (!it.attributes.empty()) {
      json attrs = json::object();
      for (const auto& [name, value] : it.attributes) attrs[name] = value;
      ji["attributes"] = std::move(attrs);
    }
    items.push_back(std::move(ji));
  }
  json j = {{"name", d.name},
            {"description", d.description},
            {"locations", std::move(locations)},
            {"categories", std::move(categories)},
            {"items", std::move(items)},
            {"robot", robot_json(d.robot)},
            {"facts", terms_json(d.facts)},
            {"diagnosis", diagnosis_json(d.diagnosis)},
            {"decision", decision_json(d.decision)},
            {"planning", planning_json(d.planning)}};
  if (!travel.empty()) j["travel_costs"] = std::move(travel);
  if (d.catalogue.size() != d.items.size()) j["catalogue"] = strings_json(d.catalogue);
  if (!d.skills.empty()) {
    json skills = json::array();
    for (const auto& s : d.skills) {
      json js = {{"name", s.name}, {"params", strings_json(s.params)}};
      if (!s.description.empty()) js["description"] = s.description;
      skills.push_back(std::move(js));
    }
    j["skills"] = std::move(skills);
  }
  if (!d.failure_kinds.empty()) {
    json kinds = json::array();
    for (const auto& [name, description] : d.failure_kinds) {
      json jk = {{"name", name}};
      if (!description.empty()) jk["description"] = description;
      kinds.push_back(std::move(jk));
    }
    j["failure_kinds"] = std::move(kinds);
  }
  if (!d.perceivable.empty()) {
    json seen = json::array();
    for (const auto& v : d.perceivable) {
      json jv = {{"fact", v.pattern.str()}};
      if (v.at) jv["at"] = *v.at;
      seen.push_back(std::move(jv));
    }
    j["perceivable"] = std::move(seen);
  }
  if (!d.phrases.empty()) {
    json phrases = json::object();
    for (const auto& p : d.phrases) phrases[p.pattern.str()] = p.text;
    j["phrases"] = std::move(phrases);
  }
  return j;
}

Result<bool> write_json_file(const nlohmann::json& j, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{path, "", "cannot open the file for writing"};
  out << j.dump(2) << '\n';
  out.close();
  if (!out) return Error{path, "", "cannot write the file"};
  return true;
}

}  // namespace situate
