#pragma once
// Robot skills: what a robot can be asked to do (docs/robot-contract.md). The usual skills have
// a fixed meaning that every robot adapter implements; a domain may declare others, which go
// to the robot as a generic skill command (RobotPort::skill). A domain's primitive actions name
// the skill that performs each of them (PrimitiveSchema::skill), so no primitive name is special.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inference/term.hpp"

namespace situate {

enum class UsualSkill {
  kNavigate,  // navigate(Place): go to a place of the domain             -> arrived(Place)
  kPerceive,  // perceive(Target): look for Target where the robot is     -> seen(Target,Place)
              // perceive: survey the place, everything seen              -> surveyed(Place)
  kGrasp,     // grasp(Item): take Item from where the robot is           -> grasped(Item)
  kRelease,   // release(Item): put a held Item down where the robot is   -> released(Item,Place)
  kSay,       // say(Text): speak                                          -> said
};

std::string to_string(UsualSkill s);
// The usual skill called `name` with `arity` arguments, if there is one.
std::optional<UsualSkill> usual_skill(std::string_view name, std::size_t arity);

// A skill a domain declares beyond the usual ones (schemas/domain.schema.json "skills").
struct SkillSpec {
  std::string name;
  std::vector<std::string> params;  // what each argument is, for people and adapters
  std::string description;
};

// The event a usual skill produces on success, as the task's expectations see it: `skill` is
// ground, `at` the robot's place after it.
Term usual_skill_event(UsualSkill s, const Term& skill, const std::string& at);

}  // namespace situate
