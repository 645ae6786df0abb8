// situate-generate: writes a seeded supermarket as ordinary domain and state files, which
// situate-infer (and everything else) runs unchanged.
//
//   situate-generate --shelves S --items N --misplaced K --requests R [--unreported U]
//                    [--restock W] --seed X --out DIR [--template FILE]
//
// The store is inference/generator.hpp's: S shelves four to an aisle, N items, K misplaced,
// U unreported (default 0), R requests, W items waiting in the warehouse. The template domain
// (default: the shipped supermarket) gives the rules and primitives. Writes DIR/domain.json
// and DIR/state.json; each is read back and checked before the program says it is done.
// Exit codes: 0 written; 2 bad usage, counts that do not fit, or a file that cannot be written.
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include "inference/generator.hpp"
#include "logging/logging.hpp"
#include "schemas/command_line.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/domain_json.hpp"
#include "schemas/paths.hpp"
#include "schemas/state_io.hpp"

namespace {

int fail(const std::string& msg) {
  spdlog::error("{}", msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  situate::logging::init("situate-generate");
  situate::GeneratorSpec spec;
  spec.unreported = 0;
  std::string out_dir;
  std::string templ_path = "inference/domains/supermarket/domain.json";

  CLI::App app{
      "Writes a seeded supermarket to DIR/domain.json and DIR/state.json, for situate-infer.",
      "situate-generate"};
  situate::command_line_defaults(app);
  const auto count = CLI::Range(0, 100000);
  app.add_option("--shelves", spec.shelves, "shelves, four to an aisle")->required()->check(count);
  app.add_option("--items", spec.items, "items in the store")->required()->check(count);
  app.add_option("--misplaced", spec.misplaced, "items the assistant misplaced")
      ->required()
      ->check(count);
  app.add_option("--requests", spec.requests, "items customers ask for")->required()->check(count);
  app.add_option("--unreported", spec.unreported, "items nobody reported")
      ->check(count)
      ->capture_default_str();
  app.add_option("--restock", spec.restock, "items waiting in the warehouse")
      ->check(count)
      ->capture_default_str();
  app.add_option("--seed", spec.seed, "the seed")->required();
  app.add_option("--out", out_dir, "the directory to write")->required()->type_name("DIR");
  app.add_option("--template", templ_path, "the domain whose rules and primitives the store takes")
      ->type_name("FILE")
      ->capture_default_str();
  if (const int rc = situate::parse_command_line(app, argc, argv); rc >= 0) return rc;

  auto templ = situate::load_domain_file(situate::resolve_path(templ_path));
  if (!templ) return fail(templ.error().str());
  auto problem = situate::generate_supermarket(*templ, spec);
  if (!problem) return fail(problem.error().str());

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return fail(out_dir + ": cannot create the directory: " + ec.message());
  const std::string domain_path = (std::filesystem::path(out_dir) / "domain.json").string();
  const std::string state_path = (std::filesystem::path(out_dir) / "state.json").string();
  if (auto w = situate::write_json_file(situate::domain_to_json(problem->domain), domain_path); !w)
    return fail(w.error().str());
  if (auto w = situate::write_json_file(situate::state_to_json(problem->state), state_path); !w)
    return fail(w.error().str());

  // What was written must read back: the files are only useful if every program accepts them.
  auto domain = situate::load_domain_file(domain_path);
  if (!domain) return fail("wrote a domain that does not read back: " + domain.error().str());
  auto state = situate::load_state_file(state_path, *domain);
  if (!state) return fail("wrote a state that does not read back: " + state.error().str());
  std::cout << "wrote " << domain_path << " and " << state_path << " (" << spec.shelves
            << " shelves, " << problem->domain.items.size() << " items, " << spec.misplaced
            << " misplaced, " << spec.requests << " requests, " << spec.restock
            << " in the warehouse, seed " << spec.seed << ")\n";
  return 0;
}
