// situate-infer: one daily-life inference cycle offline, no server, no robot (docs/contract.md).
//
//   situate-infer --domain FILE --state FILE [--json | --dot] [--algorithm NAME]
//                 [--tree-limit N] [--max-nodes N] [--max-memory-mb N] [--deadline-ms N]
//
// Exit codes: 0 a plan was found; 3 the cycle ran but found no plan (the robot would fear
// and ask for help); 2 bad input or usage (one line on stderr naming the file and pointer).
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>

#include "inference/cycle.hpp"
#include "logging/logging.hpp"
#include "offline/infer_output.hpp"
#include "schemas/command_line.hpp"
#include "schemas/cycle_json.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"

int main(int argc, char** argv) {
  situate::logging::init("situate-infer");
  // The server's search (server/config.hpp planning_algorithm): a first try here answers as
  // the server would, a plan with its bound by the deadline where A* would answer none.
  std::string domain_path, state_path, algorithm_name = "anytime";
  bool json = false, dot = false;
  std::size_t tree_limit = 2000, max_nodes = 0, max_memory_mb = 0;
  unsigned deadline_ms = 0;

  CLI::App app{
      "Runs one daily-life inference cycle (diagnosis, decision making, planning) and prints the\n"
      "three trees with the chosen paths. Exit 0: a plan; 3: no plan; 2: bad input.",
      "situate-infer"};
  situate::command_line_defaults(app);
  app.add_option("--domain", domain_path, "the domain file (schemas/domain.schema.json)")
      ->required()
      ->type_name("FILE");
  app.add_option("--state", state_path, "the state file (schemas/state.schema.json)")
      ->required()
      ->type_name("FILE");
  auto* as_json = app.add_flag("--json", json, "print one JSON object, for scripts");
  app.add_flag("--dot", dot, "print a Graphviz digraph of the three trees")->excludes(as_json);
  app.add_option("--algorithm", algorithm_name,
                 "the planner's search: anytime (the server's), astar, bfs, dfs, exhaustive, "
                 "permutations")
      ->check(
          [](const std::string& v) {
            return situate::parse_algorithm(v)
                       ? std::string()
                       : "unknown algorithm '" + v +
                             "' (bfs, dfs, astar, anytime, exhaustive, permutations)";
          },
          "ALGORITHM")
      ->capture_default_str();
  app.add_option("--tree-limit", tree_limit, "the nodes of each tree shown")->capture_default_str();
  app.add_option("--max-nodes", max_nodes, "the planner's node budget (0: the domain's)")
      ->capture_default_str();
  app.add_option("--max-memory-mb", max_memory_mb,
                 "the memory each planning search may take, in MiB (0: the domain's)")
      ->check(CLI::Range(std::size_t{0}, std::size_t{1} << 20))
      ->capture_default_str();
  app.add_option(
         "--deadline-ms", deadline_ms,
         "the cycle's deadline in milliseconds, as the server's cycle_deadline_ms (0: none); "
         "the anytime planner answers with its best plan by then")
      ->check(CLI::Range(0U, 86400000U))
      ->capture_default_str();
  if (const int rc = situate::parse_command_line(app, argc, argv); rc >= 0) return rc;
  const situate::SearchAlgorithm algorithm = *situate::parse_algorithm(algorithm_name);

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

  situate::CycleOptions options;
  options.planning.algorithm = algorithm;
  options.planning.max_nodes = max_nodes;
  options.planning.tree_nodes = std::max<std::size_t>(tree_limit, 1);
  options.planning.max_memory_bytes = max_memory_mb * (std::size_t{1024} * 1024);
  if (deadline_ms > 0)
    options.stop = situate::StopCondition::within(std::chrono::milliseconds(deadline_ms));
  // Long plans: each cheaper plan the anytime planner finds, as it finds it (after the first
  // tenth of a second; before it, at debug level).
  options.planning.progress = [](double cost, double lower_bound, double microseconds) {
    spdlog::log(microseconds >= 1e5 ? spdlog::level::info : spdlog::level::debug,
                "planning: a plan of cost {:.3f} (proven lower bound {:.3f}) after {:.1f} ms", cost,
                lower_bound, microseconds / 1000.0);
  };
  const situate::CycleResult cycle = situate::run_cycle(*domain, *state, options);

  if (json)
    std::cout << situate::cycle_to_json(cycle, tree_limit).dump() << '\n';
  else if (dot)
    std::cout << situate::render_dot(cycle, tree_limit);
  else
    std::cout << situate::render_text(cycle, domain->name + " (" + state_path + ")", 40);
  return cycle.ok() && !cycle.decision.chosen.empty() ? 0 : 3;
}
