// The exact diagnosis (branch and bound over assignments, orderings recovered) returns the
// same best hypothesis as the paper's full tree: on many seeded small stores, in variants
// that exercise ties, several explanations per fact, equal report ranks, earlier observations
// and a travel cost without the triangle inequality; and it keeps the chosen path in the
// display tree when the tree is cut.
#include <gtest/gtest.h>

#include <set>

#include "inference/diagnosis.hpp"
#include "inference/generator.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

Term term(const std::string& s) {
  auto t = parse_term(s);
  if (!t) throw std::runtime_error(t.error().str());
  return *t;
}

std::vector<std::string> sequence(const Hypothesis& h) {
  std::vector<std::string> out;
  for (const auto& a : h.actions) out.push_back(a.action.str() + "@" + a.context);
  return out;
}

DiagnosisResult full_tree(const Domain& d, const WorldState& s) {
  DiagnosisOptions o;
  o.method = DiagnosisMethod::kFullTree;
  return diagnose(d, s, o);
}

// The chosen path of the tree spells the best hypothesis backwards and ends complete.
void expect_chosen_path_marked(const DiagnosisResult& dx) {
  const auto& t = dx.tree;
  ASSERT_EQ(t.chosen.size(), dx.best.actions.size());
  for (std::size_t i = 0; i < t.chosen.size(); ++i) {
    const TreeNode& n = t.nodes[static_cast<std::size_t>(t.chosen[i])];
    EXPECT_EQ(n.parent, i == 0 ? -1 : t.chosen[i - 1]);
    EXPECT_EQ(n.label, dx.best.actions[dx.best.actions.size() - 1 - i].action.str());
  }
  if (!t.chosen.empty()) {
    const TreeNode& leaf = t.nodes[static_cast<std::size_t>(t.chosen.back())];
    EXPECT_TRUE(leaf.complete);
    EXPECT_DOUBLE_EQ(leaf.score, dx.best.score);
    EXPECT_DOUBLE_EQ(leaf.values.at("route"), dx.best.route);
  }
}

// Compares the exact method with the full tree; false when the tree did not finish.
bool same_as_full_tree(const Domain& d, const WorldState& s, const std::string& what) {
  const DiagnosisResult ref = full_tree(d, s);
  if (!ref.stats.exhausted) return false;
  const DiagnosisResult dx = diagnose(d, s);
  SCOPED_TRACE(what);
  EXPECT_EQ(dx.found, ref.found);
  EXPECT_EQ(dx.problem, ref.problem);
  EXPECT_TRUE(dx.stats.exhausted);
  EXPECT_EQ(sequence(dx.best), sequence(ref.best));
  EXPECT_EQ(dx.best.placed, ref.best.placed);
  EXPECT_EQ(dx.best.lost, ref.best.lost);
  EXPECT_EQ(dx.best.features, ref.best.features);
  EXPECT_DOUBLE_EQ(dx.best.score, ref.best.score);
  EXPECT_DOUBLE_EQ(dx.best.route, ref.best.route);
  EXPECT_EQ(dx.unaccounted, ref.unaccounted);
  EXPECT_EQ(dx.candidates, ref.candidates);
  if (dx.found) expect_chosen_path_marked(dx);
  if (!ref.tree.truncated && ref.tree.nodes.size() <= DiagnosisOptions{}.display_nodes) {
    // A tree within the display budget is the reference tree itself, with the same path marked.
    EXPECT_EQ(dx.tree.nodes.size(), ref.tree.nodes.size());
    EXPECT_EQ(dx.tree.chosen, ref.tree.chosen);
    EXPECT_FALSE(dx.tree.truncated);
  }
  return true;
}

class DiagnosisExact : public ::testing::Test {
 protected:
  Domain templ_ = testing::shipped_domain("supermarket");

  GeneratedProblem make(const GeneratorSpec& spec) const {
    return testing::generated(templ_, spec);
  }
};

const GeneratorSpec kSmall[] = {
    {2, 4, 1, 0, 1, 0}, {3, 5, 1, 1, 1, 0}, {3, 6, 2, 1, 1, 0}, {3, 7, 2, 0, 2, 0},
    {4, 6, 2, 1, 1, 0}, {4, 7, 3, 0, 2, 0}, {3, 8, 3, 1, 2, 0}, {5, 6, 2, 1, 1, 0},
};

