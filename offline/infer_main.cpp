// situate-infer: one daily-life inference cycle offline, no server, no robot (docs/contract.md).
//
//   situate-infer --domain FILE --state FILE [--json | --dot] [--algorithm NAME]
//                 [--tree-limit N] [--max-nodes N]
//
// Exit codes: 0 a plan was found; 3 the cycle ran but found no plan (the robot would fear
// and ask for help); 2 bad input or usage (one line on stderr naming the file and pointer).
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>

#include "inference/cycle.hpp"
#include "schemas/cycle_json.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"
#include "offline/infer_output.hpp"

namespace {

constexpr const char* kUsage =
    "usage: situate-infer --domain FILE --state FILE [--json | --dot]\n"
    "                     [--algorithm bfs|dfs|astar|anytime|exhaustive|permutations]\n"
    "                     [--tree-limit N] [--max-nodes N]\n"
    "Runs one daily-life inference cycle (diagnosis, decision making, planning) and prints\n"
    "the three trees with the chosen paths. --json prints one JSON object for scripts;\n"
    "--dot prints a Graphviz digraph. Exit 0: a plan; 3: no plan; 2: bad input.\n";

int usage_error(const std::string& msg) {
  std::cerr << "situate-infer: " << msg << " (try --help)\n";
  return 2;
}

bool parse_count(std::string_view s, std::size_t& out) {
  if (s.empty() || s.size() > 12) return false;
  std::size_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::size_t>(c - '0');
  }
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string domain_path, state_path;
  bool json = false, dot = false;
  std::size_t tree_limit = 2000, max_nodes = 0;
  situate::SearchAlgorithm algorithm = situate::SearchAlgorithm::kAstar;

  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--domain") {
      if (!value(domain_path)) return usage_error("--domain needs a file");
    } else if (a == "--state") {
      if (!value(state_path)) return usage_error("--state needs a file");
    } else if (a == "--json") {
      json = true;
    } else if (a == "--dot") {
      dot = true;
    } else if (a == "--algorithm") {
      if (!value(v)) return usage_error("--algorithm needs a name");
      auto alg = situate::parse_algorithm(v);
      if (!alg) return usage_error("unknown algorithm '" + v + "' (bfs, dfs, astar, anytime, exhaustive, permutations)");
      algorithm = *alg;
    } else if (a == "--tree-limit") {
      if (!value(v) || !parse_count(v, tree_limit)) return usage_error("--tree-limit needs a count");
    } else if (a == "--max-nodes") {
      if (!value(v) || !parse_count(v, max_nodes)) return usage_error("--max-nodes needs a count");
    } else {
      return usage_error("unknown argument '" + std::string(a) + "'");
    }
  }
  if (domain_path.empty() || state_path.empty()) return usage_error("--domain and --state are required");
  if (json && dot) return usage_error("choose one of --json and --dot");

  auto domain = situate::load_domain_file(domain_path);
  if (!domain) {
    std::cerr << domain.error().str() << '\n';
    return 2;
  }
  auto state = situate::load_state_file(state_path, *domain);
  if (!state) {
    std::cerr << state.error().str() << '\n';
    return 2;
  }

  situate::CycleOptions options;
  options.planning.algorithm = algorithm;
  options.planning.max_nodes = max_nodes;
  options.planning.tree_nodes = std::max<std::size_t>(tree_limit, 1);
  const situate::CycleResult cycle = situate::run_cycle(*domain, *state, options);

  if (json)
    std::cout << situate::cycle_to_json(cycle, tree_limit).dump() << '\n';
  else if (dot)
    std::cout << situate::render_dot(cycle, tree_limit);
  else
    std::cout << situate::render_text(cycle, domain->name + " (" + state_path + ")", 40);
  return cycle.ok() && !cycle.decision.chosen.empty() ? 0 : 3;
}
