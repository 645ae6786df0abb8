// situate-mip-check: issue 15's independent check of plan quality. One inference cycle on a
// domain and a state (diagnosis, decision, A*), then the same planning problem read from the
// domain (tests/bench/mip/domain_task.hpp, not the planner's grounder) as a step-indexed
// mixed-integer model (tests/bench/mip/model.hpp) solved by cbc or glpsol from Debian's
// archive; the solver's optimum against the cost of each optimal algorithm's plan (A* and
// --algorithms) and the anytime search's cost and proven lower bound, and the solver's plan
// replayed through the domain's task and the planner's state space.
//
//   situate-mip-check --domain FILE --state FILE [--name NAME] [--solver cbc|glpsol|none]
//                     [--algorithms LIST] [--steps T] [--time-limit S] [--work DIR] [--header]
//
// Prints one Markdown table row (--header: the header first); without a proven optimum (the
// time limit) the MIP column is [the solver's lower bound, the best plan it found], which must
// still enclose A*'s cost. Exit codes: 0 every check
// agrees; 1 a check disagrees; 2 bad usage or input; 3 the cycle has no plan; 4 the solver did
// not answer or did not prove its optimum (time limit).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "inference/cycle.hpp"
#include "inference/decision.hpp"
#include "logging/logging.hpp"
#include "schemas/command_line.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"
#include "tests/bench/mip/domain_task.hpp"
#include "tests/bench/mip/model.hpp"

