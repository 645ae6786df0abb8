#include "offline/infer_output.hpp"

#include <cstdio>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

namespace situate {

namespace {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::vector<std::vector<std::int32_t>> children_of(const InferenceTree& t) {
  std::vector<std::vector<std::int32_t>> ch(t.nodes.size() + 1);  // last slot: the root
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    const auto p = t.nodes[i].parent;
    ch[p >= 0 ? static_cast<std::size_t>(p) : t.nodes.size()].push_back(
        static_cast<std::int32_t>(i));
  }
  return ch;
}

void draw_tree(std::ostringstream& o, const InferenceTree& t, std::size_t max_lines) {
  const auto ch = children_of(t);
  const std::set<std::int32_t> chosen(t.chosen.begin(), t.chosen.end());
  std::size_t lines = 0, hidden = 0;
  std::function<void(std::int32_t, int)> walk = [&](std::int32_t id, int depth) {
    const TreeNode& n = t.nodes[static_cast<std::size_t>(id)];
    const bool on = chosen.count(id) > 0;
    // Past the budget only the chosen path is drawn.
    if (lines >= max_lines && !on) {
      ++hidden;
      return;
    }
    ++lines;
    o << "    " << std::string(static_cast<std::size_t>(depth) * 2, ' ') << (on ? "* " : "- ")
      << n.label;
    if (!n.note.empty()) o << "  [" << n.note << "]";
    if (n.complete) o << "  (" << fmt(n.score) << ")";
    o << '\n';
    for (auto c : ch[static_cast<std::size_t>(id)]) walk(c, depth + 1);
  };
  for (auto c : ch.back()) walk(c, 0);
  if (hidden) o << "    ... " << hidden << " more subtrees not drawn\n";
}

std::string stats_line(const StageStats& s, std::size_t tree_nodes) {
  std::string out = "tree " + std::to_string(tree_nodes) + " nodes, " + std::to_string(s.expanded) +
                    " expanded, " + fmt(s.microseconds) + " us";
  if (!s.exhausted) out += ", STOPPED AT BUDGET";
  return out;
}

}  // namespace

std::string render_text(const CycleResult& c, const std::string& title, std::size_t tree_lines) {
  std::ostringstream o;
  o << "Daily-life inference cycle: " << title << "\n\n";
  const auto& dx = c.diagnosis;
  o << "1. Diagnosis (" << stats_line(dx.stats, dx.tree.nodes.size()) << ", " << dx.hypotheses
    << " hypotheses)\n";
  if (!dx.unaccounted.empty()) o << "  unaccounted for: " << join(dx.unaccounted) << '\n';
  if (!dx.candidates.empty()) o << "  S = {" << join(dx.candidates) << "}\n";
  draw_tree(o, dx.tree, tree_lines);
  if (dx.found) {
    std::vector<std::string> acts;
    for (const auto& a : dx.best.actions) acts.push_back(a.action.str());
    o << "  diagnosis, in time order: " << join(acts) << '\n';
    o << "  score " << fmt(dx.best.score) << " =";
    for (std::size_t i = 0; i < dx.feature_names.size() && i < dx.best.features.size(); ++i)
      o << (i ? " +" : "") << " " << dx.feature_names[i] << " " << fmt(dx.best.features[i]);
    o << " (weighted); route " << fmt(dx.best.route) << '\n';
    if (!dx.best.lost.empty()) o << "  hypothesized lost: " << join(dx.best.lost) << '\n';
  } else {
    o << "  no diagnosis" << (dx.problem.empty() ? "" : ": " + dx.problem) << '\n';
  }

  o << "\n2. Decision making (" << stats_line(c.decision.stats, c.decision.tree.nodes.size())
    << ")\n";
  std::vector<std::string> cands;
  for (const auto& g : c.decision.candidates) cands.push_back(g.action.str() + " +" + fmt(g.bonus));
  o << "  candidate goal actions: " << (cands.empty() ? "none" : join(cands)) << '\n';
  draw_tree(o, c.decision.tree, tree_lines);
  std::vector<std::string> chosen;
  for (const auto& g : c.decision.chosen) chosen.push_back(g.action.str());
  o << "  decision: " << (chosen.empty() ? "nothing" : join(chosen)) << " (score "
    << fmt(c.decision.score) << ")\n";

  const auto& pl = c.planning;
  o << "\n3. Planning, " << to_string(pl.algorithm) << " ("
    << stats_line(pl.stats, pl.tree.nodes.size()) << ")\n";
  o << "  bag B = {" << join(pl.bag) << "}\n";
  draw_tree(o, pl.tree, tree_lines);
  if (pl.found) {
    std::vector<std::string> steps;
    for (const auto& s : pl.plan.steps) steps.push_back(s.label);
    o << "  plan: " << join(steps) << '\n';
    o << "  probability of success " << fmt(pl.plan.probability) << ", time " << fmt(pl.plan.time)
      << ", reward " << fmt(pl.plan.reward) << ", cost " << fmt(pl.plan.cost) << '\n';
  } else {
    o << "  no plan: " << pl.problem << '\n';
  }

  o << "\nEmotions:\n";
  for (const auto& e : c.emotions)
    o << "  " << to_string(e.emotion) << " (" << fmt(e.intensity) << "): " << e.reason << '\n';
  o << "\nTotal " << fmt(c.microseconds()) << " us\n";
  return o.str();
}

std::string render_dot(const CycleResult& c, std::size_t limit) {
  std::ostringstream o;
  o << "digraph cycle {\n  rankdir=TB;\n  node [shape=box, fontname=\"Helvetica\", fontsize=10];\n";
  auto cluster = [&](const char* name, const char* title, const InferenceTree& t) {
    const std::set<std::int32_t> chosen(t.chosen.begin(), t.chosen.end());
    o << "  subgraph cluster_" << name << " {\n    label=\"" << title << "\";\n";
    o << "    " << name << "_root [label=\"" << title << "\", shape=ellipse];\n";
    std::set<std::int32_t> shown(t.chosen.begin(), t.chosen.end());
    for (std::size_t i = 0; i < t.nodes.size() && i < limit; ++i)
      shown.insert(static_cast<std::int32_t>(i));
    for (auto id : shown) {
      const TreeNode& n = t.nodes[static_cast<std::size_t>(id)];
      if (n.parent >= 0 && !shown.count(n.parent)) continue;
      const bool on = chosen.count(id) > 0;
      std::string label = n.label + (n.note.empty() ? "" : "\\n" + n.note);
      if (n.complete) label += "\\n" + fmt(n.score);
      o << "    " << name << id << " [label=\"" << label << "\""
        << (on ? ", color=red, penwidth=2" : "") << "];\n";
      o << "    "
        << (n.parent >= 0 ? std::string(name) + std::to_string(n.parent)
                          : std::string(name) + "_root")
        << " -> " << name << id << (on ? " [color=red, penwidth=2]" : "") << ";\n";
    }
    o << "  }\n";
  };
  cluster("diagnosis", "diagnosis", c.diagnosis.tree);
  cluster("decision", "decision making", c.decision.tree);
  cluster("planning", "planning", c.planning.tree);
  o << "}\n";
  return o.str();
}

}  // namespace situate
