// The dialogue manager when no expectation is met: it has lost its ground (task.hpp's
// recovery protocols have had their turn in dialogue_manager.cpp). The daily-life inference
// cycle runs (run_cycle; a loss of ground may take TaskStructure::max_cycles of them), its
// diagnosis is accepted into the beliefs and its plan followed one step per step(), reviewed
// after each: a step that repeats the lost situation's command and meets its expectation
// resumes the task there, a failed step starts the next cycle, a plan done lets the task catch
// up through what its steps gave. Past the bound, or when a cycle finds no hypothesis, the
// robot asks for help and waits; an answer is believed and the innermost sub-task starts
// again, give_up abandons it. The paper's inferences on demand (diagnose, decide, plan, infer
// in a situation) are here too.
#include <algorithm>
#include <utility>

#include "inference/planning.hpp"
#include "inference/task/dialogue_manager.hpp"

namespace situate {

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

// ---- losing ground, the cycle's plan, help ----------------------------------------------

void DialogueManager::end_loss() {
  lost_ = false;
  cycles_ = 0;
  attempts_ = 0;
  plan_.clear();
  mode_ = Mode::kPerform;
  status_ = DmStatus::kRunning;
}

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
  ask_help("the robot is lost: " + o.detail, Term("check", {Term(options_.robot)}));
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

}  // namespace situate
