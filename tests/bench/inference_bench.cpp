// situate-bench-inference: each stage of the daily-life inference cycle and the whole cycle,
// on the paper's state and on generated larger supermarkets, with the baselines beside them
// in the same run. Counters: nodes expanded (and generated, hypotheses, memory) per iteration.
// Figures and the command are in BENCHMARKS.md. DoNotOptimize is given whole results, never a
// double: benchmark 1.7.1's "+m,r" constraint corrupts doubles under GCC -O2 (seen here).
#include <benchmark/benchmark.h>

#include <chrono>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "inference/cycle.hpp"
#include "inference/diagnosis/problem.hpp"
#include "inference/generator.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"

namespace situate {
namespace {

const Domain& paper_domain() {
  static const Domain d = [] {
    auto r = load_domain_file(std::string(SITUATE_SOURCE_DIR) +
                              "/inference/domains/supermarket/domain.json");
    if (!r) throw std::runtime_error(r.error().str());
    return std::move(r).value();
  }();
  return d;
}

const WorldState& paper_state() {
  static const WorldState s = [] {
    auto r = load_state_file(
        std::string(SITUATE_SOURCE_DIR) + "/inference/domains/supermarket/paper-state.json",
        paper_domain());
    if (!r) throw std::runtime_error(r.error().str());
    return std::move(r).value();
  }();
  return s;
}

void stage_counters(benchmark::State& st, const StageStats& s, const std::string& prefix = "") {
  st.counters[prefix + "expanded"] = static_cast<double>(s.expanded);
  st.counters[prefix + "generated"] = static_cast<double>(s.generated);
  if (prefix.empty()) {
    st.counters["mem_bytes"] = static_cast<double>(s.memory_bytes);
    st.counters["peak_nodes"] = static_cast<double>(s.peak_nodes);
  }
  if (!s.exhausted) st.SetLabel("stopped at its node budget or deadline: not exact");
}

// ---- the paper's state -----------------------------------------------------------------

void diagnosis_counters(benchmark::State& st, const DiagnosisResult& dx) {
  stage_counters(st, dx.stats);
  st.counters["hypotheses"] = static_cast<double>(dx.hypotheses);
  st.counters["unaccounted"] = static_cast<double>(dx.unaccounted.size());
  st.counters["tree_nodes"] = static_cast<double>(dx.tree.nodes.size());
  st.counters["score"] = dx.best.score;
}

DiagnosisOptions diagnosis_method(DiagnosisMethod m) {
  DiagnosisOptions o;
  o.method = m;
  return o;
}

void paper_diagnose(benchmark::State& st, DiagnosisMethod m) {
  DiagnosisResult dx;
  for (auto _ : st) {
    dx = diagnose(paper_domain(), paper_state(), diagnosis_method(m));
    benchmark::DoNotOptimize(dx);
  }
  diagnosis_counters(st, dx);
}

template <bool kExhaustive>
void paper_decide(benchmark::State& st) {
  const DiagnosisResult dx = diagnose(paper_domain(), paper_state());
  DecisionResult dm;
  for (auto _ : st) {
    dm = kExhaustive ? decide_exhaustive(paper_domain(), paper_state(), dx)
                     : decide(paper_domain(), paper_state(), dx);
    benchmark::DoNotOptimize(dm);
  }
  stage_counters(st, dm.stats);
  st.counters["candidates"] = static_cast<double>(dm.candidates.size());
}

void paper_plan(benchmark::State& st, SearchAlgorithm a) {
  const DiagnosisResult dx = diagnose(paper_domain(), paper_state());
  const DecisionResult dm = decide(paper_domain(), paper_state(), dx);
  const FactBase facts = decision_facts(paper_domain(), paper_state(), dx);
  PlanningOptions o;
  o.algorithm = a;
  PlanningResult r;
  for (auto _ : st) {
    r = plan(paper_domain(), facts, paper_state().robot_at, dm.chosen, o);
    benchmark::DoNotOptimize(r);
  }
  if (!r.found) st.SkipWithError(("no plan: " + r.problem).c_str());
  stage_counters(st, r.stats);
  st.counters["bag"] = static_cast<double>(r.bag.size());
  st.counters["cost"] = r.plan.cost;
}

void cycle_counters(benchmark::State& st, const CycleResult& c) {
  st.counters["dx_expanded"] = static_cast<double>(c.diagnosis.stats.expanded);
  st.counters["dm_expanded"] = static_cast<double>(c.decision.stats.expanded);
  st.counters["pl_expanded"] = static_cast<double>(c.planning.stats.expanded);
  st.counters["goals"] = static_cast<double>(c.decision.chosen.size());
  std::string label;
  if (!c.diagnosis.stats.exhausted) label += "diagnosis stopped at its budget; ";
  if (!c.planning.found) label += "no plan: " + c.planning.problem;
  if (!label.empty()) st.SetLabel(label);
}

void paper_cycle(benchmark::State& st, SearchAlgorithm a) {
  CycleOptions o;
  o.planning.algorithm = a;
  CycleResult c;
  for (auto _ : st) {
    c = run_cycle(paper_domain(), paper_state(), o);
    benchmark::DoNotOptimize(c);
  }
  cycle_counters(st, c);
}

// ---- generated supermarkets ----------------------------------------------------------------

using Spec = std::tuple<int, int, int, int, int>;  // S, N, K, U, R

std::string spec_name(const Spec& s) {
  const auto [S, N, K, U, R] = s;
  return "S:" + std::to_string(S) + "/N:" + std::to_string(N) + "/K:" + std::to_string(K) +
         "/U:" + std::to_string(U) + "/R:" + std::to_string(R);
}

const GeneratedProblem& generated(const Spec& s) {
  static std::map<Spec, GeneratedProblem> cache;
  auto it = cache.find(s);
  if (it == cache.end()) {
    const auto [S, N, K, U, R] = s;
    auto g = generate_supermarket(paper_domain(), {S, N, K, U, R, 1});
    if (!g) throw std::runtime_error(g.error().str());
    it = cache.emplace(s, std::move(g).value()).first;
  }
  return it->second;
}

const DiagnosisResult& generated_diagnosis(const Spec& s) {
  static std::map<Spec, DiagnosisResult> cache;
  auto it = cache.find(s);
  if (it == cache.end()) {
    DiagnosisOptions o;
    o.stop = StopCondition::within(std::chrono::seconds(10));  // large stores: no answer after 10 s
    it = cache.emplace(s, diagnose(generated(s).domain, generated(s).state, o)).first;
  }
  return it->second;
}

// The exact method (default) or the full tree (the reference, budget 200,000 nodes).
// display_nodes < 0: the default display tree (benchmark 1.7 passes every argument explicitly).
void generated_diagnose(benchmark::State& st, Spec s, DiagnosisMethod m, int display_nodes) {
  const GeneratedProblem& g = generated(s);
  DiagnosisOptions o = diagnosis_method(m);
  if (display_nodes >= 0) o.display_nodes = static_cast<std::size_t>(display_nodes);
  DiagnosisResult dx;
  for (auto _ : st) {
    dx = diagnose(g.domain, g.state, o);
    benchmark::DoNotOptimize(dx);
  }
  diagnosis_counters(st, dx);
}

template <bool kExhaustive>
void generated_decide(benchmark::State& st, Spec s) {
  const GeneratedProblem& g = generated(s);
  const DiagnosisResult& dx = generated_diagnosis(s);
  DecisionResult dm;
  for (auto _ : st) {
    dm = kExhaustive ? decide_exhaustive(g.domain, g.state, dx) : decide(g.domain, g.state, dx);
    benchmark::DoNotOptimize(dm);
  }
  stage_counters(st, dm.stats);
  st.counters["candidates"] = static_cast<double>(dm.candidates.size());
  st.counters["score"] = dm.score;
}

// The diagnosis's problem alone (explaining every fact seen and every unaccounted item at every
// unvisited context, and annotating the explanations for the scoring), built and freed: at 100
// shelves it is what a short deadline leaves the diagnosis no answer for.
void generated_diagnosis_problem(benchmark::State& st, Spec s) {
  const GeneratedProblem& g = generated(s);
  std::size_t explanations = 0;
  for (auto _ : st) {
    diagnosis::Problem p(g.domain, g.state);
    StopCheck stop{StopCondition{}};
    if (!p.build(stop)) throw std::runtime_error(p.error);
    explanations = 0;
    for (const auto& per_item : p.item_expl)
      for (const auto& per_ctx : per_item) explanations += per_ctx.size();
    for (const auto& per_ctx : p.fact_expl)
      for (const auto& per_fact : per_ctx) explanations += per_fact.size();
    benchmark::DoNotOptimize(p);
  }
  st.counters["explanations"] = static_cast<double>(explanations);
}

// Planning the 100-shelf store's decision (anytime) under a short deadline, as a cycle leaves
// the planner after a slow diagnosis: how late it ends (over_ms, the most over the iterations;
// negative: early) and whether it has a plan.
void generated_plan_deadline(benchmark::State& st, Spec s, int deadline_ms) {
  const GeneratedProblem& g = generated(s);
  const DiagnosisResult& dx = generated_diagnosis(s);
  const DecisionResult dm = decide(g.domain, g.state, dx);
  const FactBase facts = decision_facts(g.domain, g.state, dx);
  double over_ms = -std::numeric_limits<double>::infinity();
  PlanningResult r;
  for (auto _ : st) {
    PlanningOptions o;
    o.algorithm = SearchAlgorithm::kAnytime;
    const auto t0 = StopCondition::Clock::now();
    o.stop = StopCondition{t0 + std::chrono::milliseconds(deadline_ms), nullptr};
    r = plan(g.domain, facts, g.state.robot_at, dm.chosen, o);
    const auto took = StopCondition::Clock::now() - t0;
    over_ms = std::max(over_ms, std::chrono::duration<double, std::milli>(took).count() -
                                    static_cast<double>(deadline_ms));
    benchmark::DoNotOptimize(r);
  }
  st.counters["over_ms"] = over_ms;
  st.counters["found"] = r.found ? 1.0 : 0.0;
}

void generated_cycle(benchmark::State& st, Spec s) {
  const GeneratedProblem& g = generated(s);
  CycleResult c;
  for (auto _ : st) {
    c = run_cycle(g.domain, g.state);
    benchmark::DoNotOptimize(c);
  }
  cycle_counters(st, c);
}

// Planning alone on G goal actions in a generated store of 8 shelves and 30 items.
void generated_plan(benchmark::State& st, int goals, SearchAlgorithm a) {
  auto p = plan_problem(paper_domain(), {8, 30, goals, 1});
  if (!p) throw std::runtime_error(p.error().str());
  PlanningOptions o;
  o.algorithm = a;
  PlanningResult r;
  for (auto _ : st) {
    r = plan(p->domain, p->facts, p->robot_at, p->goals, o);
    benchmark::DoNotOptimize(r);
  }
  stage_counters(st, r.stats);
  st.counters["bag"] = static_cast<double>(r.bag.size());
  st.counters["cost"] = r.found ? r.plan.cost : -1.0;
}

void skipped(benchmark::State& st, const std::string& why) {
  for (auto _ : st) {
  }
  st.SkipWithError(why.c_str());
}

constexpr SearchAlgorithm kAll[] = {SearchAlgorithm::kAstar,        SearchAlgorithm::kBfs,
                                    SearchAlgorithm::kDfs,          SearchAlgorithm::kExhaustive,
                                    SearchAlgorithm::kPermutations, SearchAlgorithm::kAnytime};

// ---- inference at scale: every stage beside its baselines, each stopped at 10 s ---------------

constexpr auto kBaselineDeadline = std::chrono::seconds(10);

// S shelves, N = 4S items, K = S misplaced, no unreported, R = 3 requests (8/32/8/3 at S = 8).
Spec scale_spec(int shelves) {
  return {shelves, 4 * shelves, shelves, 0, 3};
}

void scale_diagnose(benchmark::State& st, int shelves, DiagnosisMethod m) {
  const GeneratedProblem& g = generated(scale_spec(shelves));
  DiagnosisOptions o = diagnosis_method(m);
  o.display_nodes = 0;
  DiagnosisResult dx;
  for (auto _ : st) {
    o.stop = StopCondition::within(kBaselineDeadline);
    dx = diagnose(g.domain, g.state, o);
    benchmark::DoNotOptimize(dx);
  }
  diagnosis_counters(st, dx);
  if (!dx.found) st.SetLabel("no answer: " + dx.problem);
}

template <bool kExhaustive>
void scale_decide(benchmark::State& st, int shelves) {
  const Spec s = scale_spec(shelves);
  const GeneratedProblem& g = generated(s);
  const DiagnosisResult& dx = generated_diagnosis(s);
  DecisionResult dm;
  for (auto _ : st) {
    DecisionOptions o;
    o.stop = StopCondition::within(kBaselineDeadline);
    dm = kExhaustive ? decide_exhaustive(g.domain, g.state, dx, o)
                     : decide(g.domain, g.state, dx, o);
    benchmark::DoNotOptimize(dm);
  }
  stage_counters(st, dm.stats);
  st.counters["candidates"] = static_cast<double>(dm.candidates.size());
  st.counters["score"] = dm.score;
}

// The power set under the 10 s deadline, on any store.
void scale_decide_spec(benchmark::State& st, Spec s) {
  const GeneratedProblem& g = generated(s);
  const DiagnosisResult& dx = generated_diagnosis(s);
  DecisionResult dm;
  for (auto _ : st) {
    DecisionOptions o;
    o.stop = StopCondition::within(kBaselineDeadline);
    dm = decide_exhaustive(g.domain, g.state, dx, o);
    benchmark::DoNotOptimize(dm);
  }
  stage_counters(st, dm.stats);
  st.counters["candidates"] = static_cast<double>(dm.candidates.size());
  st.counters["score"] = dm.score;
}

// Planning the cycle's own decision (its goal actions) with each algorithm.
void scale_plan(benchmark::State& st, int shelves, SearchAlgorithm a) {
  const Spec s = scale_spec(shelves);
  const GeneratedProblem& g = generated(s);
  const DiagnosisResult& dx = generated_diagnosis(s);
  const FactBase facts = decision_facts(g.domain, g.state, dx);
  const DecisionResult dm = decide(g.domain, facts, dx);
  PlanningResult r;
  for (auto _ : st) {
    PlanningOptions o;
    o.algorithm = a;
    o.stop = StopCondition::within(kBaselineDeadline);
    r = plan(g.domain, facts, g.state.robot_at, dm.chosen, o);
    benchmark::DoNotOptimize(r);
  }
  stage_counters(st, r.stats);
  st.counters["goals"] = static_cast<double>(dm.chosen.size());
  st.counters["bag"] = static_cast<double>(r.bag.size());
  st.counters["cost"] = r.found ? r.plan.cost : -1.0;
  if (!r.found) st.SetLabel("no plan: " + r.problem);
}

void scale_cycle(benchmark::State& st, int shelves) {
  const GeneratedProblem& g = generated(scale_spec(shelves));
  CycleResult c;
  for (auto _ : st) {
    CycleOptions o;
    o.stop = StopCondition::within(kBaselineDeadline);
    c = run_cycle(g.domain, g.state, o);
    benchmark::DoNotOptimize(c);
  }
  cycle_counters(st, c);
}

// ---- restocking: W items from the warehouse, two arms ---------------------------------------

const PlanProblem& restock(int items) {
  static std::map<int, PlanProblem> cache;
  auto it = cache.find(items);
  if (it == cache.end()) {
    GeneratorSpec spec{8, 8, 0, 0, 1, 1};
    spec.restock = items;
    auto g = generate_supermarket(paper_domain(), spec);
    if (!g) throw std::runtime_error(g.error().str());
    it = cache.emplace(items, restock_problem(*g)).first;
  }
  return it->second;
}

// deadline_ms 0: none (the algorithm runs to its end or its node budget).
void restock_plan(benchmark::State& st, int items, SearchAlgorithm a, int deadline_ms) {
  const PlanProblem& p = restock(items);
  PlanningResult r;
  for (auto _ : st) {
    PlanningOptions o;
    o.algorithm = a;
    o.stop = StopCondition::within(deadline_ms > 0 ? std::chrono::milliseconds(deadline_ms)
                                                   : std::chrono::milliseconds(kBaselineDeadline));
    r = plan(p.domain, p.facts, p.robot_at, p.goals, o);
    benchmark::DoNotOptimize(r);
  }
  stage_counters(st, r.stats);
  st.counters["bag"] = static_cast<double>(r.bag.size());
  st.counters["cost"] = r.found ? r.plan.cost : -1.0;
  if (a == SearchAlgorithm::kAnytime) {
    st.counters["lower_bound"] = r.lower_bound;
    st.counters["bound"] = r.found ? r.bound : -1.0;
    st.counters["iterations"] = r.iterations;
  }
  if (!r.found) st.SetLabel("no plan: " + r.problem);
}

void register_scale() {
  using benchmark::kMillisecond;
  using benchmark::RegisterBenchmark;
  for (const int shelves : {3, 4, 6, 8, 10, 12}) {
    const std::string size = "S:" + std::to_string(shelves);
    auto once = [&](benchmark::internal::Benchmark* b) {
      b->Unit(kMillisecond);
      if (shelves >= 6) b->Iterations(1);
    };
    once(RegisterBenchmark(("scale/diagnose/exact/" + size).c_str(), scale_diagnose, shelves,
                           DiagnosisMethod::kExact));
    once(RegisterBenchmark(("scale/diagnose/full_tree/" + size).c_str(), scale_diagnose, shelves,
                           DiagnosisMethod::kFullTree));
    once(RegisterBenchmark(("scale/decide/separable/" + size).c_str(), scale_decide<false>,
                           shelves));
    once(
        RegisterBenchmark(("scale/decide/power_set/" + size).c_str(), scale_decide<true>, shelves));
    for (const auto a : kAll)
      once(RegisterBenchmark(("scale/plan/" + to_string(a) + "/" + size).c_str(), scale_plan,
                             shelves, a));
    once(RegisterBenchmark(("scale/cycle/" + size).c_str(), scale_cycle, shelves));
  }
  // Decision with many candidates: 12 shelves, 48 items, 12 misplaced, R requests.
  for (const int requests : {2, 6, 10, 14, 18, 22}) {
    const Spec spec{12, 48, 12, 0, requests};
    const std::string size = "R:" + std::to_string(requests);
    RegisterBenchmark(("scale_decide/separable/" + size).c_str(), generated_decide<false>, spec)
        ->Unit(benchmark::kMicrosecond);
    RegisterBenchmark(("scale_decide/power_set/" + size).c_str(), scale_decide_spec, spec)
        ->Unit(kMillisecond)
        ->Iterations(1);
  }
  for (const int items : {2, 4, 6, 8, 10, 12, 14, 16}) {
    const std::string size = "W:" + std::to_string(items);
    RegisterBenchmark(("restock/astar/" + size).c_str(), restock_plan, items,
                      SearchAlgorithm::kAstar, 0)
        ->Unit(kMillisecond)
        ->Iterations(1);
    RegisterBenchmark(("restock/anytime_100ms/" + size).c_str(), restock_plan, items,
                      SearchAlgorithm::kAnytime, 100)
        ->Unit(kMillisecond);
  }
}

void register_all() {
  using benchmark::kMicrosecond;
  using benchmark::kMillisecond;
  using benchmark::RegisterBenchmark;

  RegisterBenchmark("paper/diagnose", paper_diagnose, DiagnosisMethod::kExact)->Unit(kMicrosecond);
  RegisterBenchmark("paper/diagnose_full_tree", paper_diagnose, DiagnosisMethod::kFullTree)
      ->Unit(kMicrosecond);
  RegisterBenchmark("paper/decide", paper_decide<false>)->Unit(kMicrosecond);
  RegisterBenchmark("paper/decide_exhaustive", paper_decide<true>)->Unit(kMicrosecond);
  for (const auto a : kAll)
    RegisterBenchmark(("paper/plan/" + to_string(a)).c_str(), paper_plan, a)->Unit(kMicrosecond);
  RegisterBenchmark("paper/cycle/astar", paper_cycle, SearchAlgorithm::kAstar)->Unit(kMicrosecond);
  RegisterBenchmark("paper/cycle/exhaustive", paper_cycle, SearchAlgorithm::kExhaustive)
      ->Unit(kMicrosecond);

  // Diagnosis and decision as the store grows. The exact diagnosis beside the paper's whole
  // tree, which from S=6 stops at its 200000-node budget (label says so) after about 1-2 s.
  const Spec sizes[] = {{3, 6, 2, 1, 1},  {3, 9, 3, 1, 2},  {4, 8, 2, 1, 2},  {4, 10, 3, 1, 2},
                        {6, 12, 3, 1, 2}, {6, 18, 4, 2, 3}, {8, 16, 4, 2, 3}, {8, 30, 8, 3, 3}};
  const Spec diagnosis_only[] = {{3, 30, 8, 3, 3}, {4, 30, 8, 3, 3}, {6, 30, 8, 3, 3}};
  for (const auto& s : sizes)
    RegisterBenchmark(("generated/diagnose/" + spec_name(s)).c_str(), generated_diagnose, s,
                      DiagnosisMethod::kExact, -1)
        ->Unit(kMicrosecond);
  for (const auto& s : diagnosis_only)
    RegisterBenchmark(("generated/diagnose/" + spec_name(s)).c_str(), generated_diagnose, s,
                      DiagnosisMethod::kExact, -1)
        ->Unit(kMicrosecond);
  // The diagnosis's problem on the stores of the family (S/N/K/R of cycle_family.sh).
  for (const Spec& s :
       {Spec{20, 100, 20, 0, 5}, Spec{50, 250, 50, 0, 10}, Spec{100, 1000, 100, 0, 20}})
    RegisterBenchmark(("generated/diagnosis_problem/" + spec_name(s)).c_str(),
                      generated_diagnosis_problem, s)
        ->Unit(kMillisecond);
  for (const int ms : {2, 5, 10, 15, 20, 50})
    RegisterBenchmark(("generated/plan_deadline/S:100/ms:" + std::to_string(ms)).c_str(),
                      generated_plan_deadline, Spec{100, 1000, 100, 0, 20}, ms)
        ->Unit(kMillisecond)
        ->Iterations(5);
  // The exact search alone: no display tree beyond the chosen path.
  for (const auto& s : sizes)
    RegisterBenchmark(("generated/diagnose_no_display/" + spec_name(s)).c_str(), generated_diagnose,
                      s, DiagnosisMethod::kExact, 0)
        ->Unit(kMicrosecond);
  for (const auto& s : sizes) {
    auto* b = RegisterBenchmark(("generated/diagnose_full_tree/" + spec_name(s)).c_str(),
                                generated_diagnose, s, DiagnosisMethod::kFullTree, -1)
                  ->Unit(std::get<0>(s) >= 4 ? kMillisecond : kMicrosecond);
    if (std::get<0>(s) >= 6) b->Iterations(1);
  }
  for (const auto& s : sizes) {
    RegisterBenchmark(("generated/decide/" + spec_name(s)).c_str(), generated_decide<false>, s)
        ->Unit(kMicrosecond);
    RegisterBenchmark(("generated/decide_exhaustive/" + spec_name(s)).c_str(),
                      generated_decide<true>, s)
        ->Unit(kMicrosecond);
  }
  // The whole cycle (A*): the large stores run once, their planning stops at the 2M-node budget.
  for (const auto& s : sizes) {
    auto* b = RegisterBenchmark(("generated/cycle/" + spec_name(s)).c_str(), generated_cycle, s)
                  ->Unit(kMillisecond);
    if (std::get<0>(s) >= 6) b->Iterations(1);
  }

  // Planning alone, G goal actions in an 8-shelf, 30-item store. Baselines that need more than
  // about 10 s per iteration (or stop at the node budget) are registered as skipped, by name.
  for (int goals = 1; goals <= 6; ++goals)
    for (const auto a : kAll) {
      const std::string name =
          "generated/plan/S:8/N:30/G:" + std::to_string(goals) + "/" + to_string(a);
      const bool perm_too_big =
          a == SearchAlgorithm::kPermutations && goals >= 3;  // bag >= 13: 13! orderings
      const bool tree_too_big = (a == SearchAlgorithm::kBfs || a == SearchAlgorithm::kDfs ||
                                 a == SearchAlgorithm::kExhaustive) &&
                                goals >= 6;
      if (perm_too_big || tree_too_big)
        RegisterBenchmark(
            (name + "/skipped").c_str(), skipped,
            std::string(perm_too_big ? "skipped: n! orderings, > 10 s per iteration"
                                     : "skipped: the tree exceeds the 2M-node budget"))
            ->Iterations(1);
      else
        RegisterBenchmark(name.c_str(), generated_plan, goals, a)->Unit(kMicrosecond);
    }
}

}  // namespace
}  // namespace situate

int main(int argc, char** argv) {
  situate::register_all();
  situate::register_scale();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
