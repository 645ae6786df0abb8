// The seeded supermarket generator: the same seed gives the same problem, the counts are the
// spec's, and the daily-life inference cycle runs on what it makes.
#include "inference/generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "inference/cycle.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

class Generator : public ::testing::Test {
 protected:
  Domain templ_ = testing::shipped_domain("supermarket");

  GeneratedProblem make(const GeneratorSpec& spec) const {
    return testing::generated(templ_, spec);
  }
};

std::vector<std::string> seen_at(const WorldState& s) {
  std::vector<std::string> out;
  for (const auto& t : s.observations.back().seen) out.push_back(t.str());
  return out;
}

std::string where(const std::vector<Placement>& v, const std::string& item) {
  for (const auto& p : v)
    if (p.item == item) return p.location;
  return {};
}

TEST_F(Generator, SameSeedSameProblem) {
  const GeneratorSpec spec{6, 20, 4, 2, 3, 42};
  const GeneratedProblem a = make(spec), b = make(spec);
  ASSERT_EQ(a.domain.items.size(), b.domain.items.size());
  for (std::size_t i = 0; i < a.domain.items.size(); ++i) {
    EXPECT_EQ(a.domain.items[i].id, b.domain.items[i].id);
    EXPECT_EQ(a.domain.items[i].category, b.domain.items[i].category);
    EXPECT_EQ(a.domain.items[i].attributes, b.domain.items[i].attributes);
  }
  EXPECT_EQ(a.state.report, b.state.report);
  EXPECT_EQ(a.truth, b.truth);
  EXPECT_EQ(a.state.requests, b.state.requests);
  EXPECT_EQ(a.state.robot_at, b.state.robot_at);
  EXPECT_EQ(seen_at(a.state), seen_at(b.state));
}

TEST_F(Generator, SeedsDiffer) {
  const GeneratorSpec base{6, 20, 4, 2, 3, 1};
  std::set<std::string> truths;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    GeneratorSpec s = base;
    s.seed = seed;
    std::string key;
    for (const auto& p : make(s).truth) key += p.item + "@" + p.location + " ";
    truths.insert(key);
  }
  EXPECT_GT(truths.size(), 5u);
}

// The shape the spec asks for, over many seeds and sizes.
TEST_F(Generator, CountsMatchTheSpec) {
  for (int S : {2, 3, 4, 6, 8})
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const int N = 3 * S, K = std::min(S, 4), U = 1 + static_cast<int>(seed % 2),
                R = 1 + static_cast<int>(seed % 3);
      SCOPED_TRACE("S=" + std::to_string(S) + " seed=" + std::to_string(seed));
      const GeneratedProblem g = make({S, N, K, U, R, seed});
      const Domain& d = g.domain;
      EXPECT_EQ(d.locations.size(),
                static_cast<std::size_t>(S + 2));  // shelves, customer, warehouse
      EXPECT_NE(d.location("customer"), nullptr);
      EXPECT_NE(d.location("warehouse"), nullptr);
      EXPECT_EQ(d.categories.size(), static_cast<std::size_t>(S));
      EXPECT_EQ(d.items.size(), static_cast<std::size_t>(N));
      EXPECT_EQ(d.diagnosis.contexts.size(), static_cast<std::size_t>(S));
      EXPECT_EQ(d.diagnosis.origin.value_or(""), "warehouse");
      for (const auto& it : d.items) {
        ASSERT_TRUE(it.attributes.count("grasp_success"));
        EXPECT_GT(it.attributes.at("grasp_success"), 0.0);
        EXPECT_LT(it.attributes.at("grasp_success"), 1.0);
      }
      // Every shelf holds one category; positions are distinct.
      std::set<std::string> homes;
      for (const auto& c : d.categories) homes.insert(c.location);
      EXPECT_EQ(homes.size(), static_cast<std::size_t>(S));
      std::set<std::pair<double, double>> positions;
      for (const auto& l : d.locations) positions.insert({l.position.x(), l.position.y()});
      EXPECT_EQ(positions.size(), d.locations.size());

      EXPECT_EQ(g.state.report.size(), static_cast<std::size_t>(N - U));
      EXPECT_EQ(g.truth.size(), static_cast<std::size_t>(N));
      int misplaced = 0;
      for (const auto& p : g.state.report) {
        EXPECT_EQ(p.location, d.home_of(p.item));  // the assistant reports items at their shelves
        if (where(g.truth, p.item) != p.location) ++misplaced;
      }
      EXPECT_EQ(misplaced, K);
      std::set<std::string> requests(g.state.requests.begin(), g.state.requests.end());
      EXPECT_EQ(requests.size(), static_cast<std::size_t>(R));
      for (const auto& r : g.state.requests) EXPECT_FALSE(where(g.state.report, r).empty()) << r;

      // The moment of failure: at the first request's reported shelf, it is not there.
      const std::string& first = g.state.requests.front();
      EXPECT_EQ(g.state.robot_at, d.home_of(first));
      ASSERT_EQ(g.state.observations.size(), 1u);
      EXPECT_EQ(g.state.observations.back().at.value_or(""), g.state.robot_at);
      std::vector<std::string> truly_there;
      for (const auto& p : g.truth)
        if (p.location == g.state.robot_at) truly_there.push_back(p.item);
      std::vector<std::string> seen = seen_at(g.state);
      std::sort(seen.begin(), seen.end());
      std::sort(truly_there.begin(), truly_there.end());
      EXPECT_EQ(seen, truly_there);
      EXPECT_EQ(std::count(seen.begin(), seen.end(), first), 0);
    }
}

