// The domain's planning section: primitives (parameters, pre/add/del, ordering constraints,
// success, time and reward) and goal actions with their steps.
#include "schemas/domain_reader.hpp"

namespace situate::domain_reading {
namespace {

std::string number(double v) {
  return json(v).dump();
}

}  // namespace

// Parameter names, each once.
std::vector<std::string> DomainReader::read_params(const json& list, const Ptr& p) const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    auto name = list[i].get<std::string>();
    if (contains(out, name)) fail(p / i, "parameter '" + name + "' appears twice");
    out.push_back(std::move(name));
  }
  return out;
}

void DomainReader::require_param(const std::vector<std::string>& params, const std::string& name,
                                 const Ptr& p, const std::string& owner) const {
  if (!contains(params, name)) {
    std::string known;
    for (const auto& q : params) known += (known.empty() ? "" : ", ") + q;
    fail(p, "'" + name + "' is not a parameter of " + owner + " (parameters: " + known + ")");
  }
}

ValueSpec DomainReader::value_spec(const json& j, const Ptr& p, const PrimitiveSchema& prim) const {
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
void DomainReader::read_planning(const json& j, Domain& d) {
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

PrimitiveSchema DomainReader::read_primitive(const json& j, std::size_t i) {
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
void DomainReader::check_primitive(const PrimitiveSchema& prim, std::size_t i) const {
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
void DomainReader::check_arity(const Term& t, const Ptr& p) const {
  const std::size_t want = primitive_params_.at(t.functor);
  if (want != t.arity()) {
    fail(p, "primitive '" + t.functor + "' takes " + std::to_string(want) + " arguments, '" +
                t.str() + "' gives " + std::to_string(t.arity()));
  }
}

// "A right after B" chains must end: each primitive has at most one immediately_after, so
// following them from each primitive either stops or comes back round.
void DomainReader::check_immediately_after_cycles(const std::vector<PrimitiveSchema>& prims) const {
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
    fail(
        Ptr{"/planning/primitives"} / cycle.front() / "immediately_after",
        "the immediately_after constraints form a cycle (" + names + "): no plan can satisfy them");
  }
}

GoalActionSchema DomainReader::read_goal_action(const json& j, std::size_t i) {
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
void DomainReader::check_success_attributes(const Domain& d) const {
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

}  // namespace situate::domain_reading
