// Decision making without the power set: on seeded random stores with many candidate goal
// actions and random bonuses (ties, zeros and negative ones included), the separable decision
// has the power set's score and the whole tree's choice, tie-break included.
#include <gtest/gtest.h>

#include <set>

#include "inference/decision.hpp"
#include "inference/diagnosis.hpp"
#include "inference/generator.hpp"
#include "tests/support/decision_checks.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

std::vector<std::string> strings(const std::vector<GoalAction>& v) {
  std::vector<std::string> out;
  out.reserve(v.size());
  for (const auto& g : v) out.push_back(g.action.str());
  return out;
}

TEST(DecisionSeparable, EqualsThePowerSetAndTheTree) {
  const Domain templ = testing::shipped_domain("supermarket");
  constexpr double kBonuses[] = {-3.0, 0.0, 2.0, 4.0, 4.0, 10.0};
  int compared = 0, large = 0, ties = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const int shelves = 2 + static_cast<int>(seed % 5);
    const int misplaced = 1 + static_cast<int>(seed % 6);
    const int requests = 1 + static_cast<int>(seed % 4);
    const GeneratedProblem g = testing::generated(
        templ, {shelves, misplaced + requests + 4, misplaced, 0, requests, seed});
    const DiagnosisResult dx = diagnose(g.domain, g.state);
    ASSERT_TRUE(dx.found) << dx.problem;
    for (const bool one_per_object : {true, false}) {
      Domain d = g.domain;
      d.decision.one_action_per_object = one_per_object;
      d.decision.bonuses["beta"] = kBonuses[(seed * 7 + (one_per_object ? 1 : 0)) % 6];
      d.decision.bonuses["gamma"] = kBonuses[(seed * 5 + 3) % 6];
      SCOPED_TRACE("seed " + std::to_string(seed) + (one_per_object ? " one per object" : " any"));
      const DecisionResult oracle = decide_exhaustive(d, g.state, dx);
      ASSERT_TRUE(oracle.stats.exhausted);
      DecisionOptions separable;
      separable.full_tree_limit = 0;  // always the separable method
      const DecisionResult r = decide(d, g.state, dx, separable);
      EXPECT_DOUBLE_EQ(r.score, oracle.score);
      // A valid decision: its bonuses sum to its score, one action per object when asked.
      testing::expect_valid_decision(r, one_per_object);
      // The whole tree chooses the same actions (same tie-break), and so does the default.
      DecisionOptions whole;
      whole.full_tree_limit = std::size_t{1} << 22;
      const DecisionResult tree = decide(d, g.state, dx, whole);
      EXPECT_EQ(strings(r.chosen), strings(tree.chosen));
      EXPECT_EQ(strings(decide(d, g.state, dx).chosen), strings(tree.chosen));
      // The chosen path of the display tree ends at a complete node and is as long as the levels.
      ASSERT_EQ(r.tree.chosen.size(), r.objects.size());
      if (!r.tree.chosen.empty()) {
        EXPECT_TRUE(r.tree.nodes[static_cast<std::size_t>(r.tree.chosen.back())].complete);
      }
      ++compared;
      if (oracle.candidates.size() >= 8) ++large;
      if (d.decision.bonuses["beta"] == d.decision.bonuses["gamma"] ||
          d.decision.bonuses["beta"] == 0.0)
        ++ties;
    }
  }
  EXPECT_GE(compared, 150);
  EXPECT_GE(large, 20);  // many instances have a power set of 256 subsets or more
  EXPECT_GE(ties, 10);
}

// The separable method is linear: it expands one node per level and generates one per option.
TEST(DecisionSeparable, WorkIsLinearInTheCandidates) {
  const Domain templ = testing::shipped_domain("supermarket");
  const GeneratedProblem g = testing::generated(templ, {8, 30, 10, 0, 6, 3});
  const DiagnosisResult dx = diagnose(g.domain, g.state);
  ASSERT_TRUE(dx.found);
  DecisionOptions o;
  o.full_tree_limit = 0;
  const DecisionResult r = decide(g.domain, g.state, dx, o);
  EXPECT_EQ(r.stats.expanded, r.objects.size());
  EXPECT_EQ(r.stats.generated, r.candidates.size() + r.objects.size());
  EXPECT_GE(r.candidates.size(), 8U);
}

}  // namespace
}  // namespace situate
