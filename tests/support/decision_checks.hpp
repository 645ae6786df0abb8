#pragma once
// What every decision must be, whichever way it was found: its chosen bonuses sum to its
// score, and with one action per object no object is chosen twice.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "inference/decision.hpp"

namespace situate::testing {

inline void expect_valid_decision(const DecisionResult& r, bool one_per_object) {
  double sum = 0.0;
  std::set<std::string> objects;
  for (const auto& c : r.chosen) {
    sum += c.bonus;
    objects.insert(c.object);
  }
  EXPECT_DOUBLE_EQ(sum, r.score);
  if (one_per_object) {
    EXPECT_EQ(objects.size(), r.chosen.size());
  }
}

}  // namespace situate::testing