TEST_F(DiagnosisExact, SameBestHypothesisAsTheFullTreeOnSeededStores) {
  int compared = 0, skipped = 0;
  for (const auto& base : kSmall)
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      const GeneratedProblem g = make(spec);
      const std::string what =
          "S=" + std::to_string(spec.shelves) + " N=" + std::to_string(spec.items) +
          " K=" + std::to_string(spec.misplaced) + " seed=" + std::to_string(seed);
      (same_as_full_tree(g.domain, g.state, what) ? compared : skipped) += 1;
    }
  RecordProperty("compared", compared);
  RecordProperty("skipped", skipped);
  EXPECT_GE(compared, 200) << skipped << " stores were too big for the full tree";
}

// Variants on the same stores. Each names what it exercises.
TEST_F(DiagnosisExact, SameAsTheFullTreeWithSeveralExplanationsAndPriors) {
  // Two explanations of a home placement (and of every observed fact at home), with priors and
  // support: more choices, more ties broken by the key.
  int compared = 0;
  for (const auto& base : kSmall)
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      GeneratedProblem g = make(spec);
      DiagnosisRule stock;
      stock.action = term("stock(I)");
      stock.produces = {term("on(I,N)")};
      stock.requires_ = {term("belongs(I,N)")};
      stock.supported_by = {term("requested(I)")};
      stock.prior = seed % 2 ? 0.5 : 0.0;
      g.domain.diagnosis.rules.push_back(stock);
      g.domain.diagnosis.scoring.push_back({"prior", ScoringFeature::Kind::kPrior, {}, 1.0});
      g.domain.diagnosis.scoring.push_back({"support", ScoringFeature::Kind::kSupport, {}, 0.25});
      for (const auto& r : g.state.requests) g.state.facts.push_back(Term("requested", {Term(r)}));
      compared +=
          same_as_full_tree(g.domain, g.state, "stock, seed " + std::to_string(seed)) ? 1 : 0;
    }
  RecordProperty("compared", compared);
  EXPECT_GE(compared, 40);
}

TEST_F(DiagnosisExact, SameAsTheFullTreeWithUnreportedBeliefsAndEarlierObservations) {
  // Stores with several unreported items as well: they share the last report rank.
  std::vector<GeneratorSpec> specs(std::begin(kSmall), std::end(kSmall));
  specs.insert(specs.end(),
               {{3, 6, 1, 2, 1, 0}, {3, 7, 1, 3, 1, 0}, {4, 7, 1, 2, 1, 0}, {2, 6, 1, 3, 1, 0}});
  int compared = 0;
  for (const auto& base : specs)
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      GeneratedProblem g = make(spec);
      // The robot believes the unreported items are where they truly are: unaccounted items of
      // equal report rank, which the tree never puts in one context.
      g.state.beliefs = g.state.report;
      std::set<std::string> reported;
      for (const auto& p : g.state.report) reported.insert(p.item);
      for (const auto& p : g.truth)
        if (!reported.count(p.item)) g.state.beliefs.push_back(p);
      // Earlier, the robot saw another shelf: its true contents (or nothing, every third seed).
      const std::string current = *g.state.observations.back().at;
      const std::string other =
          g.domain.diagnosis.contexts[seed % g.domain.diagnosis.contexts.size()];
      if (other != current) {
        Observation o;
        o.at = other;
        if (seed % 3 != 0)
          for (const auto& p : g.truth)
            if (p.location == other) o.seen.push_back(Term(p.item));
        g.state.observations.insert(g.state.observations.begin(), o);
      }
      compared +=
          same_as_full_tree(g.domain, g.state, "beliefs, seed " + std::to_string(seed)) ? 1 : 0;
    }
  RecordProperty("compared", compared);
  EXPECT_GE(compared, 40);
}

