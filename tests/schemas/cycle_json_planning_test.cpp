// The cycle JSON carries what the planner proves (schemas/cycle_json.cpp): bound, lower bound,
// h at the start, the weighted searches, what stopped it, and every stage's peak nodes and
// bytes; the keys it had before stay as they were.
#include <gtest/gtest.h>

#include <chrono>

#include "inference/cycle.hpp"
#include "inference/generator.hpp"
#include "schemas/cycle_json.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

void expect_stage_keys(const nlohmann::json& s) {
  for (const char* k : {"nodes_expanded", "nodes_generated", "microseconds", "exhausted",
                        "memory_bytes", "peak_nodes"})
    EXPECT_TRUE(s.contains(k)) << k;
}

TEST(CycleJsonPlanning, PaperCycleCarriesTheBound) {
  const Domain domain = testing::shipped_domain("supermarket");
  const WorldState state = testing::shipped_state("supermarket", "paper-state.json", domain);
  const CycleResult c = run_cycle(domain, state);
  ASSERT_TRUE(c.planning.found);
  const nlohmann::json j = cycle_to_json(c);
  for (const char* stage : {"diagnosis", "decision", "planning"}) {
    SCOPED_TRACE(stage);
    expect_stage_keys(j["stats"][stage]);
  }
  const nlohmann::json& p = j["stats"]["planning"];
  EXPECT_EQ(p["nodes_expanded"], c.planning.stats.expanded);
  EXPECT_EQ(p["memory_bytes"], c.planning.stats.memory_bytes);
  EXPECT_EQ(p["peak_nodes"], c.planning.stats.peak_nodes);
  EXPECT_GT(p["peak_nodes"].get<std::size_t>(), 0u);
  EXPECT_EQ(p["algorithm"], "astar");
  EXPECT_EQ(p["bound"], 1.0);  // A* is exact
  EXPECT_GT(p["heuristic_at_start"].get<double>(), 0.0);
  EXPECT_LE(p["heuristic_at_start"].get<double>(), c.planning.plan.cost + 1e-6);
  EXPECT_TRUE(p["stopped_by"].is_null());
  // The keys from before are unchanged.
  EXPECT_DOUBLE_EQ(j["scores"]["plan"]["cost"].get<double>(),
                   std::round(c.planning.plan.cost * 1e6) / 1e6);
  EXPECT_TRUE(j["stats"].contains("total_microseconds"));
  EXPECT_EQ(j["detail"]["planning"]["algorithm"], "astar");
}

PlanProblem restock(int items) {
  GeneratorSpec spec{8, 8, 0, 0, 1, 1};
  spec.restock = items;
  return restock_problem(testing::generated(testing::shipped_domain("supermarket"), spec));
}

TEST(CycleJsonPlanning, AnytimeCutShortReportsItsProvenBound) {
  const PlanProblem p = restock(8);
  PlanningOptions o;
  o.algorithm = SearchAlgorithm::kAnytime;
  o.max_nodes = 400;  // each weighted search stops at 400 nodes: a plan with a bound above 1
  CycleResult c;
  c.planning = plan(p.domain, p.facts, p.robot_at, p.goals, o);
  ASSERT_TRUE(c.planning.found) << c.planning.problem;
  const nlohmann::json s = cycle_to_json(c)["stats"]["planning"];
  EXPECT_EQ(s["algorithm"], "anytime");
  EXPECT_DOUBLE_EQ(s["bound"].get<double>(), std::round(c.planning.bound * 1e6) / 1e6);
  EXPECT_GE(s["bound"].get<double>(), 1.0);
  EXPECT_GT(s["lower_bound"].get<double>(), 0.0);
  EXPECT_LE(s["lower_bound"].get<double>(), c.planning.plan.cost + 1e-6);
  EXPECT_EQ(s["weighted_searches"], c.planning.iterations);
  EXPECT_FALSE(s["exhausted"].get<bool>());
  EXPECT_LE(s["peak_nodes"].get<std::size_t>(), 400u);
  EXPECT_TRUE(s["stopped_by"].is_null());  // a node budget, not a deadline
}

TEST(CycleJsonPlanning, DeadlineIsReported) {
  const PlanProblem p = restock(4);
  PlanningOptions o;
  o.algorithm = SearchAlgorithm::kAnytime;
  o.stop = StopCondition{StopCondition::Clock::now() - std::chrono::hours(1), nullptr};
  CycleResult c;
  c.planning = plan(p.domain, p.facts, p.robot_at, p.goals, o);
  EXPECT_FALSE(c.planning.found);
  const nlohmann::json j = cycle_to_json(c);
  EXPECT_EQ(j["stats"]["planning"]["stopped_by"], "deadline");
  EXPECT_TRUE(j["stats"]["planning"]["bound"].is_null());  // no plan, no bound
  EXPECT_EQ(j["detail"]["planning"]["problem"], "deadline");
}

}  // namespace
}  // namespace situate
