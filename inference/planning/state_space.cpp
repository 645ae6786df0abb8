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

}  // namespace situate::planning