TEST_F(DiagnosisExact, SameAsTheFullTreeWhenTravelBreaksTheTriangleInequality) {
  int compared = 0;
  for (const auto& base : kSmall)
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      GeneratedProblem g = make(spec);
      const auto& ctx = g.domain.diagnosis.contexts;
      // A detour is cheaper than the direct way between the first and the last shelf, and
      // some legs cost nothing: routes tie often.
      g.domain.travel_costs[{ctx.front(), ctx.back()}] = 50.0;
      if (ctx.size() > 2) g.domain.travel_costs[{ctx[1], "warehouse"}] = 0.0;
      compared +=
          same_as_full_tree(g.domain, g.state, "travel, seed " + std::to_string(seed)) ? 1 : 0;
    }
  RecordProperty("compared", compared);
  EXPECT_GE(compared, 40);
}

TEST_F(DiagnosisExact, SameAsTheFullTreeWithoutAnOrigin) {
  int compared = 0;
  for (const auto& base : kSmall)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      GeneratedProblem g = make(spec);
      g.domain.diagnosis.origin.reset();
      compared +=
          same_as_full_tree(g.domain, g.state, "no origin, seed " + std::to_string(seed)) ? 1 : 0;
    }
  RecordProperty("compared", compared);
  EXPECT_GE(compared, 20);
}

TEST_F(DiagnosisExact, ThePapersStateGivesThePapersTree) {
  const Domain d = testing::shipped_domain("supermarket");
  const WorldState s = testing::shipped_state("supermarket", "paper-state.json", d);
  EXPECT_TRUE(same_as_full_tree(d, s, "paper"));
}

TEST_F(DiagnosisExact, ThePuddleUsesTheTree) {
  const Domain d = testing::shipped_domain("puddle");
  for (const char* f : {"rainy-state.json", "sunny-state.json", "dripping-state.json"})
    EXPECT_TRUE(same_as_full_tree(d, testing::shipped_state("puddle", f, d), f));
}

TEST_F(DiagnosisExact, SameAsTheFullTreeOnStoresWiderThanSixteenShelves) {
  // More visitable contexts than a table over all their subsets could hold (2^k x k routes):
  // few items, so that the full tree still finishes (55,727 to 282,983 nodes).
  const GeneratorSpec wide[] = {
      {18, 3, 1, 0, 1, 0}, {20, 3, 2, 0, 1, 0}, {24, 4, 1, 1, 1, 0}, {30, 3, 1, 0, 2, 0}};
  int compared = 0;
  for (const auto& base : wide)
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      GeneratedProblem g = make(spec);
      g.domain.diagnosis.max_tree_nodes = 2'000'000;
      compared +=
          same_as_full_tree(g.domain, g.state,
                            "S=" + std::to_string(spec.shelves) + " seed " + std::to_string(seed))
              ? 1
              : 0;
      if (seed == 1) {  // and the exact method answered, not the tree again
        EXPECT_LT(diagnose(g.domain, g.state).stats.expanded * 10,
                  full_tree(g.domain, g.state).stats.expanded);
      }
    }
  RecordProperty("compared", compared);
  EXPECT_EQ(compared, 24);
}

// ---- budgets -------------------------------------------------------------------------------

TEST_F(DiagnosisExact, ALargeStoreIsExactAndItsDisplayTreeHoldsTheChosenPath) {
  const GeneratedProblem g = make({8, 30, 8, 3, 3, 1});
  const DiagnosisResult dx = diagnose(g.domain, g.state);
  ASSERT_TRUE(dx.found);
  EXPECT_TRUE(dx.stats.exhausted);
  EXPECT_TRUE(dx.tree.truncated);
  EXPECT_LE(dx.tree.nodes.size(), DiagnosisOptions{}.display_nodes + dx.best.actions.size());
  expect_chosen_path_marked(dx);
  EXPECT_EQ(dx.best.placed.size() + dx.best.lost.size(), dx.unaccounted.size());
  // The full tree stops at its budget and is then not exact.
  Domain small_budget = g.domain;
  small_budget.diagnosis.max_tree_nodes = 5000;
  const DiagnosisResult ref = full_tree(small_budget, g.state);
  EXPECT_FALSE(ref.stats.exhausted);
  EXPECT_TRUE(ref.tree.truncated);
  EXPECT_LE(ref.tree.nodes.size(), 5000u);
  EXPECT_GE(dx.best.score, ref.best.score - 1e-9);
}

