#pragma once
// Issue 15's independent check of plan quality: the planner's grounded task (a bag of primitive
// entries, their operators over numbered facts, the places and the weights of the cost) as a
// step-indexed mixed-integer model, written in CPLEX LP format for a solver from Debian's
// archive (cbc, glpsol). Not part of the product: tests/bench/mip/check_main.cpp runs it.
//
// The model for T steps (t = 1..T; state 0 is the start, state t the one after step t):
//   x[o,t]  binary: operator o is step t         n[t]  binary: step t is a no-op (the plan ended)
//   f[p,t]  fact p holds in state t (only facts some operator tests, and the carried ones)
//   r[l,t]  the robot is at place l in state t (the start place and the moves' destinations)
//   w[l,m,t] move m is step t and starts from l (= x[m,t] r[l,t-1], exactly, by two rows)
//   tau[t]  the time of step t (its operator's time plus a move's travel), when carrying costs
//   c[p,t]  carried fact p held before step t times the step's time (>= f[p,t-1] tau_t)
// Rows: one operator or a no-op per step, no-ops only at the end; each non-repeatable entry
// exactly once, each repeatable one at least once; preconditions (pre, pre_not) on state t-1;
// the facts' change (add wins over del, as StateSpace::apply); the robot's place; `at`; `after`
// (the entry done at step t-1); not_after (blocked pairs of consecutive entries). The objective
// is StateSpace::cost summed over the steps, in real numbers (the planner rounds each step to
// micro-units: at most 0.5e-6 per step apart).
#include <cmath>
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "inference/planning.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/planning/task.hpp"
#include "inference/result.hpp"

namespace situate::mip {

enum class Sense { kLe, kGe, kEq };

struct Var {
  std::string name;
  double lb = 0.0, ub = 1.0;
  bool integer = false;
};

struct Row {
  std::string name;
  std::vector<std::pair<int, double>> terms;  // variable index, coefficient (each index once)
  Sense sense = Sense::kLe;
  double rhs = 0.0;
};

// A linear model: min objective . x subject to rows and bounds.
class Model {
 public:
  int add_var(std::string name, double lb, double ub, bool integer, double cost = 0.0);
  // Adds the row (duplicate indices summed, zeros dropped). A row left with no terms is not
  // added; when its constant part is violated the model is marked infeasible instead.
  void add_row(std::string name, std::vector<std::pair<int, double>> terms, Sense sense,
               double rhs);

  const std::vector<Var>& vars() const { return vars_; }
  const std::vector<Row>& rows() const { return rows_; }
  const std::vector<double>& objective() const { return cost_; }
  std::size_t binaries() const;
  // Empty, or the name of a row that can never hold (all its variables fixed away).
  const std::string& trivially_infeasible() const { return infeasible_; }
  // The index of a variable by name, or -1.
  int find(const std::string& name) const;

  double objective_value(const std::vector<double>& values) const;
  // The rows and bounds that `values` violate by more than tol (at most `limit` of them).
  std::vector<std::string> violations(const std::vector<double>& values, double tol,
                                      std::size_t limit = 10) const;
  // CPLEX LP format; `comment` lines go first, each as a \ comment.
  void write_lp(std::ostream& out, const std::vector<std::string>& comment) const;

