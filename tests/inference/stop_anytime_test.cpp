// Cancellation and deadlines (every search stops with "cancelled" / "deadline"), and the
// anytime planner: its bound holds against the whole tree, and with time enough it ends
// optimal. No timed assertions: a deadline already past and a flag already set stop a search
// deterministically at its first poll (for the planner, its grounding's); a generous deadline
// must change nothing. A stop that must reach a planner's own search comes while plan() runs
// (a cancel from another thread, a deadline), later and later until it lands past grounding.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "inference/cycle.hpp"
#include "inference/diagnosis/problem.hpp"
#include "inference/generator.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using std::chrono::hours;

StopCondition past_deadline() {
  return StopCondition{StopCondition::Clock::now() - hours(1), nullptr};
}

class InferenceStop : public ::testing::Test {
 protected:
  Domain templ_ = testing::shipped_domain("supermarket");
  GeneratedProblem store_ = testing::generated(templ_, {8, 30, 8, 0, 3, 1});
};

TEST_F(InferenceStop, ConditionSaysWhy) {
  std::atomic<bool> cancel{false};
  StopCondition none;
  EXPECT_FALSE(none.active());
  EXPECT_EQ(none.reason(), StopReason::kNone);
  const StopCondition far = StopCondition::within(hours(1), &cancel);
  EXPECT_EQ(far.reason(), StopReason::kNone);
  cancel = true;
  EXPECT_EQ(far.reason(), StopReason::kCancelled);
  EXPECT_EQ(past_deadline().reason(), StopReason::kDeadline);
  // A check polls on its first call and every `every` calls after, and stays stopped.
  std::atomic<bool> later{false};
  StopCheck check(StopCondition{std::nullopt, &later}, 4);
  EXPECT_FALSE(check.stopped());  // call 0 polls: not set
  later = true;
  EXPECT_FALSE(check.stopped());  // calls 1..3 do not poll
  EXPECT_FALSE(check.stopped());
  EXPECT_FALSE(check.stopped());
  EXPECT_TRUE(check.stopped());  // call 4 polls
  later = false;
  EXPECT_TRUE(check.stopped());
  EXPECT_EQ(check.reason(), StopReason::kCancelled);
}

// A stage that needs time to end (freeing what it holds) reserves it: the deadline stops it that
// much early. A cancel flag is not moved by a reserve.
TEST_F(InferenceStop, AReserveStopsAheadOfTheDeadline) {
  const StopCondition in_an_hour = StopCondition::within(hours(1));
  EXPECT_EQ(in_an_hour.reason(), StopReason::kNone);
  EXPECT_EQ(in_an_hour.reason(hours(2)), StopReason::kDeadline);
  StopCheck check(in_an_hour, 1);
  EXPECT_FALSE(check.stopped());
  check.reserve(std::chrono::minutes(59));
  EXPECT_FALSE(check.stopped());
  check.reserve(std::chrono::minutes(61));
  EXPECT_TRUE(check.stopped());
  EXPECT_EQ(check.reason(), StopReason::kDeadline);
  StopCheck without_deadline(StopCondition{}, 1);
  without_deadline.reserve(hours(2));
  EXPECT_FALSE(without_deadline.stopped_now());
}

TEST_F(InferenceStop, AStageSharesWhatIsLeftOfTheDeadline) {
  std::atomic<bool> cancel{false};
  const auto now = StopCondition::Clock::now();
  const StopCondition whole{now + std::chrono::seconds(10), &cancel};
  const StopCondition half = whole.share(0.5, now);
  ASSERT_TRUE(half.deadline.has_value());
  EXPECT_EQ(*half.deadline - now, std::chrono::seconds(5));
  EXPECT_EQ(half.cancel, &cancel);
  EXPECT_EQ(*whole.share(1.0, now).deadline, *whole.deadline);
  EXPECT_EQ(*whole.share(0.0, now).deadline, now);
  // Without a deadline there is nothing to share; past it, it stays past.
  const StopCondition flag{std::nullopt, &cancel};
  EXPECT_FALSE(flag.share(0.5, now).deadline.has_value());
  EXPECT_EQ(flag.share(0.5, now).cancel, &cancel);
  const StopCondition past = past_deadline();
  EXPECT_EQ(*past.share(0.5, now).deadline, *past.deadline);
}

