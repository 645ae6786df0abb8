#include "schemas/cycle_json.hpp"

#include <cmath>
#include <set>

namespace situate {

namespace {
nlohmann::json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * 1e6) / 1e6;  // stable output: micro precision
}
}  // namespace

nlohmann::json stats_to_json(const StageStats& s) {
  return {{"nodes_expanded", s.expanded},           {"nodes_generated", s.generated},
          {"microseconds", number(s.microseconds)}, {"exhausted", s.exhausted},
          {"memory_bytes", s.memory_bytes},         {"peak_nodes", s.peak_nodes}};
}

nlohmann::json planning_stats_to_json(const PlanningResult& p) {
  nlohmann::json j = stats_to_json(p.stats);
  j["algorithm"] = to_string(p.algorithm);
  j["bound"] = p.found ? number(p.bound) : nlohmann::json(nullptr);
  j["lower_bound"] = number(p.lower_bound);
  j["heuristic_at_start"] = number(p.start_heuristic);
  j["weighted_searches"] = p.iterations;
  j["repaired_windows"] = p.repaired_windows;
  j["out_of_memory"] = p.out_of_memory;
  j["stopped_by"] = p.stopped_by == StopReason::kNone ? nlohmann::json(nullptr)
                                                      : nlohmann::json(to_string(p.stopped_by));
  return j;
}

nlohmann::json tree_to_json(const InferenceTree& tree, std::size_t limit) {
  // Keep the first `limit` nodes and the chosen path; re-number densely, parents first.
  std::set<std::int32_t> keep(tree.chosen.begin(), tree.chosen.end());
  for (std::size_t i = 0; i < tree.nodes.size() && keep.size() < limit + tree.chosen.size(); ++i)
    keep.insert(static_cast<std::int32_t>(i));
  // Parents of kept nodes must be kept too.
  for (auto it = keep.rbegin(); it != keep.rend(); ++it)
    for (auto p = tree.nodes[static_cast<std::size_t>(*it)].parent; p >= 0;
         p = tree.nodes[static_cast<std::size_t>(p)].parent)
      if (!keep.insert(p).second) break;
  std::map<std::int32_t, std::size_t> index;
  for (auto id : keep) index.emplace(id, index.size());
  const std::set<std::int32_t> chosen(tree.chosen.begin(), tree.chosen.end());
  nlohmann::json nodes = nlohmann::json::array();
  for (auto id : keep) {
    const TreeNode& n = tree.nodes[static_cast<std::size_t>(id)];
    nlohmann::json j = {
        {"id", index.at(id)},
        {"parent", n.parent >= 0 ? nlohmann::json(index.at(n.parent)) : nlohmann::json(nullptr)},
        {"label", n.label},
        {"score", number(n.score)},
        {"complete", n.complete},
        {"chosen", chosen.count(id) > 0}};
    if (!n.note.empty()) j["note"] = n.note;
    if (!n.values.empty()) {
      nlohmann::json v = nlohmann::json::object();
      for (const auto& [k, x] : n.values) v[k] = number(x);
      j["values"] = v;
    }
    nodes.push_back(std::move(j));
  }
  nlohmann::json path = nlohmann::json::array();
  for (auto id : tree.chosen) path.push_back(index.at(id));
  return {{"nodes", nodes},
          {"chosen_path", path},
          {"total_nodes", tree.nodes.size()},
          {"shown_nodes", keep.size()},
          {"truncated", tree.truncated || keep.size() < tree.nodes.size()}};
}

nlohmann::json cycle_to_json(const CycleResult& c, std::size_t tree_limit) {
  nlohmann::json j;
  const auto& dx = c.diagnosis;
  j["diagnosis"] = nlohmann::json::array();
  for (const auto& a : dx.best.actions) j["diagnosis"].push_back(a.action.str());
  j["decision"] = nlohmann::json::array();
  for (const auto& g : c.decision.chosen) j["decision"].push_back(g.action.str());
  j["plan"] = nlohmann::json::array();
  for (const auto& s : c.planning.plan.steps) j["plan"].push_back(s.label);
  j["ok"] = c.ok();

  nlohmann::json features = nlohmann::json::object();
  for (std::size_t i = 0; i < dx.feature_names.size() && i < dx.best.features.size(); ++i)
    features[dx.feature_names[i]] = number(dx.best.features[i]);
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& g : c.decision.candidates) {
    nlohmann::json jg = {{"action", g.action.str()},
                         {"object", g.object},
                         {"bonus", number(g.bonus)},
                         {"rule", g.rule}};
    if (g.expected_cost) {  // the cost-aware decision (a goal action with no plan: null)
      jg["expected_cost"] = number(*g.expected_cost);
      jg["value"] = number(g.worth());
    }
    candidates.push_back(std::move(jg));
  }
  j["scores"] = {{"diagnosis",
                  {{"score", number(dx.best.score)},
                   {"route", number(dx.best.route)},
                   {"features", features},
                   {"hypotheses", dx.hypotheses}}},
                 {"decision", {{"score", number(c.decision.score)}, {"candidates", candidates}}},
                 {"plan",
                  {{"cost", number(c.planning.plan.cost)},
                   {"probability", number(c.planning.plan.probability)},
                   {"time", number(c.planning.plan.time)},
                   {"reward", number(c.planning.plan.reward)}}}};
  if (dx.score_bound) {  // stopped: the best score found so far and what none can exceed
    j["scores"]["diagnosis"]["score_bound"] = number(*dx.score_bound);
    if (dx.score_found) j["scores"]["diagnosis"]["score_found"] = number(*dx.score_found);
  }

  j["emotions"] = nlohmann::json::array();
  for (const auto& e : c.emotions)
    j["emotions"].push_back({{"emotion", to_string(e.emotion)},
                             {"intensity", number(e.intensity)},
                             {"reason", e.reason}});

  j["stats"] = {{"diagnosis", stats_to_json(dx.stats)},
                {"decision", stats_to_json(c.decision.stats)},
                {"planning", planning_stats_to_json(c.planning)},
                {"total_microseconds", number(c.microseconds())}};

  nlohmann::json placed = nlohmann::json::object();
  for (const auto& [item, ctx] : dx.best.placed) placed[item] = ctx;
  nlohmann::json diagnosis_detail = {
      {"found", dx.found},           {"unaccounted", dx.unaccounted},
      {"candidates", dx.candidates}, {"placed", placed},
      {"lost", dx.best.lost},        {"tree", tree_to_json(dx.tree, tree_limit)}};
  if (!dx.problem.empty()) diagnosis_detail["problem"] = dx.problem;
  nlohmann::json plan_detail = {{"found", c.planning.found},
                                {"algorithm", to_string(c.planning.algorithm)},
                                {"bag", c.planning.bag},
                                {"tree", tree_to_json(c.planning.tree, tree_limit)}};
  if (!c.planning.problem.empty()) plan_detail["problem"] = c.planning.problem;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : c.planning.plan.steps)
    steps.push_back({{"action", s.label},
                     {"term", s.action.str()},
                     {"success", number(s.success)},
                     {"time", number(s.time)},
                     {"reward", number(s.reward)}});
  plan_detail["steps"] = steps;
  j["detail"] = {
      {"diagnosis", diagnosis_detail},
      {"decision",
       {{"objects", c.decision.objects}, {"tree", tree_to_json(c.decision.tree, tree_limit)}}},
      {"planning", plan_detail}};
  return j;
}

}  // namespace situate
