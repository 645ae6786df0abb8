#include "inference/failure.hpp"

#include <algorithm>

namespace situate {

std::string to_string(const FailureKind& k) {
  return k.none() ? "none" : k.name();
}

const std::vector<FailureKind>& usual_failure_kinds() {
  static const std::vector<FailureKind> kinds = {
      FailureKind::kNotFound,    FailureKind::kNotGrasped, FailureKind::kNavigationFailed,
      FailureKind::kNothingSeen, FailureKind::kRobotLost,  FailureKind::kStopped,
      FailureKind::kOther};
  return kinds;
}

std::optional<FailureKind> parse_failure_kind(std::string_view s) {
  if (s == "none") return FailureKind::kNone;
  const auto& kinds = usual_failure_kinds();
  auto it =
      std::find_if(kinds.begin(), kinds.end(), [&](const FailureKind& k) { return k.name() == s; });
  if (it == kinds.end()) return std::nullopt;
  return *it;
}

}  // namespace situate
