#pragma once
// The dialogue manager (SitLog): the interpreter of a task structure (task.hpp) against a
// robot. It unfolds the task graph (frames, arcs and their expectations, embedded tasks, the
// recovery protocols: dialogue_manager.cpp) and, when no expectation is met, runs the
// inference cycle and follows its plan, or asks for help (losing_ground.cpp). What it
// believes, commands, executes, asks and serves are parts of their own: beliefs.hpp,
// robot_commands.hpp, plan_runner.hpp, help_desk.hpp, current_order.hpp. No threads and no
// I/O: its caller steps it, each step at most one robot command or one inference cycle.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "inference/cycle.hpp"
#include "inference/domain.hpp"
#include "inference/state.hpp"
#include "inference/task/beliefs.hpp"
#include "inference/task/command_registry.hpp"
#include "inference/task/current_order.hpp"
#include "inference/task/emotion_engine.hpp"
#include "inference/task/event_sink.hpp"
#include "inference/task/help_desk.hpp"
#include "inference/task/inbox.hpp"
#include "inference/task/plan_runner.hpp"
#include "inference/task/robot_commands.hpp"
#include "inference/task/robot_port.hpp"
#include "inference/task/task.hpp"

namespace situate {

enum class DmStatus { kRunning, kWaitingForInput, kWaitingForHelp, kFinished, kError };
std::string to_string(DmStatus s);

// Where the dialogue manager is and why, at any moment.
struct WhereReport {
  DmStatus status = DmStatus::kRunning;
  std::string mode;  // task, recovery, plan, help, input, finished, error
  std::string task;
  std::string situation;
  SituationKind kind = SituationKind::kSpeech;
  std::vector<std::string> stack;  // task ids, the main task first
  std::string reason;              // why it is here
  int cycle = 0;                   // cycles in the current loss of ground; 0: on its task
  std::size_t plan_step = 0;       // executing a plan: the next step's index
  std::vector<std::string> plan;   // the plan being executed, as action strings
  Emotion emotion = Emotion::kNeutral;
  double intensity = 0.0;
};

struct DialogueOptions {
  // Algorithm and budgets; cycle_number is set by the dialogue manager. cycle.stop.cancel, when
  // set, cancels the cycle running at the time (the caller clears it afterwards).
  CycleOptions cycle;
  // Each cycle's time budget from its start; none: no deadline.
  std::optional<std::chrono::steady_clock::duration> cycle_budget;
  // What people ask besides what the robot hears (the server's order queue), heard first at a
  // listening situation; it must outlive the dialogue manager. None: only the robot is heard.
  Inbox* inbox = nullptr;
  // How the robot names itself when it asks for help about itself (check(robot)); a fleet's
  // robot by its name (check(b)), so that the person knows which one to look at.
  std::string robot = "robot";
};

class DialogueManager {
 public:
  // `domain`, `task` (which must pass check_task_structure), `robot` and `sink` must outlive
  // the dialogue manager. `initial` is what the robot knows at the start.
  DialogueManager(const Domain& domain, const TaskStructure& task, RobotPort& robot,
                  EventSink& sink, WorldState initial, DialogueOptions options = {});

  // One unit of work. kRunning: call again. kWaitingForInput: nothing was heard; call again
  // later. kWaitingForHelp: answer_help() first. kFinished / kError: done (error() says why).
  DmStatus step();
  // Steps until the status is not kRunning or `max_steps` steps were taken (then kRunning).
  DmStatus run(std::size_t max_steps);

  // The robot's own report of where it is and what it holds (RobotPort::whereabouts), when it
  // differs from the beliefs: a place or a grip that no command gave (the robot was moved by
  // hand, or commanded by someone else). The beliefs follow the report, and a robot event
  // "unbidden" says what was reported and what was believed. step() does this first; a caller
  // that does not step (while waiting for input) may call it between steps. True when the
  // beliefs changed.
  bool notice_robot();

  // Answers the pending help request: a ground fact, or give_up. Errors: no request with
  // that id is pending, or the answer is not ground.
  Result<bool> answer_help(std::uint64_t id, const Term& answer);
  // Nobody answered the pending help request in time: as give_up, with `reason` (why it
  // expired) in the order's failure; the help event says it expired.
  Result<bool> expire_help(std::uint64_t id, const std::string& reason);

  // The fleet's shared beliefs, adopted between steps (Beliefs::adopt).
  void adopt(const SharedBeliefs& shared, std::vector<std::string> reserved) {
    beliefs_.adopt(shared, std::move(reserved));
  }

  DmStatus status() const { return status_; }
  WhereReport where() const;
  const WorldState& state() const { return beliefs_.state(); }
  std::optional<HelpRequest> pending_help() const { return help_.pending(); }
  // The input that started the order being served (order_id empty when none is).
  const InputEvent& current_order() const { return order_.current(); }
  const std::string& error() const { return error_; }
  std::size_t steps() const { return steps_; }
  int total_cycles() const { return total_cycles_; }

