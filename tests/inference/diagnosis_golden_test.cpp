// Golden answers of the exact diagnosis on 16-40-shelf stores, where neither the full tree nor
// the assignment oracle (diagnosis_oracle_test.cpp) can follow: the best hypothesis (its score,
// route, placements and actions) and the branch and bound's node counts, stored in
// tests/inference/data/diagnosis_exact_golden.txt. A change to an answer or to the number of
// nodes searched fails here; a change meant to alter them rewrites the file (the command is in
// its header) and says why in its commit.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "inference/diagnosis.hpp"
#include "inference/generator.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

const std::string kGolden =
    std::string(SITUATE_SOURCE_DIR) + "/tests/inference/data/diagnosis_exact_golden.txt";

// Shelves, items, misplaced, unreported, requests; each with seeds 1 to 3.
const GeneratorSpec kStores[] = {
    {16, 48, 8, 1, 2, 0},  {20, 60, 10, 1, 3, 0},  {24, 72, 12, 2, 3, 0},
    {30, 90, 15, 2, 4, 0}, {40, 120, 20, 2, 4, 0},
};
constexpr std::uint64_t kSeeds = 3;
constexpr std::size_t kBudget = 20000;

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// One store's record: "key value..." lines, as the file holds them.
std::vector<std::pair<std::string, std::string>> record(const DiagnosisResult& dx) {
  std::vector<std::pair<std::string, std::string>> r;
  r.emplace_back("found", dx.found ? "1" : "0");
  r.emplace_back("problem", dx.problem);
  r.emplace_back("exhausted", dx.stats.exhausted ? "1" : "0");
  r.emplace_back("expanded", std::to_string(dx.stats.expanded));
  r.emplace_back("generated", std::to_string(dx.stats.generated));
  r.emplace_back("hypotheses", std::to_string(dx.hypotheses));
  r.emplace_back("score", number(dx.best.score));
  r.emplace_back("route", number(dx.best.route));
  std::string features, placed, lost, actions;
  for (const double f : dx.best.features) features += (features.empty() ? "" : " ") + number(f);
  for (const auto& [item, at] : dx.best.placed)
    placed += (placed.empty() ? "" : " ") + item + "=" + at;
  for (const auto& item : dx.best.lost) lost += (lost.empty() ? "" : " ") + item;
  for (const auto& a : dx.best.actions)
    actions += (actions.empty() ? "" : " ") + a.action.str() + "@" + a.context;
  r.emplace_back("features", features);
  r.emplace_back("placed", placed);
  r.emplace_back("lost", lost);
  r.emplace_back("actions", actions);
  return r;
}

std::string store_name(const GeneratorSpec& s) {
  return std::to_string(s.shelves) + "/" + std::to_string(s.items) + "/" +
         std::to_string(s.misplaced) + "/" + std::to_string(s.unreported) + "/" +
         std::to_string(s.requests) + " seed " + std::to_string(s.seed);
}

// The file: per store a "store NAME" line, then its record's lines, "key value".
std::map<std::string, std::map<std::string, std::string>> read_golden() {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::ifstream in(kGolden);
  std::string line, store;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto sp = line.find(' ');
    const std::string key = line.substr(0, sp);
    const std::string value = sp == std::string::npos ? "" : line.substr(sp + 1);
    if (key == "store")
      store = value;
    else
      out[store][key] = value;
  }
  return out;
}

TEST(DiagnosisGolden, AnswersAndNodeCountsOnSixteenToFortyShelvesAreTheStoredOnes) {
  const Domain templ = testing::shipped_domain("supermarket");
  // SITUATE_WRITE_GOLDEN=1 writes the file from this build instead (and fails, so that it is
  // never left on).
  const bool write = std::getenv("SITUATE_WRITE_GOLDEN") != nullptr;
  const auto golden = write ? decltype(read_golden()){} : read_golden();
  std::ostringstream out;
  out << "# The exact diagnosis's answers and node counts on generated stores (situate-generate's\n"
         "# generator, inference/generator.hpp; shelves/items/misplaced/unreported/requests and\n"
         "# seed; then the same stores with the weights 0, -1.5, 0.5 and a budget of 20,000 "
         "nodes),\n"
         "# checked by tests/inference/diagnosis_golden_test.cpp. Written by\n"
         "#   SITUATE_WRITE_GOLDEN=1 build/bin/situate_inference_tests \\\n"
         "#     --gtest_filter='DiagnosisGolden.*'\n"
         "# (the test then fails, having written this file). Rewrite it only for a change meant\n"
         "# to alter an answer or the nodes searched, and say why in the commit.\n";
  int stores = 0;
  for (const bool reweighed : {false, true})
    for (const GeneratorSpec& base : kStores)
      for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
        GeneratorSpec spec = base;
        spec.seed = seed;
        GeneratedProblem g = testing::generated(templ, spec);
        // And with misplacing free and placing cheap, where many hypotheses tie on score and the
        // search's bounds, route cuts and key bound decide (hundreds to thousands of nodes).
        if (reweighed) {
          auto& scoring = g.domain.diagnosis.scoring;
          ASSERT_EQ(scoring.size(), 3u);
          scoring[0].weight = 0.0;
          scoring[1].weight = -1.5;
          scoring[2].weight = 0.5;
        }
        DiagnosisOptions options;
        if (reweighed) options.max_nodes = kBudget;
        const DiagnosisResult dx = diagnose(g.domain, g.state, options);
        const std::string name = store_name(spec) + (reweighed ? ", weights 0 -1.5 0.5" : "");
        const auto r = record(dx);
        ++stores;
        out << "store " << name << "\n";
        for (const auto& [k, v] : r) out << k << " " << v << "\n";
        if (write) continue;
        SCOPED_TRACE(name);
        const auto it = golden.find(name);
        ASSERT_NE(it, golden.end()) << "not in " << kGolden;
        for (const auto& [k, v] : r) {
          const auto want = it->second.find(k);
          ASSERT_NE(want, it->second.end()) << k;
          if (k == "route")  // a sum of square roots: the last bits may differ between builds
            EXPECT_NEAR(std::stod(v), std::stod(want->second), 1e-9) << k;
          else
            EXPECT_EQ(v, want->second) << k;
        }
      }
  RecordProperty("stores", stores);
  EXPECT_EQ(stores, 30);
  if (write) {
    std::ofstream f(kGolden);
    f << out.str();
    FAIL() << "wrote " << kGolden << (f ? "" : " (failed)");
  }
}

}  // namespace
}  // namespace situate
