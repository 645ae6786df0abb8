#include "inference/task/dialogue_manager.hpp"

#include <algorithm>
#include <utility>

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
      ListenResult r = robot_.listen();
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

void DialogueManager::end_loss() {
  lost_ = false;
  cycles_ = 0;
  attempts_ = 0;
  plan_.clear();
  mode_ = Mode::kPerform;
  status_ = DmStatus::kRunning;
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
    commands_.say(a, spoken(domain_, a.args[0]));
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

CycleOptions DialogueManager::cycle_options(int cycle_number) const {
  CycleOptions co = options_.cycle;
  co.cycle_number = cycle_number;
  if (options_.cycle_budget)
    co.stop = StopCondition::within(*options_.cycle_budget, options_.cycle.stop.cancel);
  return co;
}

namespace {
// goals(G1,...,Gn), the goal actions as one term an expectation can bind.
Term goals_term(const std::vector<GoalAction>& goals) {
  std::vector<Term> gs;
  gs.reserve(goals.size());
  for (const auto& g : goals) gs.push_back(g.action);
  return Term("goals", std::move(gs));
}
}  // namespace

// Each of the paper's inferences on demand in a situation of the task (SitLog's situations can
// call them too): its result comes back as the event, so an expectation binds it to the
// task's variables.
DialogueManager::Outcome DialogueManager::run_inference(const Term& cmd, const Situation* in) {
  const auto no = [](std::string why) { return not_given(std::move(why)); };
  const CycleOptions co = cycle_options(1);
  auto with_stop = [&](auto stage) {
    if (!stage.stop.active()) stage.stop = co.stop;
    return stage;
  };
  if (cmd.functor == "diagnose") {
    ++total_cycles_;
    DiagnosisResult d = diagnose(domain_, state(), with_stop(co.diagnosis));
    if (!d.found) return no("no diagnosis explains what is seen: " + d.problem);
    beliefs_.accept(d);
    std::vector<Term> actions;
    for (const auto& a : d.best.actions) actions.push_back(a.action);
    diagnosed_ = std::move(d);
    return Outcome{FailureKind::kNone, Term("diagnosed", {Term("explanation", std::move(actions))}),
                   ""};
  }
  if (cmd.functor == "decide") {
    const DiagnosisResult dx = diagnosed_.value_or(DiagnosisResult{});
    DecisionOptions o = with_stop(co.decision);
    o.robot_at = state().robot_at;
    DecisionResult r = decide(domain_, decision_facts(domain_, state(), dx), dx, o);
    decided_ = r.chosen;
    return Outcome{FailureKind::kNone, Term("decided", {goals_term(decided_)}), ""};
  }
  if (cmd.functor == "plan") {
    std::vector<GoalAction> goals;
    if (in && !in->goals.empty()) {
      beliefs_.knowledge().solve_conditions(
          in->goals_for, stack_.back().vars, [&](const Bindings& b) {
            for (const auto& g : in->goals) {
              Term t = substitute(g, b);
              if (!t.is_ground() || std::any_of(goals.begin(), goals.end(),
                                                [&](const GoalAction& x) { return x.action == t; }))
                continue;
              goals.push_back(
                  GoalAction{t, object_of(domain_, t), 0.0, "the task's situation " + in->id});
            }
            return true;
          });
    } else {
      goals = decided_;
    }
    if (goals.empty())
      return Outcome{FailureKind::kNone, Term("achieved", {goals_term(goals)}), ""};
    PlanningResult p =
        plan(domain_, beliefs_.knowledge(), state().robot_at, goals, with_stop(co.planning));
    if (!p.found) return no("no plan achieves " + goals_term(goals).str() + ": " + p.problem);
    return execute_plan(std::move(p), goals, "planning on demand for " + goals_term(goals).str());
  }
  // infer: the whole daily-life inference cycle on demand, then its plan.
  ++total_cycles_;
  CycleResult r = run_cycle(domain_, state(), co);
  for (const auto& e : r.emotions) express(e.emotion, e.intensity, e.reason);
  const Frame& f = stack_.back();
  std::string why;
  if (r.stopped != StopReason::kNone)
    why = std::string("the inference cycle stopped: ") + to_string(r.stopped);
  else if (!r.diagnosis.found)
    why = "no diagnosis explains what is seen: " + r.diagnosis.problem;
  else if (!r.decision.chosen.empty() && !r.planning.found)
    why = "no plan achieves the decision: " + r.planning.problem;
  if (why.empty()) beliefs_.accept(r.diagnosis);
  const std::vector<GoalAction> chosen = r.decision.chosen;
  PlanningResult p = r.planning;
  sink_.on_cycle(
      {1, f.task->id, f.at->id, "infer in " + f.task->id + "/" + f.at->id, std::move(r)});
  if (!why.empty()) return no(why);
  if (chosen.empty())
    return Outcome{FailureKind::kNone, Term("achieved", {goals_term(chosen)}), ""};
  return execute_plan(std::move(p), chosen,
                      "executing the plan of the inference cycle asked for in " + f.at->id);
}

DialogueManager::Outcome DialogueManager::execute_plan(PlanningResult p,
                                                       const std::vector<GoalAction>& goals,
                                                       std::string why) {
  plan_.start_for_task(std::move(p.plan.steps), Term("achieved", {goals_term(goals)}));
  mode_ = Mode::kPlan;
  reason_ = std::move(why) + ": a plan of " + std::to_string(plan_.size()) + " steps";
  return Outcome{FailureKind::kNone, Term("planned"), ""};
}

// The cycle's plan is done and may have done what the task expected after the situation where
// the ground was lost (found the soda, took it and carried it to the customer while it put a
// misplaced one back): the task catches up through the plan's events in order, each meeting
// the expectation of the situation it has reached, until one is final. False when none met the
// lost situation's.
bool DialogueManager::catch_up(Frame& f) {
  const std::vector<Term> events = plan_.take_events();
  bool caught = false;
  for (const Term& e : events) {
    if (f.at->kind == SituationKind::kFinal) break;
    if (!try_arcs(f, e, e.str())) continue;
    caught = true;
    if (status_ == DmStatus::kError) break;
  }
  return caught;
}

// ---- losing ground, the inference cycle, help --------------------------------------------

void DialogueManager::lose_ground(const Outcome& o) {
  Frame& f = stack_.back();
  const std::string where = f.task->id + "/" + f.at->id;
  if (f.at->kind == SituationKind::kListening) {
    // Something heard that no expectation is about: say so and keep listening.
    express(emotion_for(Moment::kNoExpectationMet), 0.4,
            "no expectation in " + where + " is about " + o.event.str());
    commands_.say(Term("say", {Term("i_did_not_understand")}),
                  "i did not understand " + spoken(domain_, o.event));
    reason_ = "nothing expected " + o.event.str() + " in " + where + ": still listening";
    order_.not_understood(reason_);
    return;
  }
  if (!lost_) {
    lost_ = true;
    cycles_ = 0;
  }
  inference_cycle("in " + where + ": " +
                  (o.ok() ? "no expectation is met by " + o.event.str() : o.detail));
}

void DialogueManager::inference_cycle(const std::string& trigger) {
  Frame& f = stack_.back();
  ++cycles_;
  if (cycles_ > task_.max_cycles)
    return ask_help("the bound of " + std::to_string(task_.max_cycles) +
                    " inference cycles for one loss of ground is reached (" + trigger + ")");
  ++total_cycles_;
  CycleResult r = run_cycle(domain_, state(), cycle_options(cycles_));
  if (r.stopped == StopReason::kNone && r.diagnosis.found)
    if (auto swapped = beliefs_.serve_from_spare_units(r.diagnosis)) {
      reason_ = std::move(*swapped);
      r = run_cycle(domain_, state(), cycle_options(cycles_));
    }
  for (const auto& e : r.emotions) express(e.emotion, e.intensity, e.reason);
  std::string no_hope;
  std::optional<Term> lost;  // a requested item the diagnosis proves can be nowhere
  if (r.stopped != StopReason::kNone) {
    no_hope = r.stopped == StopReason::kCancelled ? "the inference cycle was cancelled"
                                                  : "the inference cycle ran past its deadline";
  } else if (!r.diagnosis.found) {
    no_hope = "no diagnosis explains what is seen: " + r.diagnosis.problem;
  } else {
    for (const auto& item : r.diagnosis.best.lost)
      if (beliefs_.requested(item)) {
        no_hope = "no hypothesis left: " + item + " is nowhere it could be";
        lost = Term("lost", {Term(item)});
      }
    if (no_hope.empty() && r.decision.chosen.empty())
      no_hope = "no hypothesis left: no goal action can be taken";
    if (no_hope.empty() && !r.planning.found)
      no_hope = "no plan achieves the decision: " + r.planning.problem;
  }
  if (no_hope.empty()) {
    beliefs_.accept(r.diagnosis);
    diagnosed_ = r.diagnosis;
    decided_ = r.decision.chosen;
    plan_.start(r.planning.plan.steps);
    mode_ = Mode::kPlan;
    attempts_ = 0;
    reason_ =
        "executing the plan of inference cycle " + std::to_string(cycles_) + " (" + trigger + ")";
  }
  sink_.on_cycle({cycles_, f.task->id, f.at->id, trigger, std::move(r)});
  if (no_hope.empty()) return;
  // A task that expects lost(I) ends there (the order fails with the reason); else help.
  if (lost && unwind(*lost, no_hope, stack_.size() - 1)) return;
  ask_help(no_hope);
}

void DialogueManager::plan_step() {
  Frame& f = stack_.back();
  if (plan_.done()) {
    mode_ = Mode::kPerform;
    const bool for_task = plan_.for_task();
    plan_.end();
    if (for_task) return conclude(Outcome{FailureKind::kNone, plan_.achieved(), ""});
    if (catch_up(f)) return;
    return enter(f, f.at,
                 "the plan of inference cycle " + std::to_string(cycles_) +
                     " is done but the expectations are not met yet: " + f.at->id + " again");
  }
  auto step = plan_.perform(domain_, commands_);
  if (!step) return fail(step.error().message);
  const Term& cmd = step->command;
  const PrimitiveSchema* prim = step->primitive;
  const Outcome& o = step->outcome;
  if (o.ok()) {
    attempts_ = 0;
    if (prim->skill.functor == "perceive" && !cmd.args.empty())
      express(emotion_for(Moment::kWorldAsHypothesized), 0.5,
              "the world is as hypothesized: " + cmd.args[0].str() + " is at " + state().robot_at);
    // The lost situation's own command succeeding may meet its expectations again, unless the
    // plan is still carrying something else (a rearrangement half done): then it goes on.
    if (!plan_.for_task() && lost_ && f.at->command && cmd == substitute(*f.at->command, f.vars) &&
        beliefs_.holds_only(cmd) && try_arcs(f, o.event, o.event.str()))
      return;
    plan_.advance(o.event);
    reason_ = "executing the plan: step " + std::to_string(plan_.next_index()) + " of " +
              std::to_string(plan_.size()) + " done (" + cmd.str() + ")";
    return;
  }
  if (o.failure == FailureKind::kStopped) {
    reason_ = "stopped by the robot's reactive layer: " + o.detail + "; plan step " + cmd.str() +
              " again";
    return;
  }
  if (recover(o, cmd.str())) return;
  plan_failure_goes_on(o, cmd.str());
}

void DialogueManager::plan_failure_goes_on(const Outcome& o, const std::string& step) {
  Frame& f = stack_.back();
  attempts_ = 0;
  if (o.failure == FailureKind::kRobotLost) return robot_lost(o);
  if (plan_.for_task()) {
    plan_.end();
    mode_ = Mode::kPerform;
    if (try_arcs(f, o.event, o.detail)) return;
    if (!lost_) {
      lost_ = true;
      cycles_ = 0;
    }
    return inference_cycle("in " + f.task->id + "/" + f.at->id + ": " + o.detail);
  }
  inference_cycle("plan step " + step + " of inference cycle " + std::to_string(cycles_) + ": " +
                  o.detail);
}

// The robot's body is gone (no heartbeat): no hypothesis about the world explains that, so
// there is no inference cycle; a person must look at the robot (fear, the help protocol).
// What it was doing is kept: an answer other than give_up takes it up again at the command
// that failed (the rest of a plan included).
void DialogueManager::robot_lost(const Outcome& o) {
  interrupted_ = Interrupted{mode_ == Mode::kPlan, lost_, cycles_, plan_.save()};
  ask_help("the robot is lost: " + o.detail, Term("check", {Term("robot")}));
}

void DialogueManager::ask_help(const std::string& reason, std::optional<Term> asked) {
  Frame& f = stack_.back();
  express(emotion_for(Moment::kHelpNeeded), 1.0, "the task cannot be completed: " + reason);
  Term question = asked ? std::move(*asked) : help_question(domain_, *f.at, f.vars);
  commands_.say(Term("say", {question}), "please help me: " + spoken(domain_, question));
  help_.ask(f.task->id, f.at->id, std::move(question), reason);
  plan_.clear();
  mode_ = Mode::kHelp;
  status_ = DmStatus::kWaitingForHelp;
  reason_ = "waiting for help: " + reason;
}

Result<bool> DialogueManager::answer_help(std::uint64_t id, const Term& answer) {
  auto question = help_.answer(id, answer);
  if (!question) return question.error();
  return resolve_help(answer, *question, "");
}

Result<bool> DialogueManager::expire_help(std::uint64_t id, const std::string& reason) {
  auto question = help_.expire(id);
  if (!question) return question.error();
  return resolve_help(Term("give_up"), *question, reason);
}

Result<bool> DialogueManager::resolve_help(const Term& answer, const Term& question,
                                           const std::string& why) {
  end_loss();
  express(Emotion::kNeutral, 0.0, (why.empty() ? "help arrived: " : why + ": ") + answer.str());
  // The robot may have been restarted or moved while it was lost: it knows where it is.
  commands_.take_whereabouts();
  const std::optional<Interrupted> interrupted = std::exchange(interrupted_, std::nullopt);
  if (interrupted && interrupted->in_plan && answer != Term("give_up")) {
    plan_.restore(interrupted->plan);
    lost_ = interrupted->lost;
    cycles_ = interrupted->cycles;
    mode_ = Mode::kPlan;
    reason_ = "help answered with " + answer.str() + ": the plan goes on at step " +
              std::to_string(plan_.next_index() + 1) + " of " + std::to_string(plan_.size());
    return true;
  }
  if (answer == Term("give_up")) {
    // The innermost sub-task is abandoned; its caller sees gave_up.
    if (unwind(Term("gave_up"), why.empty() ? "help: give up" : why,
               stack_.size() > 1 ? stack_.size() - 2 : 0))
      return true;
    stack_.resize(1);
    status_ = DmStatus::kFinished;
    mode_ = Mode::kDone;
    reason_ = "the task was given up";
    return true;
  }
  if (answer.functor == "at" && answer.arity() == 2 && domain_.item(answer.args[0].str()) &&
      domain_.location(answer.args[1].str()))
    beliefs_.set_belief(beliefs_.placed_unit(answer.args[0].str(), answer.args[1].str(), question),
                        answer.args[1].str());
  else
    beliefs_.told(answer);
  Frame& f = stack_.back();
  if (stack_.size() > 1) {
    f.vars = f.args;
    enter(f, f.task->situation(f.task->initial),
          "help answered with " + answer.str() + ": task " + f.task->id + " starts again");
  } else {
    enter(f, f.at, "help answered with " + answer.str() + ": " + f.at->id + " again");
  }
  return true;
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
