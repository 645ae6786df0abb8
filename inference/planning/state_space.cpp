#include "inference/planning/state_space.hpp"

#include <algorithm>
#include <cmath>

namespace situate::planning {

StateSpace::StateSpace(const Task& t) : t_(t), nf_(t.facts.size()) {
  words_ = (nf_ + t.bag.size() + 63) / 64;
  // Tables for the inner loop (it ran string compares and a scan of every fact per step).
  for (const FactId f : t.facts.ids())
    if (t.carried[f]) carried_.push_back(f);
  const std::size_t nb = t.bag.size();
  blocked_.assign(nb * nb, 0);
  for (const EntryId e : t.bag.ids())
    for (const EntryId prev : t.bag.ids())
      for (const auto& n : t.bag[e].schema->not_after)
        if (n == t.bag[prev].schema->name) blocked_[e.index() * nb + prev.index()] = 1;
}

State StateSpace::initial() const {
  State s;
  s.bits.assign(words_, 0);
  for (const FactId f : t_.initial) set(s, f.index());
  s.robot = t_.robot;
  return s;
}

}  // namespace situate::planning
