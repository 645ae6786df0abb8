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
#include <string_view>
#include <system_error>

#include "inference/generator.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/domain_json.hpp"
#include "schemas/state_io.hpp"
#include "schemas/paths.hpp"

namespace {

constexpr const char* kUsage =
    "usage: situate-generate --shelves S --items N --misplaced K --requests R\n"
    "                        [--unreported U] [--restock W] --seed X --out DIR\n"
    "                        [--template FILE]\n"
    "Writes a seeded supermarket to DIR/domain.json and DIR/state.json, for situate-infer.\n";

int fail(const std::string& msg) {
  std::cerr << "situate-generate: " << msg << "\n";
  return 2;
}

bool parse_number(std::string_view s, unsigned long long& out) {
  if (s.empty() || s.size() > 18) return false;
  unsigned long long v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<unsigned long long>(c - '0');
  }
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  situate::GeneratorSpec spec;
  spec.unreported = 0;
  std::string out_dir;
  std::string templ_path = "inference/domains/supermarket/domain.json";
  bool have_seed = false;
  int given = 0;  // of the four required counts

  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) return fail(std::string(a) + " needs a value (try --help)");
    const std::string_view v = argv[++i];
    unsigned long long n = 0;
    auto count = [&](int& field) {
      if (!parse_number(v, n) || n > 100000) return false;
      field = static_cast<int>(n);
      return true;
    };
    if (a == "--shelves" || a == "--items" || a == "--misplaced" || a == "--requests") {
      int& field = a == "--shelves" ? spec.shelves
                   : a == "--items" ? spec.items
                   : a == "--misplaced" ? spec.misplaced
                                        : spec.requests;
      if (!count(field)) return fail(std::string(a) + " needs a count, got '" + std::string(v) + "'");
      ++given;
    } else if (a == "--unreported") {
      if (!count(spec.unreported)) return fail("--unreported needs a count");
    } else if (a == "--restock") {
      if (!count(spec.restock)) return fail("--restock needs a count");
    } else if (a == "--seed") {
      if (!parse_number(v, n)) return fail("--seed needs a number");
      spec.seed = n;
      have_seed = true;
    } else if (a == "--out") {
      out_dir = v;
    } else if (a == "--template") {
      templ_path = v;
    } else {
      return fail("unknown option '" + std::string(a) + "' (try --help)");
    }
  }
  if (given < 4 || !have_seed || out_dir.empty())
    return fail("--shelves, --items, --misplaced, --requests, --seed and --out are required (try --help)");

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
  std::cout << "wrote " << domain_path << " and " << state_path << " (" << spec.shelves << " shelves, "
            << problem->domain.items.size() << " items, " << spec.misplaced << " misplaced, "
            << spec.requests << " requests, " << spec.restock << " in the warehouse, seed " << spec.seed
            << ")\n";
  return 0;
}