 private:
  std::vector<Var> vars_;
  std::vector<double> cost_;
  std::vector<Row> rows_;
  std::string infeasible_;
};

// Two interchangeable constants (the first two arms, when nothing tells them apart): swapping
// them in every fact maps the initial state, the carried facts and each operator (same entry,
// place, times, success) onto the task's own. Then every plan has a mirror image of the same
// cost, and the model may keep only one of each pair (see build_model).
struct Symmetry {
  bool found = false;
  std::string a, b;
  std::vector<planning::FactId> fact;  // [fact]: its image
  std::vector<planning::OpId> op;      // [op]: its image
};
Symmetry find_symmetry(const planning::Task& task);

// The plan with every suffix that starts, from a symmetric state, with the larger operator of a
// pair (by index) replaced by its mirror image: the same cost, and a solution of the model's
// symmetry rows.
std::vector<planning::OpId> canonical(const planning::StateSpace& space, const Symmetry& sym,
                                      std::vector<planning::OpId> ops);

// The task's model for a given number of steps, with the indices of its variables.
struct PlanModel {
  Model model;
  int steps = 0;
  std::vector<std::vector<int>> x;        // [op][t - 1]: -1 where the operator can never be step t
  std::vector<int> noop;                  // [t - 1]
  std::vector<planning::FactId> facts;    // the facts modelled, in the order of f
  std::vector<std::vector<int>> f;        // [i][t], t = 0..T
  std::vector<planning::PlaceId> places;  // the places modelled (none: the robot's unknown start)
  std::vector<std::vector<int>> r;        // [i][t], t = 0..T
  std::vector<planning::OpId> moves;      // the move operators, in the order of w
  std::vector<std::vector<std::vector<int>>> w;  // [move][place][t - 1]
  std::vector<std::vector<int>> carry;           // [i of a carried fact in facts][t - 1], or empty
  std::vector<int> carried;                      // indices into facts of the carried facts
  std::vector<int> tau;                          // [t - 1]: the step's time, when carrying costs
  double tau_max = 0.0;                          // the longest a step can take
  Symmetry symmetry;                             // used when found
  std::vector<std::pair<planning::FactId, planning::FactId>> mirrored;  // fact pairs of d
  std::vector<std::vector<int>> d;  // [pair][t]: the pair differs in state t (t = 1..T - 1)
};

// `symmetry`: keep one plan of each mirror pair (when the task has a Symmetry).
PlanModel build_model(const planning::Task& task, const planning::StateSpace& space, int steps,
                      bool symmetry = true);

// Every variable's value when the plan is `ops` (at most model.steps of them, then no-ops): the
// solution a correct model must accept with the planner's cost as its objective.
std::vector<double> assignment(const PlanModel& m, const planning::StateSpace& space,
                               const std::vector<planning::OpId>& ops);

// The operators of a solution: at each step the one whose x is (nearly) 1, until the no-ops.
// nullopt, with `why`, when a step has none or more than one.
std::optional<std::vector<planning::OpId>> plan_of(const PlanModel& m,
                                                   const std::vector<double>& values,
                                                   std::string& why);

// `ops` replayed through the planner's state space from its start: "" when each applies in turn
// and the last state is a goal, else what fails; `cost` the planner's cost (micro-units).
std::string replay(const planning::StateSpace& space, const std::vector<planning::OpId>& ops,
                   planning::Cost& cost);

// The operators of a plan the planner returned (its steps name bag entries, not groundings):
// the first choice of grounding, step by step, that applies, takes each step's time and
// success, reaches the goal and costs the plan's cost. nullopt when there is none.
std::optional<std::vector<planning::OpId>> ops_of_plan(const planning::StateSpace& space,
                                                       const Plan& plan);

// How many steps the model needs so that no plan it leaves out can cost less than `best`
// (a plan's cost, e.g. A*'s) or exist at all; see the definition for the argument.
struct StepBound {
  int steps = 0;
  bool proven = false;  // false: no argument applies, steps = plan_steps + slack
  std::string why;
};
StepBound step_bound(const planning::Task& task, const planning::StateSpace& space, double best,
                     std::size_t plan_steps, int slack);

// A solver's answer.
struct Solution {
  std::string status;  // the solver's word: "Optimal", "Stopped on time", "Infeasible", ...
  bool optimal = false;
  bool has_values = false;
  double objective = 0.0;       // the optimum, or the best solution found (has_values)
  double bound = std::nan("");  // a proven lower bound (the solver's log), NaN when unknown
  std::vector<double> values;   // by variable index (0 where the file gives none)
};
// cbc's `solu` file (a status line "Optimal - objective value V", then "index name value
// reduced-cost" per non-zero column).
Result<Solution> read_cbc_solution(const std::string& path, const Model& model);
// glpsol's printable report (-o FILE): its status, objective and the columns' activities.
Result<Solution> read_glpsol_report(const std::string& path, const Model& model);
// The proven lower bound in a solver's log: cbc's "Lower bound:" line, glpsol's last
// "+N: mip = ... >= BOUND" line. NaN when there is none.
double bound_in_log(const std::string& log, bool cbc);

}  // namespace situate::mip
