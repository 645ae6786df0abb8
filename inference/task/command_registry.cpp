#include "inference/task/command_registry.hpp"

#include <algorithm>

namespace situate {

void CommandRegistry::add(CommandSpec spec) {
  auto [it, inserted] = table_.try_emplace(spec.name, spec);
  if (inserted) return;
  for (std::size_t a : spec.arities)
    if (std::find(it->second.arities.begin(), it->second.arities.end(), a) ==
            it->second.arities.end() &&
        it->second.kind == spec.kind)
      it->second.arities.push_back(a);
}

CommandRegistry CommandRegistry::for_domain(const Domain& domain) {
  CommandRegistry r;
  for (const auto& p : domain.planning.primitives) {
    // A command may give the label's arguments (release(soup)) or all of them
    // (release(soup,shelf2)).
    std::vector<std::size_t> arities = {p.label.size()};
    if (p.params.size() != p.label.size()) arities.push_back(p.params.size());
    r.add({p.name, arities, CommandKind::kPrimitive, &p});
  }
  r.add({"navigate", {1}, CommandKind::kUsualSkill, nullptr});
  r.add({"perceive", {0, 1}, CommandKind::kUsualSkill, nullptr});
  r.add({"grasp", {1}, CommandKind::kUsualSkill, nullptr});
  r.add({"release", {1}, CommandKind::kUsualSkill, nullptr});
  r.add({"say", {1}, CommandKind::kUsualSkill, nullptr});
  for (const auto& s : domain.skills)
    r.add({s.name, {s.params.size()}, CommandKind::kDomainSkill, nullptr});
  for (const auto& name : inference_commands())
    r.add({name, {0}, CommandKind::kInference, nullptr});
  return r;
}

const CommandSpec* CommandRegistry::find(std::string_view name, std::size_t arity) const {
  auto it = table_.find(name);
  if (it == table_.end()) return nullptr;
  const auto& a = it->second.arities;
  return std::find(a.begin(), a.end(), arity) == a.end() ? nullptr : &it->second;
}

std::string CommandRegistry::listed() const {
  std::string out;
  for (const auto& [name, spec] : table_) {
    for (std::size_t a : spec.arities)
      out += (out.empty() ? "" : ", ") + name + "/" + std::to_string(a);
  }
  return out;
}

std::optional<Error> check_task_against_domain(const TaskStructure& task, const Domain& domain,
                                               const std::string& source) {
  const CommandRegistry commands = CommandRegistry::for_domain(domain);
  for (std::size_t i = 0; i < task.recovery.size(); ++i)
    if (!domain.declares_failure(task.recovery[i].on))
      return Error{source, "/recovery/" + std::to_string(i) + "/on",
                   "a recovery protocol for '" + task.recovery[i].on.name() +
                       "', a failure kind domain '" + domain.name +
                       "' does not declare (usual kinds: not_found, not_grasped, "
                       "navigation_failed, nothing_seen, "
                       "robot_lost, stopped, other)"};
  for (std::size_t ti = 0; ti < task.tasks.size(); ++ti) {
    const TaskDef& t = task.tasks[ti];
    for (std::size_t si = 0; si < t.situations.size(); ++si) {
      const Situation& s = t.situations[si];
      const std::string sp = "/tasks/" + std::to_string(ti) + "/situations/" + std::to_string(si);
      if (s.command && !commands.find(s.command->functor, s.command->arity()))
        return Error{source, sp + "/do",
                     "domain '" + domain.name + "' has no command " + s.command->functor + "/" +
                         std::to_string(s.command->arity()) + " ('" + s.command->str() +
                         "'): its commands are " + commands.listed()};
      for (std::size_t k = 0; k < s.goals.size(); ++k) {
        const Term& g = s.goals[k];
        const GoalActionSchema* ga = domain.goal_action(g.functor);
        if (!ga || ga->params.size() != g.arity())
          return Error{source, sp + "/goals/" + std::to_string(k),
                       "'" + g.str() + "' is not a goal action of domain '" + domain.name + "'"};
      }
    }
  }
  return std::nullopt;
}

}  // namespace situate