namespace {

using situate::mip::PlanModel;
using situate::planning::Cost;
using situate::planning::kUnits;
using situate::planning::OpId;

std::string fixed(double v, int digits = 4) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "" when `ops` is a plan of the domain's task at the planner's cost `units` (up to the
// planner's rounding of each of at most T steps), else what differs.
std::string in_domain_task(const situate::planning::Task& task, const std::vector<OpId>& ops,
                           Cost units, int T) {
  double real = 0.0;
  if (std::string bad = situate::mip::simulate(task, ops, real); !bad.empty()) return bad;
  if (std::abs(real - static_cast<double>(units) / kUnits) > 1e-6 * (T + 1))
    return "it costs " + fixed(real, 7) + ", the planner says " +
           fixed(static_cast<double>(units) / kUnits, 7);
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  situate::logging::init("situate-mip-check");
  std::string domain_path, state_path, name, solver = "cbc", work;
  int steps = 0;
  int slack = 4;
  double time_limit = 600;
  bool header = false;
  bool no_symmetry = false;
  std::string algorithm_list = "bfs,dfs";

  CLI::App app{
      "Checks A*'s optimal plan and the anytime bound against a mixed-integer model "
      "of the same planning problem, solved by cbc or glpsol.",
      "situate-mip-check"};
  situate::command_line_defaults(app);
  app.add_option("--domain", domain_path, "the domain file")->required()->type_name("FILE");
  app.add_option("--state", state_path, "the state file")->required()->type_name("FILE");
  app.add_option("--name", name, "the instance's name in the table (default: the state file)");
  app.add_option("--solver", solver, "cbc, glpsol, or none (write the model only)")
      ->check(CLI::IsMember({"cbc", "glpsol", "none"}))
      ->capture_default_str();
  app.add_option("--steps", steps,
                 "the model's steps T (default: the proven bound, see tests/bench/mip/model.cpp)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--slack", slack, "steps beyond A*'s plan when no bound can be proven")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--time-limit", time_limit, "the solver's limit in seconds")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  app.add_option("--work", work,
                 "where the model and the solver's files go (default: a new "
                 "directory under /tmp)")
      ->type_name("DIR");
  app.add_option("--algorithms", algorithm_list,
                 "further optimal algorithms (astar, bfs, dfs, exhaustive; comma-separated, or "
                 "none) whose plan must cost the solver's optimum")
      ->capture_default_str();
  app.add_flag("--header", header, "print the table's header first");
  app.add_flag("--no-symmetry", no_symmetry,
               "keep both of each mirror pair of plans (interchangeable arms)");
  if (const int rc = situate::parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (name.empty()) name = state_path;
  std::vector<std::string> algorithms;
  for (std::size_t at = 0; algorithm_list != "none" && at <= algorithm_list.size();) {
    const std::size_t comma = std::min(algorithm_list.find(',', at), algorithm_list.size());
    algorithms.push_back(algorithm_list.substr(at, comma - at));
    at = comma + 1;
    const auto a = situate::parse_algorithm(algorithms.back());
    if (!a || *a == situate::SearchAlgorithm::kAnytime ||
        *a == situate::SearchAlgorithm::kPermutations) {
      spdlog::error("--algorithms: {} is not an optimal algorithm", algorithms.back());
      return 2;
    }
  }

  auto domain = situate::load_domain_file(domain_path);
  if (!domain) {
    spdlog::error("{}", domain.error().str());
    return 2;
  }
  auto state = situate::load_state_file(state_path, *domain);
  if (!state) {
    spdlog::error("{}", state.error().str());
    return 2;
  }
  if (work.empty()) {
    std::string templ = (std::filesystem::temp_directory_path() / "situate-mip-XXXXXX").string();
    if (!mkdtemp(templ.data())) {
      spdlog::error("cannot make a directory under {}",
                    std::filesystem::temp_directory_path().string());
      return 2;
    }
    work = templ;
  } else {
    std::error_code ec;
    std::filesystem::create_directories(work, ec);
    if (ec) {
      spdlog::error("{}: {}", work, ec.message());
      return 2;
    }
  }

  // The cycle as the product runs it: diagnosis, decision, A*.
  const situate::CycleResult cycle = situate::run_cycle(*domain, *state);
  if (!cycle.ok()) {
    spdlog::error("{}: the cycle found no plan ({})", name,
                  cycle.diagnosis.found ? cycle.planning.problem : "no diagnosis");
    return 3;
  }
  const situate::FactBase facts = situate::decision_facts(*domain, *state, cycle.diagnosis);
  const auto& goals = cycle.decision.chosen;
  const situate::Plan& astar = cycle.planning.plan;

  // The anytime search on the same problem: to the end, and its first weighted search alone
  // (w = 5), whose proven lower bound is not yet the optimum.
  situate::PlanningOptions anytime;
  anytime.algorithm = situate::SearchAlgorithm::kAnytime;
  const situate::PlanningResult any_full =
      situate::plan(*domain, facts, state->robot_at, goals, anytime);
  anytime.anytime_weights = {5.0};
  const situate::PlanningResult any_w5 =
      situate::plan(*domain, facts, state->robot_at, goals, anytime);

  // The further optimal algorithms on the same problem.
  std::vector<situate::PlanningResult> optimal;
  for (const std::string& a : algorithms) {
    situate::PlanningOptions o;
    o.algorithm = *situate::parse_algorithm(a);
    optimal.push_back(situate::plan(*domain, facts, state->robot_at, goals, o));
  }

  // The task read from the domain, and A*'s plan as its operators.
  auto read = situate::mip::domain_task(*domain, facts, state->robot_at, goals);
  if (!read) {
    spdlog::error("{}: cannot model the task: {}", name, read.error().str());
    return 3;
  }
  const situate::planning::Task& task = *read;
  if (task.carry < 0.0 || task.tpd < 0.0) {
    spdlog::error("{}: a negative carry weight or time per distance is not modelled", name);
    return 2;
  }
  const situate::planning::StateSpace space(task);
  // A*'s plan as the task's operators: the steps' terms, success and time matched, at its cost
  // (none: a disagreement, reported with the solver's optimum below).
  const auto astar_ops = situate::mip::ops_of_plan(space, astar);
  const situate::mip::StepBound bound =
      situate::mip::step_bound(task, space, astar.cost, astar.steps.size(), slack);
  const int T = steps > 0 ? steps : bound.steps;
  if (T < static_cast<int>(astar.steps.size())) {
    spdlog::error("{}: --steps {} is shorter than A*'s plan ({} steps)", name, T,
                  astar.steps.size());
    return 2;
  }
  const PlanModel pm = situate::mip::build_model(task, space, T, !no_symmetry);
  const situate::mip::Model& model = pm.model;

  // The model's own check: A*'s plan as a solution must be feasible at A*'s cost.
  std::vector<std::string> failures;
  const double tol = 1e-6 * (T + 1);
  if (!astar_ops) {
    failures.push_back("A*'s plan is not a plan of the domain's task at its cost");
  } else {
    // The model keeps one plan of each mirror pair: A*'s, or its mirror image.
    const auto mirrored = situate::mip::canonical(space, pm.symmetry, *astar_ops);
    Cost units = 0;
    if (const std::string bad = situate::mip::replay(space, mirrored, units); !bad.empty())
      failures.push_back("A*'s plan's mirror image: " + bad);
    else if (units != situate::planning::to_units(astar.cost))
      failures.push_back("A*'s plan's mirror image costs " +
                         fixed(static_cast<double>(units) / kUnits, 7));
    const auto values = situate::mip::assignment(pm, space, mirrored);
    for (const auto& v : model.violations(values, 1e-9))
      failures.push_back("A*'s plan in the model: " + v);
    const double z = model.objective_value(values);
    if (std::abs(z - astar.cost) > tol)
      failures.push_back("A*'s plan in the model costs " + fixed(z, 7) + ", not " +
                         fixed(astar.cost, 7));
  }

  std::vector<std::string> comment = {
      "situate-mip-check: " + name,
      "domain " + domain_path + ", state " + state_path,
      "steps T = " + std::to_string(T) + (steps > 0 ? " (given)" : " (" + bound.why + ")"),
      "A* cost " + fixed(astar.cost, 6) + " in " + std::to_string(astar.steps.size()) + " steps",
      "x<op>_<t>: operator op is step t; n<t>: no-op; f<fact>_<t>: fact in state t;",
      "r<i>_<t>: robot at place i in state t; w<op>_<i>_<t>: move op from place i at step t;",
      "tau<t>: time of step t; c<fact>_<t>: carried fact held at step t times its time;",
      "d<fact>_<t>: the fact and its mirror image differ in state t" +
          (pm.symmetry.found ? " (" + pm.symmetry.a + " and " + pm.symmetry.b + " swapped)"
                             : std::string(" (no symmetry)"))};
  for (const auto o : task.ops.ids()) {
    const auto& op = task.ops[o];
    std::string s = "op " + std::to_string(o.index()) + ": " + task.bag[op.entry].term.str();
    for (const auto f : op.pre) s += " pre " + task.facts[f].str();
    comment.push_back(s);
  }
  for (std::size_t i = 0; i < pm.places.size(); ++i)
    comment.push_back("place " + std::to_string(i) + ": " +
                      (pm.places[i].valid() ? task.locations[pm.places[i]] : "(not known)"));
  for (const auto f : pm.facts)
    comment.push_back("fact " + std::to_string(f.index()) + ": " + task.facts[f].str());
  const std::string lp = work + "/model.lp";
  {
    std::ofstream out(lp);
    model.write_lp(out, comment);
    if (!out) {
      spdlog::error("{}: cannot write", lp);
      return 2;
    }
  }
  if (!model.trivially_infeasible().empty())
    failures.push_back("the model cannot hold: row " + model.trivially_infeasible());

  double seconds = std::nan("");
  double mip = std::nan("");
  double replayed = std::nan("");
  std::string status = "not run";
  bool solved = false;
  double bound_found = std::nan("");
  if (solver != "none") {
    const std::string sol = work + (solver == "cbc" ? "/solution.txt" : "/report.txt");
    const std::string log = work + "/solver.log";
    std::remove(sol.c_str());
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.0f", time_limit);
    // cbc: no relative gap, an absolute one far below a micro-unit, one thread (2 shared cores).
    const std::string cmd =
        solver == "cbc" ? "cbc " + quoted(lp) + " -sec " + limit +
                              " -ratioGap 0 -allowableGap 1e-9 -threads 1 -solve -solu " +
                              quoted(sol) + " > " + quoted(log) + " 2>&1"
                        : "glpsol --lp " + quoted(lp) + " --tmlim " + limit + " --mipgap 0 -o " +
                              quoted(sol) + " > " + quoted(log) + " 2>&1";
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = std::system(cmd.c_str());
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc != 0 && !std::filesystem::exists(sol)) {
      spdlog::error("{}: the solver failed (exit {}); see {}", name, rc, log);
      return 4;
    }
    auto answer = solver == "cbc" ? situate::mip::read_cbc_solution(sol, model)
                                  : situate::mip::read_glpsol_report(sol, model);
    if (!answer) {
      spdlog::error("{}", answer.error().str());
      return 4;
    }
    status = answer->status;
    solved = answer->optimal && answer->has_values;
    const std::string text = read_all(log);
    bound_found = solved ? answer->objective : situate::mip::bound_in_log(text, solver == "cbc");
    if (answer->has_values) {
      mip = answer->objective;
      std::string why;
      const auto ops = situate::mip::plan_of(pm, answer->values, why);
      Cost units = 0;
      if (!ops) {
        failures.push_back("the solver's plan: " + why);
      } else if (const std::string bad = situate::mip::replay(space, *ops, units); !bad.empty()) {
        failures.push_back("the solver's plan is not valid: " + bad);
      } else if (const std::string wrong = in_domain_task(task, *ops, units, T); !wrong.empty()) {
        failures.push_back("the solver's plan in the domain's task: " + wrong);
      } else {
        replayed = static_cast<double>(units) / kUnits;
        // What the solver says its plan costs must be the planner's cost, up to the per-step
        // rounding and the solver's tolerances.
        const double stol = 1e-5 + 1e-7 * std::abs(mip);
        if (std::abs(replayed - mip) > stol + tol)
          failures.push_back("the solver's plan costs " + fixed(replayed, 7) +
                             " in the planner, the solver says " + fixed(mip, 7));
        if (solved && std::abs(replayed - astar.cost) > tol)
          failures.push_back("the solver's optimum " + fixed(replayed, 7) + " is not A*'s " +
                             fixed(astar.cost, 7));
        if (!solved && replayed < astar.cost - tol)
          failures.push_back("the solver found a plan of " + fixed(replayed, 7) +
                             ", cheaper than A*'s " + fixed(astar.cost, 7));
      }
    }
    // Without an optimum, what the solver proved must still enclose A*'s cost.
    if (!solved && bound_found > astar.cost + 1e-5)
      failures.push_back("the solver's lower bound " + fixed(bound_found, 6) +
                         " is above A*'s cost " + fixed(astar.cost, 6));
    if (solved) {
      // The optimum itself, as the solver has it, against every optimal algorithm's cost.
      const double stol = 1e-5 + 1e-7 * std::abs(mip) + tol;
      if (std::abs(astar.cost - mip) > stol)
        failures.push_back("A*: cost " + fixed(astar.cost, 7) + ", the MIP optimum " +
                           fixed(mip, 7));
      for (std::size_t i = 0; i < optimal.size(); ++i)
        if (!optimal[i].found || std::abs(optimal[i].plan.cost - mip) > stol)
          failures.push_back(algorithms[i] + ": " +
                             (optimal[i].found ? "cost " + fixed(optimal[i].plan.cost, 7)
                                               : "no plan (" + optimal[i].problem + ")") +
                             ", the MIP optimum " + fixed(mip, 7));
      if (any_full.found && any_full.bound <= 1.0 && std::abs(any_full.plan.cost - mip) > stol)
        failures.push_back("anytime, proven optimal: cost " + fixed(any_full.plan.cost, 7) +
                           ", the MIP optimum " + fixed(mip, 7));
      if (any_full.found && (any_full.lower_bound > mip + 1e-5 || any_full.plan.cost < mip - 1e-5))
        failures.push_back("anytime: cost " + fixed(any_full.plan.cost, 6) + ", lower bound " +
                           fixed(any_full.lower_bound, 6) + " do not enclose " + fixed(mip, 6));
      if (any_w5.found && (any_w5.lower_bound > mip + 1e-5 || any_w5.plan.cost < mip - 1e-5))
        failures.push_back("anytime w=5: cost " + fixed(any_w5.plan.cost, 6) + ", lower bound " +
                           fixed(any_w5.lower_bound, 6) + " do not enclose " + fixed(mip, 6));
    }
  }

  std::string goal_list;
  for (const auto& g : goals) goal_list += (goal_list.empty() ? "" : " ") + g.action.str();
  if (header) {
    std::cout << "| instance | goal actions | bag | A* steps | T | A* cost | MIP optimum [bound, "
                 "best] | MIP plan "
                 "replayed | anytime cost / lower bound | anytime w=5 cost / lower bound | "
                 "solver time | rows | columns | binaries | check |\n";
    std::cout << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  }
  // Without a proven optimum, the MIP column gives [lower bound, best plan found].
  const std::string mip_text = solved ? fixed(mip)
                               : solver == "none"
                                   ? std::string("-")
                                   : "[" + fixed(bound_found) + ", " + fixed(replayed) + "]";
  const std::string check = solver == "none"    ? "model only"
                            : !failures.empty() ? "DISAGREE"
                            : solved            ? "agree"
                                                : "open (" + status + "), encloses A*";
  std::cout << "| " << name << " | " << goal_list << " | " << task.bag.size() << " | "
            << astar.steps.size() << " | " << T
            << (steps > 0 || !bound.proven ? " (not proven)" : "") << " | " << fixed(astar.cost)
            << " | " << mip_text << " | " << fixed(replayed) << " | " << fixed(any_full.plan.cost)
            << " / " << fixed(any_full.lower_bound) << " | " << fixed(any_w5.plan.cost) << " / "
            << fixed(any_w5.lower_bound) << " | "
            << (std::isfinite(seconds) ? fixed(seconds, 2) + " s" : std::string("-")) << " | "
            << model.rows().size() << " | " << model.vars().size() << " | " << model.binaries()
            << " | " << check << " |\n";
  for (const auto& f : failures) spdlog::error("{}: {}", name, f);
  if (!failures.empty()) return 1;
  return solver == "none" || solved ? 0 : 4;
}
