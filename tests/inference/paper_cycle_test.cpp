// Golden tests: on the paper's moment of failure at shelf1 the engine reproduces the paper's
// diagnosis, candidate goal actions, decision and plan (docs/paper.md), with every algorithm.
#include <gtest/gtest.h>

#include <algorithm>

#include "inference/cycle.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

std::vector<std::string> strings(const std::vector<DiagnosedAction>& v) {
  std::vector<std::string> out;
  out.reserve(v.size());
  for (const auto& a : v) out.push_back(a.action.str());
  return out;
}
std::vector<std::string> strings(const std::vector<GoalAction>& v) {
  std::vector<std::string> out;
  out.reserve(v.size());
  for (const auto& a : v) out.push_back(a.action.str());
  return out;
}
std::vector<std::string> labels(const Plan& p) {
  std::vector<std::string> out;
  out.reserve(p.steps.size());
  for (const auto& s : p.steps) out.push_back(s.label);
  return out;
}

class PaperCycle : public ::testing::Test {
 protected:
  Domain domain_ = testing::shipped_domain("supermarket");
  WorldState state_ = testing::shipped_state("supermarket", "paper-state.json", domain_);
};

TEST_F(PaperCycle, DiagnosisIsThePapers) {
  const DiagnosisResult dx = diagnose(domain_, state_);
  ASSERT_TRUE(dx.found) << dx.problem;
  EXPECT_EQ(
      strings(dx.best.actions),
      (std::vector<std::string>{"move(shelf3)", "place(biscuits)", "move(shelf2)", "misplace(soda)",
                                "move(shelf1)", "place(beer)", "misplace(soup)"}));
  EXPECT_EQ(dx.unaccounted, (std::vector<std::string>{"soda", "biscuits"}));
  EXPECT_EQ(dx.best.placed.at("soda"), "shelf2");
  EXPECT_EQ(dx.best.placed.at("biscuits"), "shelf3");
  EXPECT_TRUE(dx.best.lost.empty());
  // The paper's heuristics: two wrongly placed, the reported distribution [2,1,1] exactly,
  // four objects placed; and the assistant's route shelf3 -> shelf2 -> shelf1 from the warehouse.
  EXPECT_EQ(dx.best.features, (std::vector<double>{2, 0, 4}));
  EXPECT_DOUBLE_EQ(dx.best.route, 3.0);
  // The tree starts from the observation at shelf1, as in the paper's Figure 1.
  ASSERT_FALSE(dx.tree.chosen.empty());
  EXPECT_EQ(dx.tree.nodes[static_cast<std::size_t>(dx.tree.chosen[0])].label, "misplace(soup)");
  EXPECT_GT(dx.hypotheses, 1u);
}

TEST_F(PaperCycle, CandidateGoalActionsAndDecision) {
  const DiagnosisResult dx = diagnose(domain_, state_);
  const DecisionResult dm = decide(domain_, state_, dx);
  std::vector<std::string> cands = strings(dm.candidates);
  std::sort(cands.begin(), cands.end());
  EXPECT_EQ(cands, (std::vector<std::string>{"bring(soda,shelf2)", "rearrange(soda,shelf1)",
                                             "rearrange(soup,shelf2)"}));
  EXPECT_EQ(strings(dm.chosen),
            (std::vector<std::string>{"rearrange(soup,shelf2)", "bring(soda,shelf2)"}));
  EXPECT_DOUBLE_EQ(dm.score, 14.0);  // beta + gamma
  // The exhaustive baseline agrees on the value.
  EXPECT_DOUBLE_EQ(decide_exhaustive(domain_, state_, dx).score, dm.score);
}

TEST_F(PaperCycle, GammaAboveBetaPrefersOrderOverTheCustomer) {
  domain_.decision.bonuses["gamma"] = 12;  // now gamma > beta
  const DiagnosisResult dx = diagnose(domain_, state_);
  const DecisionResult dm = decide(domain_, state_, dx);
  EXPECT_EQ(strings(dm.chosen),
            (std::vector<std::string>{"rearrange(soup,shelf2)", "rearrange(soda,shelf1)"}));
}