TEST_F(Generator, ThreeShelvesLieOnThePapersLine) {
  const GeneratedProblem g = make({3, 5, 2, 1, 1, 7});
  for (const char* id : {"customer", "shelf1", "shelf2", "shelf3", "warehouse"}) {
    ASSERT_NE(g.domain.location(id), nullptr) << id;
    EXPECT_EQ(g.domain.location(id)->position, templ_.location(id)->position) << id;
  }
}

TEST_F(Generator, BadSpecsAreErrorsNotCrashes) {
  EXPECT_FALSE(generate_supermarket(templ_, {0, 5, 0, 0, 1, 1}));
  EXPECT_FALSE(generate_supermarket(templ_, {3, 0, 0, 0, 1, 1}));
  EXPECT_FALSE(generate_supermarket(templ_, {3, 5, 4, 2, 1, 1}));  // K + U > N
  EXPECT_FALSE(generate_supermarket(templ_, {3, 5, 0, 2, 4, 1}));  // R > N - U
  EXPECT_FALSE(generate_supermarket(templ_, {1, 5, 1, 0, 1, 1}));  // misplaced with one shelf
  EXPECT_FALSE(generate_supermarket(templ_, {3, 5, 1, 0, 0, 1}));  // no request
  EXPECT_FALSE(plan_problem(templ_, {3, 2, 3, 1}));                // more goals than items
  const auto e = generate_supermarket(templ_, {3, 5, 4, 2, 1, 1});
  EXPECT_NE(e.error().message.find("generator"), std::string::npos);
}

TEST_F(Generator, WithoutMisplacementsTheRobotSeesTheRequest) {
  const GeneratedProblem g = make({4, 8, 0, 0, 2, 3});
  const auto seen = seen_at(g.state);
  EXPECT_EQ(std::count(seen.begin(), seen.end(), g.state.requests.front()), 1);
}

// The whole cycle on small generated stores: a diagnosis, a decision and a plan.
TEST_F(Generator, TheCycleRunsOnSmallGeneratedStores) {
  int cycles = 0;
  for (int S : {2, 3})
    for (int K : {1, 2})
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const GeneratedProblem g = make({S, 5, K, 1, 1 + static_cast<int>(seed % 2), seed});
        SCOPED_TRACE("S=" + std::to_string(S) + " K=" + std::to_string(K) +
                     " seed=" + std::to_string(seed));
        const CycleResult c = run_cycle(g.domain, g.state);
        ASSERT_TRUE(c.diagnosis.found) << c.diagnosis.problem;
        EXPECT_TRUE(c.diagnosis.stats.exhausted);
        // The first request was not where it was reported: the diagnosis must account for it.
        const auto& un = c.diagnosis.unaccounted;
        EXPECT_NE(std::find(un.begin(), un.end(), g.state.requests.front()), un.end());
        ASSERT_FALSE(c.decision.chosen.empty());
        ASSERT_TRUE(c.planning.found) << c.planning.problem;
        EXPECT_TRUE(c.ok());
        EXPECT_GT(c.planning.plan.steps.size(), 0u);
        ++cycles;
      }
  EXPECT_EQ(cycles, 40);
}

TEST_F(Generator, PlanProblemsHaveTheirGoals) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    auto p = plan_problem(templ_, {3, 5, 3, seed});
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_EQ(p->goals.size(), 3u);
    std::set<std::string> objects;
    for (const auto& g : p->goals) objects.insert(g.object);
    EXPECT_EQ(objects.size(), 3u);
    EXPECT_NE(p->domain.location(p->robot_at), nullptr);
    const PlanningResult r = plan(p->domain, p->facts, p->robot_at, p->goals);
    EXPECT_TRUE(r.found) << r.problem;
  }
}

}  // namespace
}  // namespace situate