TEST_F(InferenceStop, DiagnosisStopsWithTheReason) {
  std::atomic<bool> cancel{true};
  for (const auto method : {DiagnosisMethod::kExact, DiagnosisMethod::kFullTree}) {
    DiagnosisOptions o;
    o.method = method;
    o.stop = StopCondition{std::nullopt, &cancel};
    const DiagnosisResult c = diagnose(store_.domain, store_.state, o);
    EXPECT_FALSE(c.found);
    EXPECT_EQ(c.problem, "cancelled");
    EXPECT_FALSE(c.stats.exhausted);
    o.stop = past_deadline();
    const DiagnosisResult d = diagnose(store_.domain, store_.state, o);
    EXPECT_FALSE(d.found);
    EXPECT_EQ(d.problem, "deadline");
  }
  DiagnosisOptions generous;
  generous.stop = StopCondition::within(hours(1));
  const DiagnosisResult a = diagnose(store_.domain, store_.state),
                        b = diagnose(store_.domain, store_.state, generous);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(a.best.score, b.best.score);
  EXPECT_EQ(a.best.actions.size(), b.best.actions.size());
}

// The time the diagnosis reserves to free its problem follows what its build cost, not only the
// count of explanations (0.6 us each, measured on one machine): here every explanation costs a
// scan of 500 facts (a requirement pad(P) that nothing else binds), hundreds of times what the
// count allows for, and the reserve is a quarter of the build's time, whatever the machine.
TEST_F(InferenceStop, TheDiagnosisReservesAShareOfWhatItsBuildTook) {
  GeneratedProblem g = testing::generated(templ_, {6, 24, 4, 0, 2, 1});
  for (int k = 0; k < 500; ++k)
    g.domain.facts.emplace_back("pad", std::vector<Term>{Term("p" + std::to_string(k))});
  for (auto& r : g.domain.diagnosis.rules) r.requires_.push_back(*parse_term("pad(P)"));
  diagnosis::Problem p(g.domain, g.state);
  StopCheck stop(StopCondition::within(hours(1)));
  const auto t0 = StopCondition::Clock::now();
  ASSERT_TRUE(p.build(stop)) << p.error;
  const auto took = StopCondition::Clock::now() - t0;
  std::size_t explanations = 0;
  for (const auto& per_item : p.item_expl)
    for (const auto& per_ctx : per_item) explanations += per_ctx.size();
  for (const auto& per_ctx : p.fact_expl)
    for (const auto& per_fact : per_ctx) explanations += per_fact.size();
  ASSERT_GT(explanations, 20u);
  const auto per_count = std::chrono::nanoseconds(600) * explanations;
  EXPECT_GT(stop.reserve(), 10 * per_count);
  EXPECT_LE(stop.reserve(), took / 4);
}

