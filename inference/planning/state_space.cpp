#include "inference/planning/state_space.hpp"

#include <algorithm>
#include <cmath>

namespace situate::planning {

StateSpace::StateSpace(const Task& t) : t_(t), nf_(t.facts.size()) {
  words_ = (nf_ + t.bag.size() + 63) / 64;
  // Tables for the inner loop (it ran string compares and a scan of every fact per step).
  for (std::size_t f = 0; f < nf_; ++f)
    if (t.carried[f]) carried_.push_back(f);
  const std::size_t nb = t.bag.size();
  blocked_.assign(nb * nb, 0);
  for (std::size_t e = 0; e < nb; ++e)
    for (std::size_t prev = 0; prev < nb; ++prev)
      for (const auto& n : t.bag[e].schema->not_after)
        if (n == t.bag[prev].schema->name) blocked_[e * nb + prev] = 1;
}

State StateSpace::initial() const {
  State s;
  s.bits.assign(words_, 0);
  for (int f : t_.initial) set(s, static_cast<std::size_t>(f));
  s.robot = t_.robot;
  return s;
}

bool StateSpace::applicable(const State& s, const GroundOp& op) const {
  const BagEntry& be = t_.bag[static_cast<std::size_t>(op.entry)];
  if (!be.schema->repeatable && used(s, op.entry)) return false;
  if (op.at >= 0 && op.at != s.robot) return false;
  if (op.after >= 0 && s.last != op.after) return false;
  if (s.last >= 0 && blocked_[static_cast<std::size_t>(op.entry) * t_.bag.size() + static_cast<std::size_t>(s.last)])
    return false;
  for (int f : op.pre)
    if (!test(s, static_cast<std::size_t>(f))) return false;
  for (int f : op.pre_not)
    if (test(s, static_cast<std::size_t>(f))) return false;
  return true;
}

std::pair<Cost, double> StateSpace::cost(const State& s, const GroundOp& op) const {
  double time = op.time;
  if (op.move_to >= 0 && s.robot >= 0)
    time += t_.travel[static_cast<std::size_t>(s.robot)][static_cast<std::size_t>(op.move_to)] * t_.tpd;
  double c = time + t_.risk * -std::log(std::max(op.success, 1e-12));
  if (t_.carry > 0.0) {
    int held = 0;
    for (const std::size_t f : carried_)
      if (test(s, f)) ++held;
    c += t_.carry * held * time;
  }
  return {to_units(c), time};
}

State StateSpace::apply(const State& s, const GroundOp& op) const {
  State n = s;
  for (int f : op.del) clear(n, static_cast<std::size_t>(f));
  for (int f : op.add) set(n, static_cast<std::size_t>(f));
  set(n, nf_ + static_cast<std::size_t>(op.entry));
  if (op.move_to >= 0) n.robot = op.move_to;
  n.last = op.entry;
  return n;
}

bool StateSpace::goal(const State& s) const {
  for (std::size_t e = 0; e < t_.bag.size(); ++e)
    if (!used(s, static_cast<int>(e))) return false;
  return true;
}

}  // namespace situate::planning
