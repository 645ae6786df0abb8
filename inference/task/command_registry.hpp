#pragma once
// The vocabulary of a task's commands for one domain: every name a situation's `do` may use,
// with what performs it. As BehaviorTree.CPP's factory registers node types by name, the
// vocabulary is data: the domain's primitive actions (each performed by the robot skill the
// domain binds it to), the usual robot skills and the domain's own skills by their names, `say`,
// and the inference commands (diagnose, decide, plan, infer). The dialogue manager dispatches
// on it; check_task_against_domain refuses, at load, a task whose commands the domain cannot
// perform.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inference/domain.hpp"
#include "inference/result.hpp"
#include "inference/task/task.hpp"

namespace situate {

enum class CommandKind {
  kPrimitive,    // a primitive action of the domain, performed by its skill
  kUsualSkill,   // navigate, perceive, grasp, release, say: every robot's
  kDomainSkill,  // a skill the domain declares: a generic skill command to the robot
  kInference,    // diagnose, decide, plan, infer: the dialogue manager's own
};

struct CommandSpec {
  std::string name;
  std::vector<std::size_t> arities;  // the argument counts it takes
  CommandKind kind = CommandKind::kUsualSkill;
  const PrimitiveSchema* primitive = nullptr;  // kPrimitive
};

class CommandRegistry {
 public:
  // The commands of `domain` (which must outlive the registry). A primitive's name hides a
  // skill of the same name: the domain's words come first.
  static CommandRegistry for_domain(const Domain& domain);

  // The command `name` taking `arity` arguments; null when there is none.
  const CommandSpec* find(std::string_view name, std::size_t arity) const;
  // "go/1, look_for/1, ..., say/1": for error messages.
  std::string listed() const;

 private:
  void add(CommandSpec spec);
  std::map<std::string, CommandSpec, std::less<>> table_;
};

// What the domain cannot do of what the task asks, with the JSON pointer into the task file
// (/tasks/0/situations/3/do): a command no primitive or skill performs, a goal of a plan
// situation that is not a goal action of the domain, a recovery protocol's say(T) aside.
std::optional<Error> check_task_against_domain(const TaskStructure& task, const Domain& domain,
                                               const std::string& source);

}  // namespace situate
