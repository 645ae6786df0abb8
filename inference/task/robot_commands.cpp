#include "inference/task/robot_commands.hpp"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "inference/phrasing.hpp"
#include "inference/primitive_effects.hpp"
#include "inference/skill.hpp"
#include "inference/stock.hpp"

namespace situate {

Term failed_event(const FailureKind& k) {
  return Term("failed", {Term(to_string(k))});
}

CommandOutcome not_given(std::string why) {
  return CommandOutcome{FailureKind::kOther, failed_event(FailureKind::kOther), std::move(why)};
}

// i_will_bring_you(soda) -> "i will bring you soda"; a unit is said as its product
// (i_will_bring_you(soda.2): "i will bring you soda").
std::string spoken(const Domain& domain, const Term& t) {
  std::string out(t.is_atom() && domain.item(t.functor) ? product_of(t.functor)
                                                        : std::string_view(t.functor));
  std::replace(out.begin(), out.end(), '_', ' ');
  for (const auto& a : t.args) out += " " + spoken(domain, a);
  return out;
}

RobotCommands::RobotCommands(const Domain& domain, RobotPort& robot, Beliefs& beliefs,
                             EventSink& sink)
    : domain_(domain), robot_(robot), beliefs_(beliefs), sink_(sink) {}

void RobotCommands::reported(const Term& command, const RobotResult& r) {
  sink_.on_robot({command.str(), r.failure, r.detail});
}

void RobotCommands::say(const Term& shown, const std::string& words) {
  reported(shown, robot_.say(words));
}

bool RobotCommands::notice_unbidden() {
  const std::optional<RobotWhereabouts> w = robot_.whereabouts();
  if (!w) return false;
  const std::string noticed = beliefs_.follow_robot(w->at, w->holding);
  if (noticed.empty()) return false;
  sink_.on_robot({"unbidden", FailureKind::kNone,
                  "the robot reports what no command of this task did (moved by hand or by "
                  "someone else): " +
                      noticed + "; the beliefs follow"});
  return true;
}

void RobotCommands::take_whereabouts() {
  if (auto w = robot_.whereabouts()) beliefs_.take_robot(w->at, w->holding);
}

// A primitive of the domain: its parameters bound by the command (and, where the command does
// not give them, by where the robot is and by its preconditions over what the robot knows),
// performed by the skill the domain binds it to; on success what it adds and deletes is known.
CommandOutcome RobotCommands::run_primitive(const PrimitiveSchema& prim, const Term& cmd) {
  auto given = bind_primitive(prim, cmd);
  if (!given)
    return CommandOutcome{FailureKind::kOther, failed_event(FailureKind::kOther),
                          cmd.str() + " does not fit primitive " + prim.name};
  Bindings b = primitive_applies(prim, beliefs_.knowledge(), *given, beliefs_.state().robot_at)
                   .value_or(*given);
  if (prim.at && Term(*prim.at).is_variable() && !b.find(*prim.at) &&
      !beliefs_.state().robot_at.empty())
    b.bind(*prim.at, Term(beliefs_.state().robot_at));
  const Term skill = substitute(prim.skill, b);
  if (!skill.is_ground())
    return CommandOutcome{FailureKind::kOther, failed_event(FailureKind::kOther),
                          "cannot tell the robot how to " + cmd.str() + ": its skill " +
                              skill.str() + " is not ground"};
  CommandOutcome o = run_skill(skill, cmd);
  if (!o.ok()) {
    if (auto it = prim.failure_events.find(o.failure.name()); it != prim.failure_events.end())
      o.event = substitute(it->second, b);  // what this kind of failure means for this primitive
    return o;
  }
  beliefs_.apply_known_effects(prim, b);
  if (prim.event) {
    o.event = substitute(*prim.event, b);
  } else if (!usual_skill(skill.functor, skill.arity())) {
    std::vector<Term> shown;
    for (const auto& v : prim.label) shown.push_back(substitute(Term(v), b));
    o.event = Term("done", {Term(prim.name, std::move(shown))});
  }
  return o;
}

CommandOutcome RobotCommands::run_skill(const Term& skill, const Term& shown) {
  auto failure = [&](const RobotResult& r) {
    return CommandOutcome{
        r.failure, failed_event(r.failure),
        shown.str() + " failed: " + (r.detail.empty() ? to_string(r.failure) : r.detail)};
  };
  const auto usual = usual_skill(skill.functor, skill.arity());
  if (!usual) {
    const SkillResult r = robot_.skill(skill.functor, skill.args);
    reported(shown, r);
    if (!r.ok()) return failure(r);
    for (const auto& f : r.observed) beliefs_.know(f);
    return CommandOutcome{FailureKind::kNone, Term("done", {skill}), ""};
  }
  const std::string arg = skill.args.empty() ? std::string{} : skill.args[0].str();
  const Term event = usual_skill_event(*usual, skill, beliefs_.state().robot_at);
  switch (*usual) {
    case UsualSkill::kSay: {
      const RobotResult r = robot_.say(sentence(domain_, skill.args[0]));
      reported(shown, r);
      return r.ok() ? CommandOutcome{FailureKind::kNone, event, ""} : failure(r);
    }
    case UsualSkill::kNavigate: {
      if (!domain_.location(arg))
        return CommandOutcome{FailureKind::kOther, failed_event(FailureKind::kOther),
                              "unknown location " + arg};
      const RobotResult r = robot_.move(arg);
      reported(shown, r);
      if (!r.ok()) return failure(r);
      beliefs_.moved_to(arg);
      return CommandOutcome{FailureKind::kNone, event, ""};
    }
    case UsualSkill::kPerceive: {
      // The robot sees products (three sodas); the beliefs are about units (name_seen).
      SearchResult r = robot_.search(std::string(product_of(arg)));
      reported(shown, r);
      const std::vector<std::string> seen =
          beliefs_.seen_units(r.seen, arg.empty() ? std::vector<std::string>{} : std::vector{arg});
      beliefs_.observe(beliefs_.state().robot_at, seen, r.facts);
      if (r.ok() && !arg.empty() && std::find(seen.begin(), seen.end(), arg) == seen.end()) {
        r.failure = FailureKind::kNotFound;
        r.detail = arg + " is not seen at " + beliefs_.state().robot_at;
      }
      if (!r.ok()) return failure(r);
      return CommandOutcome{FailureKind::kNone, event, ""};
    }
    case UsualSkill::kGrasp: {
      const RobotResult r = robot_.grasp(std::string(product_of(arg)));
      reported(shown, r);
      if (!r.ok()) return failure(r);
      beliefs_.grasped(r.arm, arg);
      return CommandOutcome{FailureKind::kNone, event, ""};
    }
    case UsualSkill::kRelease: {
      const RobotResult r = robot_.release(std::string(product_of(arg)));
      reported(shown, r);
      if (!r.ok()) return failure(r);
      beliefs_.released(arg);
      return CommandOutcome{FailureKind::kNone, event, ""};
    }
  }
  return CommandOutcome{FailureKind::kOther, failed_event(FailureKind::kOther),
                        "unknown skill " + skill.str()};
}

}  // namespace situate