const std::vector<std::string> kPaperPlan = {"move(shelf1)", "search(soup)",   "grasp(soup)",
                                             "move(shelf2)", "release(soup)",  "search(soda)",
                                             "grasp(soda)",  "move(customer)", "release(soda)"};

// Its cost (time, risk and carrying, summed over its steps: PlanningResult's cost), as every
// exact algorithm finds it.
constexpr double kPaperPlanCost = 24.325344;

class PaperPlan : public PaperCycle, public ::testing::WithParamInterface<SearchAlgorithm> {};

TEST_P(PaperPlan, EveryAlgorithmFindsThePapersPlan) {
  CycleOptions o;
  o.planning.algorithm = GetParam();
  const CycleResult c = run_cycle(domain_, state_, o);
  ASSERT_TRUE(c.planning.found) << c.planning.problem;
  if (GetParam() == SearchAlgorithm::kPermutations) {
    // The original's baseline uses every primitive exactly once: the paper's steps, maybe in
    // another order, at the same cost.
    std::vector<std::string> got = labels(c.planning.plan), want = kPaperPlan;
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
  } else {
    EXPECT_EQ(labels(c.planning.plan), kPaperPlan);
  }
  EXPECT_NEAR(c.planning.plan.cost, kPaperPlanCost, 1e-9);
  EXPECT_EQ(c.planning.bound, 1.0);
  EXPECT_GT(c.planning.plan.probability, 0.0);
  EXPECT_LT(c.planning.plan.probability, 1.0);
  EXPECT_GT(c.planning.stats.expanded, 0u);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, PaperPlan,
                         ::testing::Values(SearchAlgorithm::kAstar, SearchAlgorithm::kBfs,
                                           SearchAlgorithm::kDfs, SearchAlgorithm::kExhaustive,
                                           SearchAlgorithm::kPermutations),
                         [](const ::testing::TestParamInfo<SearchAlgorithm>& p) {
                           return to_string(p.param);
                         });

TEST_F(PaperCycle, AStarExpandsFewerNodesThanUninformedSearch) {
  CycleOptions astar, bfs;
  bfs.planning.algorithm = SearchAlgorithm::kBfs;
  const auto a = run_cycle(domain_, state_, astar);
  const auto b = run_cycle(domain_, state_, bfs);
  EXPECT_DOUBLE_EQ(a.planning.plan.cost, b.planning.plan.cost);
  EXPECT_LT(a.planning.stats.expanded, b.planning.stats.expanded);
}

TEST_F(PaperCycle, EmotionsOfTheFirstCycle) {
  const CycleResult c = run_cycle(domain_, state_);
  ASSERT_GE(c.emotions.size(), 2u);
  EXPECT_EQ(c.emotions[0].emotion, Emotion::kSurprise);
  EXPECT_EQ(c.emotions[1].emotion, Emotion::kSad);
  EXPECT_TRUE(c.ok());
}

TEST_F(PaperCycle, TheReportedDistributionSteersTheDiagnosis) {
  // Not the paper's run: had the assistant said he put the soup on shelf3, the reported
  // distribution would be [2,0,2], and the soda is best hypothesized beside the biscuits.
  for (auto& p : state_.report)
    if (p.item == "soup") p.location = "shelf3";
  const DiagnosisResult dx = diagnose(domain_, state_);
  ASSERT_TRUE(dx.found);
  EXPECT_EQ(dx.best.placed.at("soda"), "shelf3");
  EXPECT_EQ(dx.best.placed.at("biscuits"), "shelf3");
}

TEST_F(PaperCycle, AnItemCanBeHypothesizedLost) {
  // With nowhere unobserved left for it, the soda must be lost.
  state_.observations.push_back({std::string("shelf2"), {Term("cereal")}});
  state_.observations.push_back({std::string("shelf3"), {Term("biscuits")}});
  const DiagnosisResult dx = diagnose(domain_, state_);
  ASSERT_TRUE(dx.found) << dx.problem;
  EXPECT_EQ(dx.best.lost, (std::vector<std::string>{"soda"}));
}

}  // namespace
}  // namespace situate