// Deadlines from 50 us up, each half as long again, on stores whose diagnosis takes from a few
// milliseconds to a second: some stop it while it builds its problem, some in its search, the
// rest let it finish, on a fast machine as on a slow one (40/200 seed 2 searches 4,606 nodes).
TEST_F(DiagnosisExact, StoppedItAnswersWithTheBestFoundAndABoundOnTheBest) {
  const GeneratorSpec stores[] = {{16, 64, 16, 0, 4, 1},
                                  {20, 100, 20, 0, 5, 2},
                                  {30, 150, 30, 0, 6, 3},
                                  {40, 200, 40, 0, 8, 2}};
  int stopped = 0, with_bound = 0, with_incumbent = 0;
  for (const auto& spec : stores) {
    const GeneratedProblem g = make(spec);
    const DiagnosisResult whole = diagnose(g.domain, g.state);
    ASSERT_TRUE(whole.found && whole.stats.exhausted);
    EXPECT_FALSE(whole.score_bound.has_value());
    for (int us = 50; us <= 300'000; us += us / 2) {
      DiagnosisOptions o;
      o.stop = StopCondition::within(std::chrono::microseconds(us));
      const DiagnosisResult r = diagnose(g.domain, g.state, o);
      if (r.stopped == StopReason::kNone) continue;  // it finished within the deadline
      ++stopped;
      SCOPED_TRACE("S=" + std::to_string(spec.shelves) + ", " + std::to_string(us) + " us");
      EXPECT_FALSE(r.stats.exhausted);
      EXPECT_EQ(r.problem, "deadline");
      // Stopped while its problem was still being built: no bound yet, and no answer.
      if (!r.score_bound) {
        EXPECT_FALSE(r.found);
        continue;
      }
      ++with_bound;
      EXPECT_GE(*r.score_bound, whole.best.score - 1e-9);  // proven: nothing scores above it
      // With an incumbent, it is the answer.
      EXPECT_EQ(r.found, r.score_found.has_value());
      if (r.score_found) {
        ++with_incumbent;
        EXPECT_LE(*r.score_found, whole.best.score + 1e-9);
        EXPECT_LE(*r.score_found, *r.score_bound + 1e-9);
        EXPECT_NEAR(r.best.score, *r.score_found, 1e-9);
        expect_chosen_path_marked(r);
      }
    }
  }
  RecordProperty("stopped", stopped);
  RecordProperty("with_bound", with_bound);
  EXPECT_GE(stopped, 3);
  EXPECT_GE(with_bound, 3);
  EXPECT_GE(with_incumbent, 1);
}

// A store whose first hypothesis found is not the best: four shelves, the fourth seen empty; the
// assistant reports a on shelf1 and b on shelf2 (both unaccounted). Misplacing costs nothing
// more than placing, and a cannot be on shelf3 nor b on shelf2, so each may be on two shelves
// and a, searched first, takes shelf1 (both close a gap in the reported distribution): then b
// can close none. The best puts a on shelf2 and b on shelf1.
GeneratedProblem misleading_store(const Domain& templ) {
  GeneratedProblem g = testing::generated(templ, {4, 8, 1, 0, 1, 1});
  for (auto& f : g.domain.diagnosis.scoring)
    if (f.kind == ScoringFeature::Kind::kCount && f.weight < 0.0) f.weight = 0.0;
  for (auto& r : g.domain.diagnosis.rules)
    if (r.action.str() == "misplace(I)") r.unless.push_back(term("blocked(I,N)"));
  const std::string a = g.domain.items[3].id, b = g.domain.items[2].id;  // of shelf4, shelf3
  const auto& ctx = g.domain.diagnosis.contexts;
  g.state.report = {{a, ctx[0]}, {b, ctx[1]}};
  g.state.beliefs = g.state.report;
  g.state.observations = {Observation{ctx[3], {}}};
  g.state.robot_at = ctx[3];
  g.state.facts = {Term("blocked", {Term(a), Term(ctx[2])}),
                   Term("blocked", {Term(b), Term(ctx[1])})};
  return g;
}

