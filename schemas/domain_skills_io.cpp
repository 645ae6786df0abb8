// The domain's skills beyond the usual ones, its failure kinds, what perception sees, and the
// skill that performs each primitive: one the robot has, or the domain is refused.
#include "schemas/domain_reader.hpp"

namespace situate::domain_reading {
namespace {

// Why a primitive's skill is refused; the skill's name follows.
constexpr const char* kNotPerformable =
    "is not a usual robot skill (navigate/1, perceive/0-1, grasp/1, release/1, say/1) and the "
    "domain's skills do not declare ";

}  // namespace

void DomainReader::read_skills(const json& j, Domain& d) {
  if (!j.contains("skills")) return;
  const json& list = j["skills"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Ptr p = Ptr{"/skills"} / i;
    SkillSpec s;
    s.name = list[i].at("name").get<std::string>();
    if (usual_skill(s.name, 0) || usual_skill(s.name, 1))
      fail(p / "name", "'" + s.name + "' is a usual skill of every robot; it needs no declaration");
    if (d.skill(s.name)) fail(p / "name", "skill '" + s.name + "' is declared twice");
    if (list[i].contains("params")) s.params = list[i]["params"].get<std::vector<std::string>>();
    s.description = list[i].value("description", "");
    d.skills.push_back(std::move(s));
  }
}

void DomainReader::read_failure_kinds(const json& j, Domain& d) {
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

void DomainReader::read_perceivable(const json& j, Domain& d) {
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
void DomainReader::bind_skill(Domain& d, PrimitiveSchema& prim, const json& j, std::size_t i) {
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
      fail(p / "skill", "primitive '" + prim.name + "' names no skill, and its default '" +
                            prim.skill.str() + "' (its own name over its label) " +
                            kNotPerformable + "'" + prim.name +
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

}  // namespace situate::domain_reading