// A stop already set when plan() starts ends it in grounding, which polls on its first row:
// nothing is searched (the tests below reach the searches).
TEST_F(InferenceStop, EveryPlannerStopsWithTheReason) {
  auto p = plan_problem(templ_, {4, 8, 4, 11});
  ASSERT_TRUE(p) << p.error().str();
  std::atomic<bool> cancel{true};
  for (const auto a :
       {SearchAlgorithm::kAstar, SearchAlgorithm::kBfs, SearchAlgorithm::kDfs,
        SearchAlgorithm::kExhaustive, SearchAlgorithm::kPermutations, SearchAlgorithm::kAnytime}) {
    SCOPED_TRACE(to_string(a));
    PlanningOptions o;
    o.algorithm = a;
    o.stop = StopCondition{std::nullopt, &cancel};
    const PlanningResult c = plan(p->domain, p->facts, p->robot_at, p->goals, o);
    EXPECT_FALSE(c.found);
    EXPECT_EQ(c.problem, "cancelled");
    EXPECT_EQ(c.stats.expanded + c.stats.generated, 0U);
    o.stop = past_deadline();
    const PlanningResult d = plan(p->domain, p->facts, p->robot_at, p->goals, o);
    EXPECT_FALSE(d.found);
    EXPECT_EQ(d.problem, "deadline");
    EXPECT_EQ(d.stats.expanded + d.stats.generated, 0U);
  }
  PlanningOptions generous;
  generous.stop = StopCondition::within(hours(1));
  const PlanningResult a = plan(p->domain, p->facts, p->robot_at, p->goals);
  const PlanningResult b = plan(p->domain, p->facts, p->robot_at, p->goals, generous);
  ASSERT_TRUE(b.found) << b.problem;
  EXPECT_EQ(a.plan.cost, b.plan.cost);
  EXPECT_EQ(b.bound, 1.0);
}

// What a stop that comes while plan() runs met: plan()'s answer, and its time.
struct LateStop {
  PlanningResult result;
  std::chrono::microseconds took{0};
};

// plan() stopped `after` from its start: by a cancel flag another thread sets then (unless plan()
// has returned), or by a deadline then.
LateStop plan_stopped_after(const PlanProblem& p, PlanningOptions o, StopReason how,
                            std::chrono::microseconds after) {
  std::atomic<bool> cancel{false};
  std::mutex m;
  std::condition_variable returned;
  bool done = false;
  std::thread canceller;
  const auto t0 = StopCondition::Clock::now();
  if (how == StopReason::kCancelled) {
    o.stop = StopCondition{std::nullopt, &cancel};
    canceller = std::thread([&] {
      std::unique_lock lock(m);
      if (!returned.wait_for(lock, after, [&] { return done; })) cancel = true;
    });
  } else {
    o.stop = StopCondition{t0 + after, nullptr};
  }
  LateStop out;
  out.result = plan(p.domain, p.facts, p.robot_at, p.goals, o);
  out.took =
      std::chrono::duration_cast<std::chrono::microseconds>(StopCondition::Clock::now() - t0);
  if (canceller.joinable()) {
    {
      const std::lock_guard lock(m);
      done = true;
    }
    returned.notify_one();
    canceller.join();
  }
  return out;
}

// A small planning problem whose bag has `entries` entries (the first seed that gives it).
PlanProblem with_bag_of(const Domain& templ, std::size_t entries) {
  PlanningOptions o;
  o.stop = past_deadline();  // the bag is made before grounding polls
  for (std::uint64_t seed = 1; seed < 200; ++seed) {
    auto p = plan_problem(templ, {4, 8, 2, seed});
    if (p && plan(p->domain, p->facts, p->robot_at, p->goals, o).bag.size() == entries) return *p;
  }
  throw std::runtime_error("no seed gives a bag of " + std::to_string(entries));
}

