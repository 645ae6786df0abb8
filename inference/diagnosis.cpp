#include "inference/diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

#include "inference/diagnosis/branch_and_bound.hpp"
#include "inference/diagnosis/explanation.hpp"
#include "inference/diagnosis/full_tree.hpp"
#include "inference/diagnosis/problem.hpp"
#include "inference/diagnosis/ranking.hpp"

namespace situate {

namespace {

// Stopped from outside: not exact, and why (the caller sets found when it has an answer).
bool stopped(const StopCheck& stop, DiagnosisResult& out) {
  if (stop.reason() == StopReason::kNone) return false;
  out.found = false;
  out.problem = to_string(stop.reason());
  out.stopped = stop.reason();
  out.stats.exhausted = false;
  return true;
}

void run(const Domain& domain, const WorldState& state, const DiagnosisOptions& options,
         DiagnosisResult& out) {
  StopCheck stop(options.stop);
  if (options.answer_by) stop.stop_once_answered(*options.answer_by);
  if (stop.stopped_now()) return (void)stopped(stop, out);
  diagnosis::Problem p(domain, state);
  if (!p.build(stop)) {
    if (!stopped(stop, out)) out.problem = p.error;
    return;
  }
  out.unaccounted = p.unaccounted;
  out.candidates = p.candidates;
  diagnosis::FullTree tree(domain, p, out.tree);
  diagnosis::BranchAndBound exact(domain, p);
  const bool exact_applies = exact.prepare(stop);
  if (stopped(stop, out)) return;
  if (options.method == DiagnosisMethod::kFullTree || !exact_applies) {
    const bool done = tree.search(domain.diagnosis.max_tree_nodes, stop);
    out.stats = tree.stats();
    out.hypotheses = tree.hypotheses();
    out.best = tree.best();
    if (!done) stopped(stop, out);
    out.found = tree.found();
    // Cut at its budget or stopped: the best it saw, and (with contexts) the exact method's bound
    // before any choice, which no hypothesis's score exceeds.
    if (!out.stats.exhausted && out.found && exact_applies) {
      out.score_found = out.best.score;
      out.score_bound = std::max(out.best.score, exact.root_bound());
    }
    return;
  }
  const bool done = exact.run(stop, options.max_nodes);
  out.stats = exact.stats();
  if (!done) {
    out.score_found = exact.score_found();
    out.score_bound = exact.score_bound();
    if (!stopped(stop, out)) {  // the budget
      out.problem = "budget";
      out.stats.exhausted = false;
    }
    if (!out.score_found) return;
    // The best hypothesis found is the answer, not proven the best: only its path is shown.
    out.hypotheses = exact.assignments();
    std::vector<int> placed;
    const diagnosis::Path path = exact.chosen_path(placed);
    out.best = diagnosis::hypothesis_of(domain, p, path, placed, true);
    out.found = true;
    tree.graft(path, out.best);
    out.tree.truncated = true;
    out.stats.memory_bytes = exact.memory_bytes();
    return;
  }
  tree.display(options.display_nodes);
  out.hypotheses = exact.assignments() + tree.hypotheses();
  std::vector<int> placed;
  const diagnosis::Path path = exact.chosen_path(placed);
  out.best = diagnosis::hypothesis_of(domain, p, path, placed, true);
  out.found = true;
  tree.graft(path, out.best);
  out.stats.memory_bytes = exact.memory_bytes();
}

}  // namespace

DiagnosisResult diagnose(const Domain& domain, const WorldState& state,
                         const DiagnosisOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  DiagnosisResult out;
  for (const auto& feature : domain.diagnosis.scoring) out.feature_names.push_back(feature.name);
  run(domain, state, options, out);
  out.stats.memory_bytes += out.tree.nodes.capacity() * sizeof(TreeNode);
  // The tree is what the search stores (the exact method's own state is one path of choices).
  out.stats.peak_nodes = std::max(out.stats.peak_nodes, out.tree.nodes.size());
  out.stats.microseconds =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::map<std::string, std::string> hypothesized_world(const Domain& domain, const WorldState& state,
                                                      const DiagnosisResult& diagnosis) {
  std::map<std::string, std::string> world;
  const bool from_report = &believed(state) == &state.report;
  for (const auto& p : believed(state)) world[p.item] = p.location;
  if (from_report && domain.diagnosis.observes) {
    for (const auto& obs : state.observations)
      if (obs.at)
        for (const auto& t : obs.seen) world[t.str()] = *obs.at;
  }
  for (const auto& i : diagnosis.unaccounted) world.erase(i);
  for (const auto& [item, ctx] : diagnosis.best.placed) world[item] = ctx;
  for (const auto& [arm, item] : state.holding) world.erase(item);
  for (const auto& item : state.handed_over) world.erase(item);
  return world;
}

std::vector<Term> hypothesized_facts(const Domain& domain, const DiagnosisResult& diagnosis,
                                     const std::map<std::string, std::string>& world) {
  const DiagnosisSpec& spec = domain.diagnosis;
  const diagnosis::SeenFact seen(spec);
  std::vector<Term> out;
  auto add = [&](Term f) {
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(std::move(f));
  };
  for (const auto& a : diagnosis.best.actions)
    for (const auto& f : a.produces) {
      const std::optional<Term> item = seen.thing(f);
      if (!item) {
        add(f);
        continue;
      }
      if (auto it = world.find(item->str()); it != world.end()) add(seen.at(*item, it->second));
    }
  return out;
}

}  // namespace situate
