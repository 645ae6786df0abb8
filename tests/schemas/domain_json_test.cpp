// Writing domains and states as files: parse(write(x)) gives x back, field by field, on the
// shipped domains and on generated stores; situate-generate writes files situate-infer reads.
#include "schemas/domain_json.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "inference/cycle.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

void expect_same_terms(const std::vector<Term>& a, const std::vector<Term>& b,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << what << " [" << i << "]";
}

void expect_same_value(const ValueSpec& a, const ValueSpec& b, const std::string& what) {
  EXPECT_EQ(a.constant, b.constant) << what;
  EXPECT_EQ(a.attribute, b.attribute) << what;
  EXPECT_EQ(a.of, b.of) << what;
  EXPECT_EQ(a.fallback, b.fallback) << what;
}

// Every field of the domain, compared exactly (doubles too: JSON numbers round-trip).
void expect_same_domain(const Domain& a, const Domain& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  ASSERT_EQ(a.locations.size(), b.locations.size());
  for (std::size_t i = 0; i < a.locations.size(); ++i) {
    EXPECT_EQ(a.locations[i].id, b.locations[i].id);
    EXPECT_EQ(a.locations[i].position, b.locations[i].position) << a.locations[i].id;
  }
  EXPECT_EQ(a.travel_costs, b.travel_costs);
  ASSERT_EQ(a.categories.size(), b.categories.size());
  for (std::size_t i = 0; i < a.categories.size(); ++i) {
    EXPECT_EQ(a.categories[i].id, b.categories[i].id);
    EXPECT_EQ(a.categories[i].location, b.categories[i].location);
  }
  ASSERT_EQ(a.items.size(), b.items.size());
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    EXPECT_EQ(a.items[i].id, b.items[i].id);
    EXPECT_EQ(a.items[i].category, b.items[i].category);
    EXPECT_EQ(a.items[i].attributes, b.items[i].attributes) << a.items[i].id;
  }
  EXPECT_EQ(a.robot.arms, b.robot.arms);
  EXPECT_EQ(a.robot.home, b.robot.home);
  expect_same_terms(a.facts, b.facts, "facts");
  ASSERT_EQ(a.phrases.size(), b.phrases.size());
  for (std::size_t i = 0; i < a.phrases.size(); ++i) {
    EXPECT_EQ(a.phrases[i].pattern, b.phrases[i].pattern);
    EXPECT_EQ(a.phrases[i].text, b.phrases[i].text) << a.phrases[i].pattern.str();
  }

  const DiagnosisSpec &da = a.diagnosis, &db = b.diagnosis;
  EXPECT_EQ(da.agent, db.agent);
  EXPECT_EQ(da.visit, db.visit);
  EXPECT_EQ(da.contexts, db.contexts);
  EXPECT_EQ(da.origin, db.origin);
  EXPECT_EQ(da.observes, db.observes);
  EXPECT_EQ(da.max_tree_nodes, db.max_tree_nodes);
  ASSERT_EQ(da.rules.size(), db.rules.size());
  for (std::size_t i = 0; i < da.rules.size(); ++i) {
    const std::string w = "diagnosis rule " + std::to_string(i);
    EXPECT_EQ(da.rules[i].action, db.rules[i].action) << w;
    expect_same_terms(da.rules[i].produces, db.rules[i].produces, w + " produces");
    expect_same_terms(da.rules[i].requires_, db.rules[i].requires_, w + " requires");
    expect_same_terms(da.rules[i].unless, db.rules[i].unless, w + " unless");
    expect_same_terms(da.rules[i].supported_by, db.rules[i].supported_by, w + " supported_by");
    EXPECT_EQ(da.rules[i].prior, db.rules[i].prior) << w;
  }
  ASSERT_EQ(da.scoring.size(), db.scoring.size());
  for (std::size_t i = 0; i < da.scoring.size(); ++i) {
    EXPECT_EQ(da.scoring[i].name, db.scoring[i].name);
    EXPECT_EQ(da.scoring[i].kind, db.scoring[i].kind);
    EXPECT_EQ(da.scoring[i].weight, db.scoring[i].weight);
    expect_same_terms(da.scoring[i].patterns, db.scoring[i].patterns, da.scoring[i].name);
  }

  EXPECT_EQ(a.decision.bonuses, b.decision.bonuses);
  EXPECT_EQ(a.decision.one_action_per_object, b.decision.one_action_per_object);
  EXPECT_EQ(a.decision.weighing, b.decision.weighing);
  EXPECT_EQ(a.decision.cost_weight, b.decision.cost_weight);
  ASSERT_EQ(a.decision.rules.size(), b.decision.rules.size());
  for (std::size_t i = 0; i < a.decision.rules.size(); ++i) {
    const auto &ra = a.decision.rules[i], &rb = b.decision.rules[i];
    EXPECT_EQ(ra.name, rb.name);
    expect_same_terms(ra.premises, rb.premises, ra.name + " if");
    expect_same_terms(ra.unless, rb.unless, ra.name + " unless");
    EXPECT_EQ(ra.goal, rb.goal);
    EXPECT_EQ(ra.bonus, rb.bonus);
  }

  const PlanningSpec &pa = a.planning, &pb = b.planning;
  EXPECT_EQ(pa.risk_weight, pb.risk_weight);
  EXPECT_EQ(pa.time_per_distance, pb.time_per_distance);
  EXPECT_EQ(pa.carry_fact, pb.carry_fact);
  EXPECT_EQ(pa.carry_weight, pb.carry_weight);
  EXPECT_EQ(pa.max_nodes, pb.max_nodes);
  ASSERT_EQ(pa.primitives.size(), pb.primitives.size());
  for (std::size_t i = 0; i < pa.primitives.size(); ++i) {
    const auto &x = pa.primitives[i], &y = pb.primitives[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.params, y.params) << x.name;
    EXPECT_EQ(x.label, y.label) << x.name;
    EXPECT_EQ(x.moves_robot_to, y.moves_robot_to) << x.name;
    EXPECT_EQ(x.at, y.at) << x.name;
    expect_same_terms(x.pre, y.pre, x.name + " pre");
    expect_same_terms(x.pre_not, y.pre_not, x.name + " pre_not");
    expect_same_terms(x.add, y.add, x.name + " add");
    expect_same_terms(x.del, y.del, x.name + " del");
    EXPECT_EQ(x.not_after, y.not_after) << x.name;
    EXPECT_EQ(x.immediately_after, y.immediately_after) << x.name;
    EXPECT_EQ(x.repeatable, y.repeatable) << x.name;
    expect_same_value(x.success, y.success, x.name + " success");
    expect_same_value(x.time, y.time, x.name + " time");
    expect_same_value(x.reward, y.reward, x.name + " reward");
  }
  ASSERT_EQ(pa.goal_actions.size(), pb.goal_actions.size());
  for (std::size_t i = 0; i < pa.goal_actions.size(); ++i) {
    const auto &x = pa.goal_actions[i], &y = pb.goal_actions[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.params, y.params);
    EXPECT_EQ(x.object, y.object);
    expect_same_terms(x.where, y.where, x.name + " where");
    expect_same_terms(x.steps, y.steps, x.name + " steps");
  }
}