// Each algorithm plan() offers, stopped inside its own search by a cancel and by a deadline. The
// stop comes 1 ms after plan() starts, then 2, 4, ... while it still comes in grounding (the
// result says where: grounding expands nothing, and a search counts its first node expanded
// before it polls at its first child). Once past grounding the search must stop for it: no plan
// (anytime: its plan so far if it has one, and the stop's reason when that plan's bound is not
// 1), the stop's reason. Unstopped, each search runs for seconds here: the 10! orderings of a bag
// of 10; the 400,000 nodes of the budget for the planning tree, BFS and DFS on 8 goals in a
// 60-shelf store; A* and anytime to their optimal plan there (37,000 and 100,000 nodes). One
// that ignored its stop answers with its plan or its budget, not the stop.
TEST(PlanningStop, EveryAlgorithmStopsInsideItsSearch) {
  const Domain templ = testing::shipped_domain("supermarket");
  const PlanProblem ten = with_bag_of(templ, 10);
  auto large = plan_problem(templ, {60, 120, 8, 7});
  ASSERT_TRUE(large) << large.error().str();
  const std::pair<SearchAlgorithm, const PlanProblem*> cases[] = {
      {SearchAlgorithm::kPermutations, &ten}, {SearchAlgorithm::kExhaustive, &*large},
      {SearchAlgorithm::kBfs, &*large},       {SearchAlgorithm::kDfs, &*large},
      {SearchAlgorithm::kAstar, &*large},     {SearchAlgorithm::kAnytime, &*large}};
  int covered = 0;
  for (const auto& [algorithm, problem] : cases) {
    for (const StopReason how : {StopReason::kCancelled, StopReason::kDeadline}) {
      SCOPED_TRACE(to_string(algorithm) + " stopped by " + to_string(how));
      PlanningOptions o;
      o.algorithm = algorithm;
      o.max_nodes = 400000;
      bool in_search = false;
      for (std::chrono::microseconds after{1000}; !in_search && after <= std::chrono::seconds(4);
           after *= 2) {
        const LateStop s = plan_stopped_after(*problem, o, how, after);
        const PlanningResult& r = s.result;
        if (r.stopped_by != how) {
          ADD_FAILURE() << "not stopped (" << r.problem << ") after " << s.took.count()
                        << " us, the stop at " << after.count() << " us; " << r.stats.expanded
                        << " expanded";
          break;
        }
        in_search = r.stats.expanded > 0;
        if (!in_search) continue;  // it came in grounding: later
        EXPECT_FALSE(r.stats.exhausted);
        if (algorithm == SearchAlgorithm::kAnytime && r.found) {
          EXPECT_GE(r.bound, 1.0);
          if (r.bound > 1.0) {
            EXPECT_EQ(r.problem, to_string(how));
          }
        } else {
          EXPECT_FALSE(r.found);
          EXPECT_EQ(r.problem, to_string(how));
          EXPECT_EQ(r.bound, std::numeric_limits<double>::infinity());
        }
      }
      EXPECT_TRUE(in_search) << "every stop came in grounding";
      covered += in_search ? 1 : 0;
    }
  }
  EXPECT_EQ(covered, 12);
}

// Anytime's searches after its first: a cancel set the moment its weighted search finds a plan
// reaches the repair and the search at weight 1, which must not run on (deterministic: the flag is
// set on the planning thread). It keeps the weighted plan, with the weighted search's bound.
TEST(PlanningStop, AnytimeStopsBetweenItsSearches) {
  const Domain templ = testing::shipped_domain("supermarket");
  auto p = plan_problem(templ, {40, 80, 6, 7});  // weight 5's plan 178, A*'s bound at it 125
  ASSERT_TRUE(p) << p.error().str();
  std::atomic<bool> cancel{false};
  int plans = 0;
  PlanningOptions o;
  o.algorithm = SearchAlgorithm::kAnytime;
  o.anytime_probe_nodes = 0;  // the weighted search first
  o.stop = StopCondition{std::nullopt, &cancel};
  o.progress = [&](double, double, double) {
    ++plans;
    cancel = true;
  };
  const PlanningResult r = plan(p->domain, p->facts, p->robot_at, p->goals, o);
  ASSERT_TRUE(r.found) << r.problem;
  EXPECT_EQ(plans, 1);
  EXPECT_EQ(r.stopped_by, StopReason::kCancelled);
  EXPECT_EQ(r.problem, "cancelled");
  EXPECT_GT(r.bound, 1.0);
  EXPECT_LE(r.bound, 5.0);
  EXPECT_EQ(r.repaired_windows, 0);
  // Without the cancel the same planner goes on to a plan proven optimal.
  o.stop = StopCondition{};
  o.progress = nullptr;
  const PlanningResult whole = plan(p->domain, p->facts, p->robot_at, p->goals, o);
  ASSERT_TRUE(whole.found) << whole.problem;
  EXPECT_EQ(whole.stopped_by, StopReason::kNone);
  EXPECT_LT(whole.bound, r.bound);
  EXPECT_GT(whole.stats.expanded, r.stats.expanded);
}

