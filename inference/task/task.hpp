#pragma once
// The task structure, after SitLog (docs/paper.md): a task is a graph of situations; each
// situation does one thing (speaks, listens, looks, acts, or embeds a sub-task) and then
// follows the first arc whose expectation is met by what happened:
//
//     expectation [when conditions] : actions => next situation
//
// Expectations are patterns with variables (`request(Item)`, `seen(Item,Shelf)`) matched
// against the event a situation produced; conditions are conjunctive queries over what the
// robot knows (`believed_at(Item,Shelf)`). Variables named as a task's arguments or locals
// keep their values for the rest of that task's run; others live for one arc.
//
// The events each kind of situation produces (and so what its expectations match):
//   speech      say(T)            -> said
//   listening   (no command)      -> the input heard, e.g. request(soda), report(soda,shelf1)
//   perception, action: a command of the domain (inference/task/command_registry.hpp): one of
//               its primitive actions, performed by the robot skill the domain binds it to,
//               or a robot skill itself. Each produces its skill's event or the primitive's
//               own (PrimitiveSchema::event):
//               navigate(L)       -> arrived(L)
//               perceive(I)       -> seen(I,L) when I is seen at L;  perceive -> surveyed(L)
//               grasp(I)          -> grasped(I)
//               release(I)        -> released(I,L)
//               a domain's skill  -> done(<the primitive, or the skill>)
//   inference   diagnose          -> diagnosed(explanation(A1,...)): accepted into the beliefs
//               decide            -> decided(goals(G1,...)): over the last diagnosis, if any
//               plan              -> achieved(goals(G1,...)) once the plan for the situation's
//                                    goals (or the last decision's) has been executed
//               infer             -> achieved(goals(...)): the whole cycle, then its plan
//   embedded    (sub-task)        -> the result of the final situation the sub-task reached
//   final       (none)            -> ends its task with `result`
// A command that fails produces failed(K), K one of the failure kinds below.
//
// Built-in arc actions (the dialogue manager's own, no robot command but say):
//   say(T)          speak T
//   set(V,T)        bind local V to T
//   request(I)      a customer waits for I (WorldState.requests)
//   served(I)       the request for I is over
//   report(I,L)     the human assistant says he placed I at L (WorldState.report)
//   believe(I,L)    the robot now believes I is at L
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inference/emotion.hpp"
#include "inference/failure.hpp"
#include "inference/result.hpp"
#include "inference/term.hpp"

namespace situate {

enum class SituationKind {
  kSpeech,
  kListening,
  kPerception,
  kAction,
  kInference,
  kEmbedded,
  kFinal
};

std::string to_string(SituationKind k);
std::optional<SituationKind> parse_situation_kind(std::string_view s);

// The emotive value of an expectation: the expression shown when the arc is taken.
struct EmotiveValue {
  Emotion emotion = Emotion::kNeutral;
  double intensity = 0.0;
};

struct Expectation {
  Term pattern;            // matched against the situation's event
  std::vector<Term> when;  // conditions over the robot's knowledge, solved after the match
  std::optional<EmotiveValue> emotive;  // absent: the face does not change
};

struct Arc {
  Expectation expectation;
  std::vector<Term> actions;  // built-in arc actions, in order
  std::string next;           // a situation of the same task
  std::string order;          // when set: the current order's new status (delivered, failed)
};

struct Situation {
  std::string id;
  SituationKind kind = SituationKind::kSpeech;
  std::optional<Term> command;   // speech, perception, action: what to do
  std::string task;              // embedded: the sub-task to run
  std::vector<Term> in;          // embedded: argument values (terms over this task's variables)
  std::vector<std::string> out;  // embedded: this task's variables bound to the sub-task's out
  std::optional<Term> result;    // final: the event the calling situation sees
  std::vector<Term> goals;  // inference, plan: goal action templates (empty: the last decision's)
  std::vector<Term> goals_for;  // inference, plan: conditions; each solution instantiates the goals
  std::vector<Arc> arcs;
};

struct TaskDef {
  std::string id;
  std::vector<std::string> in;      // argument variables, bound by the caller
  std::vector<std::string> out;     // variables handed back to the caller on a final situation
  std::vector<std::string> locals;  // further variables that keep their values in this task
  std::string initial;
  std::vector<Situation> situations;

  const Situation* situation(std::string_view id) const;
  bool declares(std::string_view var) const;  // an argument or a local
};

// What to do when a command fails with a given kind, before the inference cycle is tried, up
// to `retries` times in a row: run `actions` (built-in arc actions) and repeat the command; or,
// when `task` names a task of the structure, run that dialogue model as a sub-task of the
// situation whose command failed (its one in-argument, if it has one, bound to the command):
// its result `retry` repeats the command, any other result is the event the failed situation
// sees (and its arcs, or the inference cycle, take it from there).
struct RecoveryProtocol {
  FailureKind on = FailureKind::kOther;
  int retries = 1;
  std::vector<Term> actions;
  std::string task;
};

struct TaskStructure {
  std::string name;
  std::string description;
  std::string main;  // the task that runs first
  // The documented bound of the daily-life inference: after this many cycles for one loss
  // of ground without the expectations met again, the robot shows fear and asks for help.
  int max_cycles = 4;
  int max_depth = 8;  // how deep embedded sub-tasks may nest at run time
  std::vector<RecoveryProtocol> recovery;
  std::vector<TaskDef> tasks;

  const TaskDef* task(std::string_view id) const;
  const RecoveryProtocol* protocol(const FailureKind& k) const;
};

// The checks a schema cannot express, with the JSON pointer of the fault as the task file
// would have it (/tasks/0/situations/2/arcs/1/next): unique ids, the main task and every
// embedded task exist, arcs go to known situations, every non-final situation has an arc,
// every final situation is reachable and each task has one, argument counts agree, commands
// and arc actions are known ones, and every variable an arc's actions or a command uses is
// bound by the expectation, its conditions, or the task's arguments and locals.
std::optional<Error> check_task_structure(const TaskStructure& t, const std::string& source);

// The dialogue manager's own inference commands, each of the paper's inferences on demand:
// diagnose, decide, plan, infer (the whole cycle).
const std::vector<std::string>& inference_commands();
bool is_inference_command(const Term& c);

}  // namespace situate
