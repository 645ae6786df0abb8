#include "inference/task/task.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <set>

namespace situate {

std::string to_string(SituationKind k) {
  switch (k) {
    case SituationKind::kSpeech:
      return "speech";
    case SituationKind::kListening:
      return "listening";
    case SituationKind::kPerception:
      return "perception";
    case SituationKind::kAction:
      return "action";
    case SituationKind::kInference:
      return "inference";
    case SituationKind::kEmbedded:
      return "embedded";
    case SituationKind::kFinal:
      return "final";
  }
  return "speech";
}

std::optional<SituationKind> parse_situation_kind(std::string_view s) {
  for (SituationKind k :
       {SituationKind::kSpeech, SituationKind::kListening, SituationKind::kPerception,
        SituationKind::kAction, SituationKind::kInference, SituationKind::kEmbedded,
        SituationKind::kFinal})
    if (to_string(k) == s) return k;
  return std::nullopt;
}

const Situation* TaskDef::situation(std::string_view sid) const {
  for (const auto& s : situations)
    if (s.id == sid) return &s;
  return nullptr;
}

bool TaskDef::declares(std::string_view var) const {
  auto has = [&](const std::vector<std::string>& v) {
    return std::find(v.begin(), v.end(), var) != v.end();
  };
  return has(in) || has(out) || has(locals);
}

const TaskDef* TaskStructure::task(std::string_view tid) const {
  for (const auto& t : tasks)
    if (t.id == tid) return &t;
  return nullptr;
}

const RecoveryProtocol* TaskStructure::protocol(const FailureKind& k) const {
  for (const auto& p : recovery)
    if (p.on == k) return &p;
  return nullptr;
}

namespace {

struct Checker {
  const TaskStructure& t;
  const std::string& source;
  std::optional<Error> fault;

  bool fail(std::string pointer, std::string message) {
    if (!fault) fault = Error{source, std::move(pointer), std::move(message)};
    return false;
  }

  static std::string at(std::size_t ti) { return "/tasks/" + std::to_string(ti); }
  static std::string at(std::size_t ti, std::size_t si) {
    return at(ti) + "/situations/" + std::to_string(si);
  }

  // Allowed commands per kind. Which names a domain can perform is checked against the domain
  // (check_task_against_domain, inference/task/command_registry.hpp).
  static bool command_fits(SituationKind k, const Term& c) {
    switch (k) {
      case SituationKind::kSpeech:
        return c.functor == "say" && c.arity() == 1;
      case SituationKind::kPerception:
      case SituationKind::kAction:
        return !is_inference_command(c);
      case SituationKind::kInference:
        return is_inference_command(c);
      default:
        return false;
    }
  }

  static bool known_action(const Term& a) {
    static const std::map<std::string, std::size_t> kActions = {
        {"say", 1}, {"set", 2}, {"request", 1}, {"served", 1}, {"report", 2}, {"believe", 2}};
    auto it = kActions.find(a.functor);
    return it != kActions.end() && it->second == a.arity();
  }

  bool declared_vars(const TaskDef& task, const Term& term, const std::string& pointer,
                     const char* what) {
    for (const auto& v : variables_of(term))
      if (!task.declares(v))
        return fail(pointer, "unbound variable '" + v + "' in " + what + " '" + term.str() +
                                 "': not an argument or local of task '" + task.id + "'");
    return true;
  }

  bool check_actions(const TaskDef& task, const std::vector<Term>& actions,
                     const std::set<std::string>& bound, const std::string& base) {
    for (std::size_t k = 0; k < actions.size(); ++k) {
      const Term& a = actions[k];
      const std::string p = base + "/" + std::to_string(k);
      if (!known_action(a)) return fail(p, "unknown action '" + a.str() + "'");
      if (a.functor == "set") {
        if (!a.args[0].is_variable() || a.args[0].is_anonymous() ||
            !task.declares(a.args[0].functor))
          return fail(p, "set/2 needs a local or argument of task '" + task.id + "' first: '" +
                             a.str() + "'");
        for (const auto& v : variables_of(a.args[1]))
          if (!bound.count(v) && !task.declares(v))
            return fail(p, "unbound variable '" + v + "' in action '" + a.str() + "'");
        continue;
      }
      for (const auto& v : variables_of(a))
        if (!bound.count(v) && !task.declares(v))
          return fail(p, "unbound variable '" + v + "' in action '" + a.str() +
                             "': neither the expectation, its conditions nor the task bind it");
    }
    return true;
  }