 private:
  using Outcome = CommandOutcome;
  // A recovery protocol's dialogue model under way: the failure it was called for, whether it
  // interrupted a plan step, and the retries counted so far for the failed command.
  struct ProtocolCall {
    Outcome failure;
    bool in_plan = false;
    int attempts = 0;
    std::string plan_step;  // the failed plan step, for the reasons given
  };
  struct Frame {
    const TaskDef* task = nullptr;
    const Situation* at = nullptr;
    Bindings args;                         // the in-arguments, to start the task again
    Bindings vars;                         // arguments and locals bound so far
    std::optional<ProtocolCall> protocol;  // this task runs as a recovery protocol
  };
  enum class Mode { kPerform, kPlan, kHelp, kDone };

  void perform();
  // A command of the registry: `in` is the situation it is performed in (a plan situation's
  // goals), null for a plan step.
  Outcome execute(const Term& command, const Situation* in = nullptr);
  Outcome run_inference(const Term& command, const Situation* in);
  Outcome execute_plan(PlanningResult p, const std::vector<GoalAction>& goals, std::string why);
  CycleOptions cycle_options(int cycle_number) const;
  void conclude(const Outcome& o);
  // The recovery protocol of the failure's kind, if it has a try left: true when it acted (a
  // retry is due, or its dialogue model now runs).
  bool recover(const Outcome& o, const std::string& plan_step);
  // A failure no protocol took: an arc that expects it, the help protocol for a lost robot, or
  // the inference cycle.
  void failure_goes_on(const Outcome& o);
  bool in_protocol() const;  // a recovery protocol's task is under way
  void plan_failure_goes_on(const Outcome& o, const std::string& step);
  bool try_arcs(Frame& f, const Term& event, const std::string& why);
  // The first arc of the frame's situation that the event meets, with its bindings.
  std::optional<std::pair<const Arc*, Bindings>> expected(const Frame& f, const Term& event) const;
  // An event that ends sub-tasks until a frame expects it (gave_up after help, lost(I) from a
  // cycle): the innermost frame at or below index `from` whose situation has an arc for it
  // takes it, the frames above are abandoned and the loss of ground ends. False (nothing
  // changed) when none expects it.
  bool unwind(const Term& event, const std::string& why, std::size_t from);
  // `question`: the one the answer is to.
  Result<bool> resolve_help(const Term& answer, const Term& question, const std::string& why);
  // The loss of ground is over, whatever was under way (cycles, a plan, retries): the task
  // goes on.
  void end_loss();
  void take_arc(Frame& f, const Arc& arc, Bindings b, const Term& event, const std::string& why);
  void enter(Frame& f, const Situation* s, std::string reason);
  void push_task(const TaskDef* t, Bindings args, std::string reason);
  void finish_task(const Term& result);
  void lose_ground(const Outcome& o);
  void inference_cycle(const std::string& trigger);
  void plan_step();
  // The cycle's plan is done: the task catches up through what its steps gave.
  bool catch_up(Frame& f);
  void robot_lost(const Outcome& o);
  void ask_help(const std::string& reason, std::optional<Term> question = std::nullopt);
  void do_action(const Term& a);
  void express(Emotion e, double intensity, std::string reason);
  void fail(std::string message);

  const Domain& domain_;
  const TaskStructure& task_;
  const CommandRegistry registry_;
  RobotPort& robot_;  // listen() only: every command goes through commands_
  EventSink& sink_;
  DialogueOptions options_;
  Beliefs beliefs_;
  RobotCommands commands_;  // after beliefs_, which it updates
  EmotionEngine emotions_;

  std::vector<Frame> stack_;
  Mode mode_ = Mode::kPerform;
  DmStatus status_ = DmStatus::kRunning;
  std::string reason_;
  std::string error_;
  std::size_t steps_ = 0;
  int attempts_ = 0;  // recovery retries of the current command

  // A loss of ground: the cycles run for it and the plan being executed.
  bool lost_ = false;
  int cycles_ = 0;
  int total_cycles_ = 0;
  PlanRunner plan_;
  // On demand: the last diagnosis accepted (what decide reads) and the last decision (what a
  // plan without goals of its own plans).
  std::optional<DiagnosisResult> diagnosed_;
  std::vector<GoalAction> decided_;

  // What the robot was doing when it was lost, to take up again when help arrives.
  struct Interrupted {
    bool in_plan = false, lost = false;
    int cycles = 0;
    PlanRunner::Saved plan;
  };
  std::optional<Interrupted> interrupted_;

  HelpDesk help_;
  CurrentOrder order_;
};

}  // namespace situate
