#include "inference/diagnosis/full_tree.hpp"

#include <limits>
#include <set>

#include "inference/diagnosis/ranking.hpp"

namespace situate::diagnosis {

FullTree::FullTree(const Domain& domain, const Problem& p, InferenceTree& tree)
    : domain_(domain), spec_(domain.diagnosis), p_(p), tree_(tree) {}

bool FullTree::search(std::size_t budget, StopCheck& stop) {
  stop_ = &stop;
  grow(budget, false);
  stop_ = nullptr;
  if (best_node_ >= 0) tree_.chosen = tree_.path_to(best_node_);
  return stop.reason() == StopReason::kNone;
}

void FullTree::display(std::size_t budget) {
  grow(budget, true);
}

void FullTree::grow(std::size_t budget, bool display) {
  budget_ = budget;
  display_ = display;
  visited_ = p_.initially_visited;
  placed_.assign(p_.unaccounted.size(), -1);
  expand(-1);
}

bool FullTree::budget_left() {
  if (stop_ && stop_->stopped()) return false;
  if (tree_.nodes.size() < budget_) return true;
  tree_.truncated = true;
  if (!display_) stats_.exhausted = false;  // a display tree's cut costs no exactness
  return false;
}

TreeNode FullTree::step_node(std::int32_t parent, const Step& s) const {
  TreeNode n;
  n.parent = parent;
  if (s.e) {
    n.label = s.e->action.str();
    if (s.context >= 0) n.note = "at " + spec_.contexts[static_cast<std::size_t>(s.context)];
  } else {
    n.label = p_.visit_action(s.context).str();
  }
  return n;
}

// Pushes a step, expands below it, pops it.
void FullTree::descend(std::int32_t parent, const Step& s) {
  if (!budget_left()) return;
  ++stats_.generated;
  const std::int32_t id = tree_.add(step_node(parent, s));
  path_.push_back(s);
  const int saved_open = open_, saved_pos = open_pos_, saved_rank = last_rank_;
  if (!s.e) {  // a visit closes the segment
    visited_[static_cast<std::size_t>(s.context)] = true;
    open_ = -1;
  } else {
    if (open_ != s.context) open_pos_ = 0;
    open_ = s.context;
    ++open_pos_;
    if (s.item >= 0) {
      placed_[static_cast<std::size_t>(s.item)] = s.context;
      last_rank_ = p_.unaccounted_rank[static_cast<std::size_t>(s.item)];
    }
  }
  expand(id);
  if (!s.e) visited_[static_cast<std::size_t>(s.context)] = false;
  if (s.item >= 0) placed_[static_cast<std::size_t>(s.item)] = -1;
  open_ = saved_open;
  open_pos_ = saved_pos;
  last_rank_ = saved_rank;
  path_.pop_back();
}

void FullTree::open_segment(std::int32_t parent, int c) {
  const auto uc = static_cast<std::size_t>(c);
  if (p_.observed[uc]) {
    const std::size_t last = p_.facts[uc].size() - 1;  // backwards: the latest first
    open_pos_ = 0;
    for (const auto& e : p_.fact_expl[uc][last]) descend(parent, Step{.e = &e, .context = c});
    return;
  }
  last_rank_ = std::numeric_limits<int>::max();
  for (std::size_t u = 0; u < p_.unaccounted.size(); ++u) {
    if (placed_[u] >= 0) continue;
    for (const auto& e : p_.item_expl[u][uc])
      descend(parent, Step{.e = &e, .context = c, .item = static_cast<int>(u)});
  }
}

void FullTree::expand(std::int32_t id) {
  ++stats_.expanded;
  if (!p_.segments) return expand_free(id);
  if (open_ >= 0) {
    const auto uc = static_cast<std::size_t>(open_);
    if (p_.observed[uc]) {
      const auto emitted = static_cast<std::size_t>(open_pos_);
      if (emitted < p_.facts[uc].size()) {
        const std::size_t next = p_.facts[uc].size() - 1 - emitted;
        for (const auto& e : p_.fact_expl[uc][next]) descend(id, Step{.e = &e, .context = open_});
        return;
      }
    } else {
      for (std::size_t u = 0; u < p_.unaccounted.size(); ++u) {
        if (placed_[u] >= 0) continue;
        if (p_.unaccounted_rank[u] >= last_rank_) continue;  // report order within a visit
        for (const auto& e : p_.item_expl[u][uc])
          descend(id, Step{.e = &e, .context = open_, .item = static_cast<int>(u)});
      }
    }
    descend(id, Step{.context = open_});  // the visit that opened this context
    return;
  }
  // Closed: the earliest action so far is a visit (or nothing yet).
  if (all_observed_explained()) evaluate(id);
  if (path_.empty() && p_.current >= 0 && !p_.facts[static_cast<std::size_t>(p_.current)].empty()) {
    open_segment(id, p_.current);  // the current observation is explained first
    return;
  }
  for (std::size_t c = 0; c < spec_.contexts.size(); ++c)
    if (!visited_[c]) open_segment(id, static_cast<int>(c));
}

void FullTree::expand_free(std::int32_t id) {
  std::set<Term> covered;
  for (const auto& s : path_) covered.insert(s.e->produces.begin(), s.e->produces.end());
  for (std::size_t i = 0; i < p_.free_facts.size(); ++i) {
    if (covered.count(p_.free_facts[i])) continue;
    for (const auto& e : p_.free_expl[i]) descend(id, Step{.e = &e});
    return;
  }
  evaluate(id);
}

bool FullTree::all_observed_explained() const {
  for (std::size_t c = 0; c < spec_.contexts.size(); ++c)
    if (p_.observed[c] && !p_.facts[c].empty() && !visited_[c]) return false;
  return true;
}

void FullTree::mark_complete(std::int32_t id, const Hypothesis& h) {
  if (id < 0) return;
  TreeNode& node = tree_.nodes[static_cast<std::size_t>(id)];
  node.complete = true;
  node.score = h.score;
  for (std::size_t i = 0; i < h.features.size(); ++i)
    node.values[spec_.scoring[i].name] = h.features[i];
  node.values["route"] = h.route;
}

void FullTree::evaluate(std::int32_t id) {
  ++hypotheses_;
  Hypothesis h = hypothesis_of(domain_, p_, path_, placed_, !display_, counts_);
  mark_complete(id, h);
  if (display_) return;  // the display tree only shows; the exact search chose already
  if (!have_best_ || ranks_before(h, best_, best_key_)) {
    if (!have_best_ && stop_) stop_->answered();
    best_node_ = id;
    best_key_ = sequence_key(h);
    best_ = std::move(h);
    have_best_ = true;
  }
}

void FullTree::graft(const Path& path, const Hypothesis& h) {
  std::vector<std::vector<std::int32_t>> kids(tree_.nodes.size() + 1);
  for (std::size_t id = 0; id < tree_.nodes.size(); ++id)
    kids[static_cast<std::size_t>(tree_.nodes[id].parent) + 1].push_back(
        static_cast<std::int32_t>(id));
  std::int32_t at = -1;
  bool inside = true;
  for (const auto& s : path) {
    TreeNode n = step_node(at, s);
    std::int32_t next = -1;
    if (inside)
      for (const std::int32_t k : kids[static_cast<std::size_t>(at) + 1]) {
        const TreeNode& x = tree_.nodes[static_cast<std::size_t>(k)];
        if (x.label == n.label && x.note == n.note) {
          next = k;
          break;
        }
      }
    if (next < 0) {
      inside = false;
      next = tree_.add(std::move(n));
    }
    at = next;
  }
  mark_complete(at, h);
  tree_.chosen = at >= 0 ? tree_.path_to(at) : std::vector<std::int32_t>{};
}

}  // namespace situate::diagnosis