  bool check_task(std::size_t ti) {
    const TaskDef& task = t.tasks[ti];
    std::map<std::string, std::size_t> ids;
    for (std::size_t si = 0; si < task.situations.size(); ++si) {
      if (!ids.emplace(task.situations[si].id, si).second)
        return fail(at(ti, si) + "/id", "duplicate situation id '" + task.situations[si].id +
                                            "' in task '" + task.id + "'");
    }
    if (!ids.count(task.initial))
      return fail(at(ti) + "/initial",
                  "unknown situation '" + task.initial + "' in task '" + task.id + "'");
    bool has_final = false;
    for (std::size_t si = 0; si < task.situations.size(); ++si) {
      const Situation& s = task.situations[si];
      const std::string sp = at(ti, si);
      if (s.kind == SituationKind::kFinal) {
        has_final = true;
        if (!s.arcs.empty())
          return fail(sp + "/arcs", "a final situation has no arcs: '" + s.id + "'");
        if (s.result && !declared_vars(task, *s.result, sp + "/result", "the result")) return false;
        continue;
      }
      if (s.arcs.empty())
        return fail(sp + "/arcs", "arc to nowhere: situation '" + s.id +
                                      "' is not final and has no arc to leave by");
      if (s.kind == SituationKind::kEmbedded) {
        const TaskDef* sub = t.task(s.task);
        if (!sub) return fail(sp + "/task", "unknown task '" + s.task + "'");
        if (sub->in.size() != s.in.size())
          return fail(sp + "/in", "task '" + s.task + "' takes " + std::to_string(sub->in.size()) +
                                      " arguments in, not " + std::to_string(s.in.size()));
        if (sub->out.size() != s.out.size())
          return fail(sp + "/out", "task '" + s.task + "' gives " +
                                       std::to_string(sub->out.size()) + " arguments out, not " +
                                       std::to_string(s.out.size()));
        for (std::size_t k = 0; k < s.in.size(); ++k)
          if (!declared_vars(task, s.in[k], sp + "/in/" + std::to_string(k), "the argument"))
            return false;
        for (std::size_t k = 0; k < s.out.size(); ++k)
          if (!task.declares(s.out[k]))
            return fail(sp + "/out/" + std::to_string(k),
                        "unbound variable '" + s.out[k] + "': not an argument or local of task '" +
                            task.id + "'");
      } else if (s.kind == SituationKind::kListening) {
        if (s.command) return fail(sp + "/do", "a listening situation has no command");
      } else {
        if (!s.command)
          return fail(sp, "a " + to_string(s.kind) + " situation needs a command (do)");
        if (!command_fits(s.kind, *s.command))
          return fail(sp + "/do", "'" + s.command->str() + "' is not a command of a " +
                                      to_string(s.kind) + " situation");
        if (!declared_vars(task, *s.command, sp + "/do", "the command")) return false;
        if ((!s.goals.empty() || !s.goals_for.empty()) && s.command->functor != "plan")
          return fail(sp + "/goals", "only a plan situation has goals and for: '" + s.id + "'");
        std::set<std::string> bound;
        for (const auto& c : s.goals_for)
          for (auto& v : variables_of(c)) bound.insert(v);
        for (std::size_t k = 0; k < s.goals.size(); ++k)
          for (const auto& v : variables_of(s.goals[k]))
            if (!bound.count(v) && !task.declares(v))
              return fail(sp + "/goals/" + std::to_string(k),
                          "unbound variable '" + v + "' in the goal '" + s.goals[k].str() +
                              "': neither for nor the task binds it");
      }
      for (std::size_t ai = 0; ai < s.arcs.size(); ++ai) {
        const Arc& a = s.arcs[ai];
        const std::string ap = sp + "/arcs/" + std::to_string(ai);
        if (a.next.empty()) return fail(ap + "/next", "arc to nowhere: no next situation");
        if (!ids.count(a.next))
          return fail(ap + "/next", "unknown situation '" + a.next + "' in task '" + task.id + "'");
        std::set<std::string> bound;
        for (auto& v : variables_of(a.expectation.pattern)) bound.insert(v);
        for (const auto& c : a.expectation.when)
          for (auto& v : variables_of(c)) bound.insert(v);
        if (!check_actions(task, a.actions, bound, ap + "/do")) return false;
      }
    }
    if (!has_final)
      return fail(at(ti) + "/situations", "task '" + task.id + "' has no final situation");
    // Every final situation must be reachable from the initial one.
    std::set<std::string> seen{task.initial};
    std::deque<std::string> open{task.initial};
    while (!open.empty()) {
      const Situation* s = task.situation(open.front());
      open.pop_front();
      for (const auto& a : s->arcs)
        if (seen.insert(a.next).second) open.push_back(a.next);
    }
    for (std::size_t si = 0; si < task.situations.size(); ++si) {
      const Situation& s = task.situations[si];
      if (s.kind == SituationKind::kFinal && !seen.count(s.id))
        return fail(at(ti, si), "unreachable final situation '" + s.id + "': no path from '" +
                                    task.initial + "' in task '" + task.id + "'");
    }
    return true;
  }