// A budget stops the search at the same node every run: the answer is the incumbent (found,
// not exhausted, problem "budget") and the bound covers the better hypotheses in the subtrees
// left unexplored.
void expect_budget_answers(const GeneratedProblem& g, int& answered, int& worse, int& none) {
  const DiagnosisResult whole = diagnose(g.domain, g.state);
  ASSERT_TRUE(whole.found && whole.stats.exhausted);
  for (std::size_t budget = 1; budget <= whole.stats.expanded; budget += 1 + budget / 8) {
    DiagnosisOptions o;
    o.max_nodes = budget;
    const DiagnosisResult r = diagnose(g.domain, g.state, o);
    SCOPED_TRACE("budget " + std::to_string(budget));
    if (r.stats.exhausted) {  // it finished within the budget: the whole answer
      EXPECT_EQ(sequence(r.best), sequence(whole.best));
      continue;
    }
    EXPECT_EQ(r.problem, "budget");
    EXPECT_EQ(r.stopped, StopReason::kNone);
    ASSERT_TRUE(r.score_bound.has_value());
    EXPECT_GE(*r.score_bound, whole.best.score - 1e-9);
    EXPECT_EQ(r.found, r.score_found.has_value());
    if (!r.found) {
      ++none;
      continue;
    }
    ++answered;
    EXPECT_NEAR(r.best.score, *r.score_found, 1e-9);
    EXPECT_LE(*r.score_found, whole.best.score + 1e-9);
    EXPECT_EQ(r.best.placed.size() + r.best.lost.size(), r.unaccounted.size());
    expect_chosen_path_marked(r);
    if (*r.score_found < whole.best.score - 1e-9) {
      ++worse;  // a bound forgetting the unexplored subtrees would be the incumbent's, too low
      EXPECT_GT(*r.score_bound, *r.score_found + 1e-9);
    }
  }
}

TEST_F(DiagnosisExact, AtItsBudgetItAnswersWithTheIncumbentAndBoundsWhatItMissed) {
  const GeneratedProblem misleading = misleading_store(templ_);
  ASSERT_TRUE(same_as_full_tree(misleading.domain, misleading.state, "misleading"));
  int answered = 0, worse = 0, none = 0;
  expect_budget_answers(misleading, answered, worse, none);
  EXPECT_GE(worse, 1);  // the store does mislead the first descent
  const GeneratorSpec stores[] = {
      {8, 30, 8, 2, 3, 1}, {12, 48, 12, 3, 3, 3}, {16, 64, 16, 4, 4, 1}, {20, 100, 20, 5, 5, 2}};
  for (const auto& spec : stores) {
    SCOPED_TRACE("S=" + std::to_string(spec.shelves));
    expect_budget_answers(make(spec), answered, worse, none);
  }
  RecordProperty("answered", answered);
  RecordProperty("worse", worse);
  EXPECT_GE(answered, 10);
  EXPECT_GE(none, 1);
}

// answer_by (the cycle's share) stops a diagnosis only once it has a hypothesis: on the
// misleading store, past it from the start, both methods answer their first hypothesis, which
// is not the best, and say the deadline stopped them; with `stop` past as well they answer
// nothing.
TEST_F(DiagnosisExact, ItsShareStopsItOnlyOnceItHasAnAnswer) {
  const GeneratedProblem g = misleading_store(templ_);
  const DiagnosisResult whole = diagnose(g.domain, g.state);
  ASSERT_TRUE(whole.found && whole.stats.exhausted);
  const auto past = StopCondition::Clock::now() - std::chrono::hours(1);
  for (const auto method : {DiagnosisMethod::kExact, DiagnosisMethod::kFullTree}) {
    SCOPED_TRACE(method == DiagnosisMethod::kExact ? "exact" : "full tree");
    DiagnosisOptions o;
    o.method = method;
    o.answer_by = past;
    const DiagnosisResult first = diagnose(g.domain, g.state, o);
    ASSERT_TRUE(first.found);
    EXPECT_EQ(first.stopped, StopReason::kDeadline);
    EXPECT_FALSE(first.stats.exhausted);
    EXPECT_LT(first.best.score, whole.best.score - 1e-9);  // the first, not the best
    o.stop.deadline = past;
    const DiagnosisResult none = diagnose(g.domain, g.state, o);
    EXPECT_FALSE(none.found);
    EXPECT_EQ(none.problem, "deadline");
  }
}

