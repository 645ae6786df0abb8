#include "inference/skill.hpp"

namespace situate {

std::string to_string(UsualSkill s) {
  switch (s) {
    case UsualSkill::kNavigate:
      return "navigate";
    case UsualSkill::kPerceive:
      return "perceive";
    case UsualSkill::kGrasp:
      return "grasp";
    case UsualSkill::kRelease:
      return "release";
    case UsualSkill::kSay:
      return "say";
  }
  return "say";
}

std::optional<UsualSkill> usual_skill(std::string_view name, std::size_t arity) {
  if (name == "navigate" && arity == 1) return UsualSkill::kNavigate;
  if (name == "perceive" && arity <= 1) return UsualSkill::kPerceive;
  if (name == "grasp" && arity == 1) return UsualSkill::kGrasp;
  if (name == "release" && arity == 1) return UsualSkill::kRelease;
  if (name == "say" && arity == 1) return UsualSkill::kSay;
  return std::nullopt;
}

Term usual_skill_event(UsualSkill s, const Term& skill, const std::string& at) {
  switch (s) {
    case UsualSkill::kNavigate:
      return Term("arrived", {skill.args.at(0)});
    case UsualSkill::kPerceive:
      if (skill.args.empty()) return Term("surveyed", {Term(at)});
      return Term("seen", {skill.args[0], Term(at)});
    case UsualSkill::kGrasp:
      return Term("grasped", {skill.args.at(0)});
    case UsualSkill::kRelease:
      return Term("released", {skill.args.at(0), Term(at)});
    case UsualSkill::kSay:
      return Term("said");
  }
  return Term("said");
}

}  // namespace situate
