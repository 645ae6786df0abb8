#pragma once
// The planner's costs: integer micro-units, so that equal plans tie exactly.
#include <cmath>
#include <cstdint>
#include <limits>

namespace situate::planning {

using Cost = std::int64_t;
inline constexpr double kUnits = 1e6;
inline constexpr Cost kInfinite = std::numeric_limits<Cost>::max() / 4;

inline Cost to_units(double c) {
  return static_cast<Cost>(std::llround(c * kUnits));
}
inline Cost units_down(double c) {
  return static_cast<Cost>(std::floor(c * kUnits));
}
// A bound in the cost's own units: infinity from kInfinite on.
inline double from_units(Cost c) {
  return c >= kInfinite ? std::numeric_limits<double>::infinity() : static_cast<double>(c) / kUnits;
}

}  // namespace situate::planning