TEST_F(DiagnosisExact, ThePapersTreeCutAtItsBudgetBoundsTheBest) {
  GeneratedProblem g = make({8, 30, 8, 3, 3, 1});
  const DiagnosisResult whole = diagnose(g.domain, g.state);
  ASSERT_TRUE(whole.found && whole.stats.exhausted);
  g.domain.diagnosis.max_tree_nodes = 5000;
  const DiagnosisResult cut = full_tree(g.domain, g.state);
  ASSERT_FALSE(cut.stats.exhausted);
  ASSERT_TRUE(cut.found);
  ASSERT_TRUE(cut.score_found && cut.score_bound);
  EXPECT_DOUBLE_EQ(*cut.score_found, cut.best.score);
  EXPECT_GE(*cut.score_bound, whole.best.score - 1e-9);
  EXPECT_LE(cut.best.score, whole.best.score + 1e-9);
}

TEST_F(DiagnosisExact, ThePapersTreeStoppedAnswersWithTheBestItSaw) {
  const GeneratedProblem g = make({8, 30, 8, 3, 3, 1});
  const DiagnosisResult whole = diagnose(g.domain, g.state);
  ASSERT_TRUE(whole.found && whole.stats.exhausted);
  int with_incumbent = 0;
  for (int us = 50; us <= 204'800; us *= 2) {
    DiagnosisOptions o;
    o.method = DiagnosisMethod::kFullTree;
    o.stop = StopCondition::within(std::chrono::microseconds(us));
    const DiagnosisResult r = diagnose(g.domain, g.state, o);
    if (r.stopped == StopReason::kNone) continue;
    SCOPED_TRACE(std::to_string(us) + " us");
    EXPECT_EQ(r.problem, "deadline");
    EXPECT_FALSE(r.stats.exhausted);
    if (!r.found) continue;
    ++with_incumbent;
    ASSERT_TRUE(r.score_found && r.score_bound);
    EXPECT_DOUBLE_EQ(*r.score_found, r.best.score);
    EXPECT_GE(*r.score_bound, whole.best.score - 1e-9);
    EXPECT_LE(r.best.score, whole.best.score + 1e-9);
    expect_chosen_path_marked(r);
  }
  EXPECT_GE(with_incumbent, 1);
}

TEST_F(DiagnosisExact, ANoNodeDisplayTreeIsJustTheChosenPath) {
  const GeneratedProblem g = make({4, 8, 2, 1, 2, 3});
  DiagnosisOptions o;
  o.display_nodes = 0;
  const DiagnosisResult dx = diagnose(g.domain, g.state, o);
  ASSERT_TRUE(dx.found);
  EXPECT_TRUE(dx.stats.exhausted);
  EXPECT_TRUE(dx.tree.truncated);
  EXPECT_EQ(dx.tree.nodes.size(), dx.best.actions.size());
  expect_chosen_path_marked(dx);
  const DiagnosisResult ref = full_tree(g.domain, g.state);
  ASSERT_TRUE(ref.stats.exhausted);
  EXPECT_EQ(sequence(dx.best), sequence(ref.best));
}

TEST_F(DiagnosisExact, TheExactSearchDoesNotGrowWithTheOrderings) {
  // The full tree of 4/10/3/1/2 has about 146,000 nodes; the exact search a small fraction.
  const GeneratedProblem g = make({4, 10, 3, 1, 2, 1});
  const DiagnosisResult dx = diagnose(g.domain, g.state);
  const DiagnosisResult ref = full_tree(g.domain, g.state);
  ASSERT_TRUE(ref.stats.exhausted);
  EXPECT_EQ(sequence(dx.best), sequence(ref.best));
  EXPECT_LT(dx.stats.expanded * 10, ref.stats.expanded);
}

}  // namespace
}  // namespace situate