TEST_F(InferenceStop, PowerSetBaselineStops) {
  const DiagnosisResult dx = diagnose(store_.domain, store_.state);
  ASSERT_TRUE(dx.found);
  DecisionOptions o;
  o.stop = past_deadline();
  EXPECT_FALSE(decide_exhaustive(store_.domain, store_.state, dx, o).stats.exhausted);
  EXPECT_TRUE(decide_exhaustive(store_.domain, store_.state, dx).stats.exhausted);
}

TEST_F(InferenceStop, CycleStopsAndSaysWhy) {
  std::atomic<bool> cancel{true};
  CycleOptions o;
  o.stop = StopCondition{std::nullopt, &cancel};
  const CycleResult c = run_cycle(store_.domain, store_.state, o);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.stopped, StopReason::kCancelled);
  ASSERT_FALSE(c.emotions.empty());
  EXPECT_EQ(c.emotions.back().emotion, Emotion::kFear);
  // A stage's own condition reaches it through the cycle: a planning deadline stops planning
  // only, after diagnosis and decision ran.
  CycleOptions p;
  p.planning.stop = past_deadline();
  const CycleResult d = run_cycle(store_.domain, store_.state, p);
  EXPECT_TRUE(d.diagnosis.found);
  EXPECT_FALSE(d.planning.found);
  EXPECT_EQ(d.planning.problem, "deadline");
  EXPECT_EQ(d.stopped, StopReason::kDeadline);
  // The diagnosis answers by its share of the cycle's deadline: with none, it answers its first
  // hypothesis (stopped, not proven the best), and the cycle plans for it in the hour it has.
  CycleOptions none_for_diagnosis;
  none_for_diagnosis.stop = StopCondition::within(hours(1));
  none_for_diagnosis.diagnosis_share = 0.0;
  const CycleResult g = run_cycle(store_.domain, store_.state, none_for_diagnosis);
  EXPECT_TRUE(g.diagnosis.found);
  EXPECT_EQ(g.diagnosis.stopped, StopReason::kDeadline);
  EXPECT_FALSE(g.diagnosis.stats.exhausted);
  EXPECT_EQ(g.stopped, StopReason::kNone);
  EXPECT_TRUE(g.ok());
  // With time enough the cycle is the unbounded one.
  CycleOptions generous;
  generous.stop = StopCondition::within(hours(1), &cancel);
  cancel = false;
  const CycleResult e = run_cycle(store_.domain, store_.state, generous),
                    f = run_cycle(store_.domain, store_.state);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e.stopped, StopReason::kNone);
  EXPECT_EQ(e.planning.plan.cost, f.planning.plan.cost);
}