void expect_same_state(const WorldState& a, const WorldState& b) {
  EXPECT_EQ(a.robot_at, b.robot_at);
  EXPECT_EQ(a.holding, b.holding);
  EXPECT_EQ(a.report, b.report);
  EXPECT_EQ(a.beliefs, b.beliefs);
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    EXPECT_EQ(a.observations[i].at, b.observations[i].at);
    expect_same_terms(a.observations[i].seen, b.observations[i].seen, "observation");
  }
  EXPECT_EQ(a.requests, b.requests);
  expect_same_terms(a.facts, b.facts, "state facts");
}

Domain round_trip(const Domain& d) {
  auto back = parse_domain(domain_to_json(d), "written domain");
  EXPECT_TRUE(back.ok()) << back.error().str();
  return back.ok() ? std::move(back).value() : Domain{};
}

TEST(InferenceFiles, ShippedDomainsRoundTrip) {
  for (const char* name : {"supermarket", "puddle"}) {
    SCOPED_TRACE(name);
    const Domain d = testing::shipped_domain(name);
    expect_same_domain(d, round_trip(d));
  }
}

TEST(InferenceFiles, ACostAwareDecisionRoundTrips) {
  Domain d = testing::shipped_domain("supermarket");
  d.decision.weighing = DecisionSpec::Weighing::kBonusLessCost;
  d.decision.cost_weight = 0.3;
  expect_same_domain(d, round_trip(d));
}

TEST(InferenceFiles, PaperStateRoundTrips) {
  const Domain d = testing::shipped_domain("supermarket");
  const WorldState s = testing::shipped_state("supermarket", "paper-state.json", d);
  auto back = parse_state(state_to_json(s), d, "written state");
  ASSERT_TRUE(back.ok()) << back.error().str();
  expect_same_state(s, *back);
}

