// The task graph: the current situation is performed and its event matched against the arcs'
// expectations; the first met is taken (its actions, its emotive value, its order status).
// Embedded situations push a sub-task with its arguments, final ones pop it with the result and
// the out arguments. A failure whose kind has a recovery protocol runs it first (its actions and
// the command again, up to its retries, or its dialogue model on top); then an arc that expects
// failed(K) is taken; else the ground is lost (losing_ground.cpp).
#include "inference/task/dialogue_manager.hpp"

#include <algorithm>
#include <utility>

#include "inference/phrasing.hpp"
#include "inference/planning.hpp"

namespace situate {

std::string to_string(DmStatus s) {
  switch (s) {
    case DmStatus::kRunning:
      return "running";
    case DmStatus::kWaitingForInput:
      return "waiting_for_input";
    case DmStatus::kWaitingForHelp:
      return "waiting_for_help";
    case DmStatus::kFinished:
      return "finished";
    case DmStatus::kError:
      return "error";
  }
  return "error";
}

namespace {

// Replaces (or adds) the binding of `var`.
void rebind(Bindings& b, const std::string& var, const Term& value) {
  Bindings out;
  for (const auto& [v, t] : b.items())
    if (v != var) out.bind(v, t);
  out.bind(var, value);
  b = std::move(out);
}

}  // namespace

DialogueManager::DialogueManager(const Domain& domain, const TaskStructure& task, RobotPort& robot,
                                 EventSink& sink, WorldState initial, DialogueOptions options)
    : domain_(domain),
      task_(task),
      registry_(CommandRegistry::for_domain(domain)),
      robot_(robot),
      sink_(sink),
      options_(std::move(options)),
      beliefs_(domain, std::move(initial)),
      commands_(domain, robot, beliefs_, sink),
      help_(sink),
      order_(sink) {
  const TaskDef* main = task_.task(task_.main);
  if (!main) {
    fail("the task structure has no main task '" + task_.main + "'");
    return;
  }
  push_task(main, {}, "the task starts");
}

DmStatus DialogueManager::step() {
  if (status_ == DmStatus::kFinished || status_ == DmStatus::kError) return status_;
  if (mode_ == Mode::kHelp) return status_ = DmStatus::kWaitingForHelp;
  notice_robot();
  ++steps_;
  status_ = DmStatus::kRunning;
  if (mode_ == Mode::kPlan)
    plan_step();
  else
    perform();
  return status_;
}

DmStatus DialogueManager::run(std::size_t max_steps) {
  for (std::size_t i = 0; i < max_steps; ++i)
    if (step() != DmStatus::kRunning) return status_;
  return status_;
}

bool DialogueManager::notice_robot() {
  if (status_ == DmStatus::kFinished || status_ == DmStatus::kError) return false;
  return commands_.notice_unbidden();
}

// ---- the task graph -------------------------------------------------------------------

void DialogueManager::push_task(const TaskDef* t, Bindings args, std::string reason) {
  if (stack_.size() >= static_cast<std::size_t>(std::max(1, task_.max_depth))) {
    fail("sub-tasks nest deeper than max_depth " + std::to_string(task_.max_depth) + " at task '" +
         t->id + "'");
    return;
  }
  Frame f;
  f.task = t;
  f.args = args;
  f.vars = std::move(args);
  stack_.push_back(std::move(f));
  enter(stack_.back(), t->situation(t->initial), std::move(reason));
}

void DialogueManager::enter(Frame& f, const Situation* s, std::string reason) {
  if (!s) {
    fail("no situation to enter in task '" + f.task->id + "'");
    return;
  }
  f.at = s;
  attempts_ = 0;
  reason_ = reason;
  sink_.on_situation({f.task->id, s->id, s->kind, stack_.size() - 1, std::move(reason)});
}

void DialogueManager::perform() {
  Frame& f = stack_.back();
  const Situation& s = *f.at;
  switch (s.kind) {
    case SituationKind::kListening: {
      // What people asked through the inbox first, then what the robot itself heard.
      std::optional<InputEvent> asked = options_.inbox ? options_.inbox->next() : std::nullopt;
      ListenResult r = asked ? ListenResult{true, std::move(*asked)} : robot_.listen();
      if (!r.heard) {
        status_ = DmStatus::kWaitingForInput;
        reason_ = "listening in " + s.id + ": nothing heard yet";
        return;
      }
      order_.heard(r.event);
      conclude(Outcome{FailureKind::kNone, beliefs_.heard_as_units(r.event.content), ""});
      return;
    }
    case SituationKind::kEmbedded: {
      const TaskDef* callee = task_.task(s.task);
      Bindings args;
      for (std::size_t k = 0; k < s.in.size() && k < callee->in.size(); ++k) {
        Term v = substitute(s.in[k], f.vars);
        if (!v.is_ground())
          return fail("unbound argument '" + v.str() + "' for task '" + s.task + "' in " + s.id);
        args.bind(callee->in[k], std::move(v));
      }
      push_task(callee, std::move(args), "embedded in " + f.task->id + "/" + s.id);
      return;
    }
    case SituationKind::kFinal:
      finish_task(s.result ? substitute(*s.result, f.vars) : Term("done"));
      return;
    default:
      break;
  }
  const Term cmd = substitute(*s.command, f.vars);
  if (!cmd.is_ground())
    return fail("unbound variable in the command '" + cmd.str() + "' of " + s.id);
  const Outcome o = execute(cmd, &s);
  if (mode_ == Mode::kPlan) return;  // an inference command started a plan: its end concludes
  conclude(o);
}

void DialogueManager::conclude(const Outcome& o) {
  Frame& f = stack_.back();
  if (o.ok()) {
    if (try_arcs(f, o.event, o.event.str())) return;
    return lose_ground(o);
  }
  if (o.failure == FailureKind::kStopped) {
    reason_ = "stopped by the robot's reactive layer in " + f.at->id + ": " + o.detail + "; " +
              f.at->id + " again";
    return;  // not a fault of the world: the next step performs the situation again
  }
  if (recover(o, "")) return;  // the next step performs the situation again, or the protocol's task
  failure_goes_on(o);
}

bool DialogueManager::in_protocol() const {
  return std::any_of(stack_.begin(), stack_.end(),
                     [](const Frame& x) { return x.protocol.has_value(); });
}

void DialogueManager::failure_goes_on(const Outcome& o) {
  Frame& f = stack_.back();
  if (try_arcs(f, o.event, o.event.str() + ": " + o.detail)) return;
  if (o.failure == FailureKind::kRobotLost) return robot_lost(o);
  lose_ground(o);
}

bool DialogueManager::recover(const Outcome& o, const std::string& plan_step) {
  const RecoveryProtocol* p = task_.protocol(o.failure);
  if (!p) return false;
  Frame& f = stack_.back();
  const bool in_plan = !plan_step.empty();
  const std::string where = in_plan ? "the plan step " + plan_step : f.at->id;
  const int tries = p->task.empty() ? p->retries : std::max(1, p->retries);
  if (attempts_ >= tries) {
    if (p->retries == 0 && p->task.empty())
      for (const auto& a : p->actions) do_action(a);  // say so, and go on without retrying
    return false;
  }
  ++attempts_;
  const std::string why = "recovery protocol for " + to_string(o.failure) + " in " + where +
                          ": try " + std::to_string(attempts_) + " of " + std::to_string(tries) +
                          " (" + o.detail + ")";
  if (p->task.empty()) {
    for (const auto& a : p->actions) do_action(a);
    reason_ = why;
    return true;
  }
  // A dialogue model: the protocol's task runs on top of the situation that failed.
  const TaskDef* model = task_.task(p->task);
  Bindings args;
  if (!model->in.empty()) {
    const Term failed_command =
        in_plan ? *parse_term(plan_step) : substitute(*f.at->command, f.vars);
    args.bind(model->in[0], failed_command);
  }
  const int attempts = attempts_;
  if (in_plan) mode_ = Mode::kPerform;  // the plan waits below the protocol
  push_task(model, std::move(args), why);
  if (status_ == DmStatus::kError) return true;
  stack_.back().protocol = ProtocolCall{o, in_plan, attempts, plan_step};
  return true;
}

bool DialogueManager::try_arcs(Frame& f, const Term& event, const std::string& why) {
  auto met = expected(f, event);
  if (!met) return false;
  take_arc(f, *met->first, std::move(met->second), event, why);
  return true;
}

std::optional<std::pair<const Arc*, Bindings>> DialogueManager::expected(const Frame& f,
                                                                         const Term& event) const {
  const FactBase kb = beliefs_.knowledge();
  for (const Arc& arc : f.at->arcs) {
    Bindings b = f.vars;
    if (!match(arc.expectation.pattern, event, b)) continue;
    if (!arc.expectation.when.empty()) {
      std::optional<Bindings> first;
      kb.solve_conditions(arc.expectation.when, b, [&](const Bindings& s) {
        first = s;
        return false;
      });
      if (!first) continue;
      b = std::move(*first);
    }
    return std::pair<const Arc*, Bindings>{&arc, std::move(b)};
  }
  return std::nullopt;
}

bool DialogueManager::unwind(const Term& event, const std::string& why, std::size_t from) {
  for (std::size_t k = std::min(from, stack_.size() - 1) + 1; k-- > 0;) {
    auto met = expected(stack_[k], event);
    if (!met) continue;
    stack_.erase(stack_.begin() + static_cast<std::ptrdiff_t>(k) + 1, stack_.end());
    end_loss();
    take_arc(stack_.back(), *met->first, std::move(met->second), event, why);
    return true;
  }
  return false;
}

void DialogueManager::take_arc(Frame& f, const Arc& arc, Bindings b, const Term& event,
                               const std::string& why) {
  Bindings kept;
  for (const auto& [v, t] : b.items())
    if (f.task->declares(v) && !kept.find(v)) kept.bind(v, t);
  f.vars = std::move(kept);
  // The ground is found again where it was lost, not inside a recovery protocol run on top of it.
  const bool resumed = lost_ && !in_protocol();
  if (resumed) {
    lost_ = false;
    cycles_ = 0;
    plan_.drop();
    mode_ = Mode::kPerform;
  }
  for (const auto& a : arc.actions) {
    if (a.functor == "set" && a.arity() == 2) {
      Term v = substitute(a.args[1], b);
      rebind(f.vars, a.args[0].functor, v);
      rebind(b, a.args[0].functor, v);
      continue;
    }
    do_action(substitute(a, b));
    if (status_ == DmStatus::kError) return;
  }
  const std::string from = f.at->id;
  if (arc.expectation.emotive)
    express(arc.expectation.emotive->emotion, arc.expectation.emotive->intensity,
            "expectation " + arc.expectation.pattern.str() + " met in " + from);
  if (!arc.order.empty())
    order_.update(
        arc.order,
        "expectation " + arc.expectation.pattern.str() + " met by " + event.str() + " in " + from +
            (arc.order == "failed" && !why.empty() && why != event.str() ? ": " + why : ""));
  enter(f, f.task->situation(arc.next),
        "expectation " + arc.expectation.pattern.str() + " met by " + event.str() + " in " + from +
            (resumed ? ": the expectations are met again, the task resumes" : ""));
}

void DialogueManager::finish_task(const Term& result) {
  Frame done = std::move(stack_.back());
  stack_.pop_back();
  if (done.protocol) {
    // A recovery protocol's dialogue model ended: retry the command, or what it found out is
    // what the failed situation sees.
    const ProtocolCall c = std::move(*done.protocol);
    attempts_ = c.attempts;
    const std::string ended =
        "the recovery protocol " + done.task->id + " ended with " + result.str();
    if (c.in_plan) mode_ = Mode::kPlan;
    if (result == Term("retry")) {
      reason_ = ended + ": " + (c.in_plan ? "the plan step " + c.plan_step : stack_.back().at->id) +
                " again";
      return;
    }
    const Outcome seen{c.failure.failure, result, c.failure.detail + "; " + ended};
    if (c.in_plan) return plan_failure_goes_on(seen, c.plan_step);
    return failure_goes_on(seen);
  }
  if (stack_.empty()) {
    status_ = DmStatus::kFinished;
    mode_ = Mode::kDone;
    reason_ = "the task is finished: " + result.str();
    return;
  }
  Frame& caller = stack_.back();
  const Situation& cs = *caller.at;
  for (std::size_t k = 0; k < cs.out.size() && k < done.task->out.size(); ++k)
    if (const Term* v = done.vars.find(done.task->out[k])) rebind(caller.vars, cs.out[k], *v);
  conclude(Outcome{FailureKind::kNone, result, ""});
}

void DialogueManager::do_action(const Term& a) {
  if (!a.is_ground()) return fail("unbound variable in the action '" + a.str() + "'");
  const auto arg = [&](std::size_t i) { return a.args[i].str(); };
  if (a.functor == "say") {
    commands_.say(a, sentence(domain_, a.args[0]));
  } else if (a.functor == "request") {
    beliefs_.request(arg(0));
  } else if (a.functor == "served") {
    beliefs_.served(arg(0));
  } else if (a.functor == "report" || a.functor == "believe") {
    if (!domain_.item(arg(0)) || !domain_.location(arg(1))) {
      reason_ = "ignored " + a.str() + ": unknown item or location";
      return;
    }
    beliefs_.reported(arg(0), arg(1), a.functor == "report");
  }
}

// ---- commands ----------------------------------------------------------------------

DialogueManager::Outcome DialogueManager::execute(const Term& cmd, const Situation* in) {
  const CommandSpec* spec = registry_.find(cmd.functor, cmd.arity());
  if (!spec)
    return not_given("unknown command " + cmd.str() + ": domain " + domain_.name + " has " +
                     registry_.listed());
  switch (spec->kind) {
    case CommandKind::kPrimitive:
      return commands_.run_primitive(*spec->primitive, cmd);
    case CommandKind::kUsualSkill:
    case CommandKind::kDomainSkill:
      return commands_.run_skill(cmd, cmd);
    case CommandKind::kInference:
      return run_inference(cmd, in);
  }
  return not_given("unknown command " + cmd.str());
}

// ---- reporting -------------------------------------------------------------------------

void DialogueManager::express(Emotion e, double intensity, std::string reason) {
  auto c = emotions_.express(e, intensity, std::move(reason));
  if (!c) return;
  for (double g : c->gesture) commands_.face(c->to, g);
  sink_.on_emotion(*c);
}

void DialogueManager::fail(std::string message) {
  status_ = DmStatus::kError;
  mode_ = Mode::kDone;
  reason_ = "error: " + message;
  error_ = std::move(message);
}

WhereReport DialogueManager::where() const {
  WhereReport w;
  w.status = status_;
  w.reason = reason_;
  w.cycle = lost_ ? cycles_ : 0;
  w.emotion = emotions_.current();
  w.intensity = emotions_.intensity();
  for (const auto& f : stack_) w.stack.push_back(f.task->id);
  if (!stack_.empty() && stack_.back().at) {
    w.task = stack_.back().task->id;
    w.situation = stack_.back().at->id;
    w.kind = stack_.back().at->kind;
  }
  switch (mode_) {
    case Mode::kPerform:
      w.mode = status_ == DmStatus::kWaitingForInput ? "input"
               : attempts_ > 0 || in_protocol()      ? "recovery"
                                                     : "task";
      break;
    case Mode::kPlan:
      w.mode = "plan";
      break;
    case Mode::kHelp:
      w.mode = "help";
      break;
    case Mode::kDone:
      w.mode = status_ == DmStatus::kError ? "error" : "finished";
      break;
  }
  w.plan_step = plan_.next_index();
  for (const auto& s : plan_.steps()) w.plan.push_back(s.label);
  return w;
}

}  // namespace situate