// Anytime: on seeded small problems, cost <= bound x optimal at every stage of tightening (cut
// short by a node budget), and with no limit it ends at the optimal cost with bound 1.
TEST(PlanningAnytime, BoundHoldsAndEndsOptimal) {
  const Domain templ = testing::shipped_domain("supermarket");
  int compared = 0, cut_short = 0;
  for (int goals = 1; goals <= 3; ++goals)
    for (int shelves = 2; shelves <= 3; ++shelves)
      for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const std::uint64_t s = seed * 977 + static_cast<std::uint64_t>(goals * 10 + shelves);
        auto p = plan_problem(templ, {shelves, 5, goals, s});
        ASSERT_TRUE(p) << p.error().str();
        SCOPED_TRACE("goals=" + std::to_string(goals) + " shelves=" + std::to_string(shelves) +
                     " seed=" + std::to_string(s));
        PlanningOptions exhaustive;
        exhaustive.algorithm = SearchAlgorithm::kExhaustive;
        const PlanningResult oracle = plan(p->domain, p->facts, p->robot_at, p->goals, exhaustive);
        ASSERT_TRUE(oracle.stats.exhausted);
        PlanningOptions o;
        o.algorithm = SearchAlgorithm::kAnytime;
        const PlanningResult full = plan(p->domain, p->facts, p->robot_at, p->goals, o);
        ASSERT_EQ(full.found, oracle.found);
        if (!oracle.found) continue;
        EXPECT_NEAR(full.plan.cost, oracle.plan.cost, 1e-6);
        EXPECT_EQ(full.bound, 1.0);
        EXPECT_TRUE(full.problem.empty()) << full.problem;
        // Cut short by node budgets: whatever it returns keeps its bound.
        for (const std::size_t budget : {std::size_t{20}, std::size_t{60}, std::size_t{200}}) {
          o.max_nodes = budget;
          const PlanningResult r = plan(p->domain, p->facts, p->robot_at, p->goals, o);
          if (!r.found) continue;
          EXPECT_LE(r.plan.cost, r.bound * oracle.plan.cost + 1e-6) << "budget " << budget;
          EXPECT_GE(r.plan.cost, oracle.plan.cost - 1e-6);
          if (r.bound > 1.0) ++cut_short;
        }
        ++compared;
      }
  EXPECT_GE(compared, 30);
  EXPECT_GT(cut_short, 0);  // some runs really stopped between weights
}

// A single heavily weighted search keeps the proven bound w, too.
TEST(PlanningAnytime, OneWeightKeepsItsBound) {
  const Domain templ = testing::shipped_domain("supermarket");
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    auto p = plan_problem(templ, {3, 5, 1 + static_cast<int>(seed % 3), seed * 31});
    ASSERT_TRUE(p) << p.error().str();
    PlanningOptions exhaustive;
    exhaustive.algorithm = SearchAlgorithm::kExhaustive;
    const PlanningResult oracle = plan(p->domain, p->facts, p->robot_at, p->goals, exhaustive);
    if (!oracle.found) continue;
    PlanningOptions o;
    o.algorithm = SearchAlgorithm::kAnytime;
    o.anytime_weights = {4.0};
    o.anytime_probe_nodes = 0;  // the weighted search itself, not A* first
    const PlanningResult r = plan(p->domain, p->facts, p->robot_at, p->goals, o);
    ASSERT_TRUE(r.found) << r.problem;
    EXPECT_LE(r.bound, 4.0);
    EXPECT_LE(r.plan.cost, r.bound * oracle.plan.cost + 1e-6) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 20);
}

TEST(PlanningAnytime, NameParses) {
  EXPECT_EQ(parse_algorithm("anytime"), SearchAlgorithm::kAnytime);
  EXPECT_EQ(to_string(SearchAlgorithm::kAnytime), "anytime");
}

// Memory: every search reports the nodes it stored, and max_nodes bounds them.
TEST(PlanningMemory, SearchesReportAndBoundTheirNodes) {
  const Domain templ = testing::shipped_domain("supermarket");
  auto p = plan_problem(templ, {4, 8, 4, 5});
  ASSERT_TRUE(p) << p.error().str();
  for (const auto a : {SearchAlgorithm::kAstar, SearchAlgorithm::kBfs, SearchAlgorithm::kAnytime}) {
    SCOPED_TRACE(to_string(a));
    PlanningOptions o;
    o.algorithm = a;
    const PlanningResult r = plan(p->domain, p->facts, p->robot_at, p->goals, o);
    EXPECT_GT(r.stats.peak_nodes, 0U);
    EXPECT_GT(r.stats.memory_bytes, r.stats.peak_nodes * 8);
    o.max_nodes = 50;
    const PlanningResult b = plan(p->domain, p->facts, p->robot_at, p->goals, o);
    EXPECT_LE(b.stats.peak_nodes, 50U);
  }
}

}  // namespace
}  // namespace situate