TEST(InferenceFiles, GeneratedStoresRoundTripAndGiveTheSameCycle) {
  const Domain templ = testing::shipped_domain("supermarket");
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    GeneratorSpec spec{static_cast<int>(3 + seed % 6), static_cast<int>(8 + seed),
                       static_cast<int>(1 + seed % 3), static_cast<int>(seed % 2),
                       static_cast<int>(1 + seed % 3), seed};
    spec.restock = static_cast<int>(seed % 4);
    const GeneratedProblem g = testing::generated(templ, spec);
    const Domain d = round_trip(g.domain);
    expect_same_domain(g.domain, d);
    auto s = parse_state(state_to_json(g.state), d, "written state");
    ASSERT_TRUE(s.ok()) << s.error().str();
    expect_same_state(g.state, *s);
    // The files mean the same to the cycle as the problem in memory.
    const CycleResult a = run_cycle(g.domain, g.state), b = run_cycle(d, *s);
    ASSERT_EQ(a.ok(), b.ok());
    ASSERT_EQ(a.diagnosis.best.actions.size(), b.diagnosis.best.actions.size());
    for (std::size_t i = 0; i < a.diagnosis.best.actions.size(); ++i)
      EXPECT_EQ(a.diagnosis.best.actions[i].action, b.diagnosis.best.actions[i].action);
    EXPECT_EQ(a.decision.score, b.decision.score);
    EXPECT_EQ(a.planning.plan.cost, b.planning.plan.cost);
  }
}

TEST(InferenceFiles, ExplicitTravelCostsAreWrittenOncePerPair) {
  Domain d = testing::shipped_domain("supermarket");
  d.travel_costs[{"customer", "shelf1"}] = 2.5;
  d.travel_costs[{"shelf1", "customer"}] = 2.5;
  const auto j = domain_to_json(d);
  ASSERT_EQ(j.at("travel_costs").size(), 1U);
  expect_same_domain(d, round_trip(d));
}

TEST(InferenceFiles, WriteToAnUnwritablePathIsAnError) {
  auto w = write_json_file(nlohmann::json::object(), "/nonexistent-dir/x/domain.json");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().source, "/nonexistent-dir/x/domain.json");
}

// situate-generate writes files that situate-infer runs unchanged.
TEST(InferenceFilesCli, WritesFilesThatSituateInferRuns) {
  const std::string gen = testing::bin_path("situate-generate"),
                    infer = testing::bin_path("situate-infer");
  ASSERT_TRUE(std::filesystem::exists(gen) && std::filesystem::exists(infer))
      << "programs not built";
  const auto dir = std::filesystem::temp_directory_path() /
                   ("situate-generate-test-" + std::to_string(::getpid()));
  const std::string cmd =
      gen + " --shelves 8 --items 30 --misplaced 8 --requests 3 --restock 4 --seed 7 --out " +
      dir.string() + " --template " +
      testing::source_path("inference/domains/supermarket/domain.json") + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // The files equal the generator's problem in memory.
  const Domain templ = testing::shipped_domain("supermarket");
  GeneratorSpec spec{8, 30, 8, 0, 3, 7};
  spec.restock = 4;
  const GeneratedProblem g = testing::generated(templ, spec);
  auto d = load_domain_file((dir / "domain.json").string());
  ASSERT_TRUE(d.ok()) << d.error().str();
  expect_same_domain(g.domain, *d);
  auto s = load_state_file((dir / "state.json").string(), *d);
  ASSERT_TRUE(s.ok()) << s.error().str();
  expect_same_state(g.state, *s);
  const std::string run = infer + " --domain " + (dir / "domain.json").string() + " --state " +
                          (dir / "state.json").string() + " --json > " +
                          (dir / "out.json").string();
  EXPECT_EQ(std::system(run.c_str()), 0) << run;
  std::ifstream in(dir / "out.json");
  std::stringstream text;
  text << in.rdbuf();
  const auto out = nlohmann::json::parse(text.str(), nullptr, false);
  ASSERT_FALSE(out.is_discarded());
  EXPECT_FALSE(out.at("plan").empty());
  // Bad counts are refused with exit code 2, not a crash.
  const std::string bad =
      gen + " --shelves 1 --items 3 --misplaced 2 --requests 1 --seed 1 --out " + dir.string() +
      " --template " + testing::source_path("inference/domains/supermarket/domain.json") +
      " 2> /dev/null";
  const int rc = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace situate