  void run() {
    std::set<std::string> task_ids;
    for (std::size_t ti = 0; ti < t.tasks.size(); ++ti)
      if (!task_ids.insert(t.tasks[ti].id).second) {
        fail(at(ti) + "/id", "duplicate task id '" + t.tasks[ti].id + "'");
        return;
      }
    if (!t.task(t.main)) {
      fail("/main", "unknown task '" + t.main + "'");
      return;
    }
    std::set<FailureKind> kinds;
    for (std::size_t i = 0; i < t.recovery.size(); ++i) {
      const auto& p = t.recovery[i];
      const std::string rp = "/recovery/" + std::to_string(i);
      if (!kinds.insert(p.on).second) {
        fail(rp + "/on", "a second recovery protocol for '" + to_string(p.on) + "'");
        return;
      }
      if (!p.task.empty()) {
        const TaskDef* model = t.task(p.task);
        if (!model) {
          fail(rp + "/task", "unknown task '" + p.task + "' for the recovery protocol of '" +
                                 to_string(p.on) + "'");
          return;
        }
        if (model->in.size() > 1 || !model->out.empty()) {
          fail(rp + "/task",
               "a recovery protocol's task takes at most one argument in (the failed command) and "
               "gives none out: '" +
                   p.task + "'");
          return;
        }
        if (!p.actions.empty()) {
          fail(rp + "/do", "a recovery protocol is either actions (do) or a task, not both");
          return;
        }
      }
      for (std::size_t k = 0; k < p.actions.size(); ++k) {
        const Term& a = p.actions[k];
        if (!known_action(a) || !a.is_ground()) {
          fail(rp + "/do/" + std::to_string(k),
               "a recovery action must be a known, ground action: '" + a.str() + "'");
          return;
        }
      }
    }
    for (std::size_t ti = 0; ti < t.tasks.size(); ++ti)
      if (!check_task(ti)) return;
  }
};

}  // namespace

const std::vector<std::string>& inference_commands() {
  static const std::vector<std::string> names = {"diagnose", "decide", "plan", "infer"};
  return names;
}

bool is_inference_command(const Term& c) {
  const auto& names = inference_commands();
  return c.arity() == 0 && std::find(names.begin(), names.end(), c.functor) != names.end();
}

std::optional<Error> check_task_structure(const TaskStructure& t, const std::string& source) {
  Checker c{t, source, std::nullopt};
  c.run();
  return c.fault;
}

}  // namespace situate
