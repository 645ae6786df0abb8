#include "inference/task/belief_board.hpp"

#include <algorithm>
#include <utility>

namespace situate {

namespace {

template <class T>
bool has(const std::vector<T>& v, const T& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool same(const Observation& a, const Observation& b) {
  return a.at == b.at && a.seen == b.seen;
}

std::map<std::string, std::string> placed(const std::vector<Placement>& beliefs) {
  std::map<std::string, std::string> out;
  for (const auto& p : beliefs) out[p.item] = p.location;
  return out;
}

// What is in `after` and not in `before` (each value once).
template <class T>
std::vector<T> added(const std::vector<T>& before, const std::vector<T>& after) {
  std::vector<T> out;
  for (const auto& x : after)
    if (!has(before, x) && !has(out, x)) out.push_back(x);
  return out;
}

}  // namespace

SharedBeliefs shared_part(const WorldState& s) {
  return {s.report, s.beliefs, s.own_beliefs, s.observations, s.handed_over, s.facts, s.retracted};
}

bool BeliefChange::empty() const {
  return placed.empty() && unplaced.empty() && !own_beliefs && reported.empty() &&
         observed.empty() && !observations_renamed && handed_over.empty() && known.empty() &&
         forgotten.empty() && retracted.empty() && restored.empty();
}

BeliefChange belief_change(const SharedBeliefs& before, const SharedBeliefs& after) {
  BeliefChange c;
  const auto was = placed(before.beliefs), now = placed(after.beliefs);
  for (const auto& [unit, at] : now)
    if (const auto it = was.find(unit); it == was.end() || it->second != at) c.placed[unit] = at;
  for (const auto& [unit, at] : was)
    if (!now.count(unit)) c.unplaced.insert(unit);
  c.own_beliefs = after.own_beliefs && !before.own_beliefs;
  c.reported = added(before.report, after.report);
  // Observations are appended; a step that renamed units in them (swap_units) gives them whole.
  const bool appended = after.observations.size() >= before.observations.size() &&
                        std::equal(before.observations.begin(), before.observations.end(),
                                   after.observations.begin(), same);
  if (appended) {
    c.observed.assign(
        after.observations.begin() + static_cast<std::ptrdiff_t>(before.observations.size()),
        after.observations.end());
  } else {
    c.observations_renamed = true;
    c.observations = after.observations;
  }
  c.handed_over = added(before.handed_over, after.handed_over);
  c.known = added(before.facts, after.facts);
  c.forgotten = added(after.facts, before.facts);
  c.retracted = added(before.retracted, after.retracted);
  c.restored = added(after.retracted, before.retracted);
  return c;
}

void BeliefBoard::publish(const std::string& robot, const BeliefChange& c,
                          std::vector<std::string> claims) {
  if (claims_[robot] != claims) {
    claims_[robot] = std::move(claims);
    ++version_;
  }
  if (c.empty()) return;
  SharedBeliefs& s = shared_;
  std::erase_if(s.beliefs, [&](const Placement& p) {
    return c.unplaced.count(p.item) || c.placed.count(p.item);
  });
  for (const auto& [unit, at] : c.placed) s.beliefs.push_back({unit, at});
  s.own_beliefs = s.own_beliefs || c.own_beliefs;
  for (const auto& r : c.reported)
    if (!has(s.report, r)) s.report.push_back(r);
  if (c.observations_renamed)
    s.observations = c.observations;
  else
    s.observations.insert(s.observations.end(), c.observed.begin(), c.observed.end());
  for (const auto& h : c.handed_over)
    if (!has(s.handed_over, h)) s.handed_over.push_back(h);
  for (const auto& f : c.forgotten) std::erase(s.facts, f);
  for (const auto& f : c.known)
    if (!has(s.facts, f)) s.facts.push_back(f);
  for (const auto& f : c.restored) std::erase(s.retracted, f);
  for (const auto& f : c.retracted)
    if (!has(s.retracted, f)) s.retracted.push_back(f);
  ++version_;
}

std::vector<std::string> BeliefBoard::reserved_for(const std::string& robot) const {
  std::vector<std::string> out;
  for (const auto& [who, units] : claims_)
    if (who != robot)
      for (const auto& u : units)
        if (!has(out, u)) out.push_back(u);
  return out;
}

}  // namespace situate
