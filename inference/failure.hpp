#pragma once
// Why a robot command did not do what it was asked: a failure kind, by name. The usual kinds are
// the original implementation's error manager's (not found, not grasped, navigation failed,
// nothing seen, other) plus two it could not see: the robot itself is lost (no heartbeat: its
// body is gone, so no inference about the world helps) and the robot was stopped by its reactive
// layer (an emergency or obstacle stop that acted without waiting for the dialogue manager). A
// domain declares more (Domain::failure_kinds, e.g. door_locked), which its robot may report and
// its task's recovery protocols may be chosen by. The empty kind is none: the command did what it
// was asked.
#include <compare>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace situate {

class FailureKind {
 public:
  FailureKind() = default;  // none
  explicit FailureKind(std::string name) : name_(std::move(name)) {}

  const std::string& name() const { return name_; }
  bool none() const { return name_.empty(); }
  friend bool operator==(const FailureKind&, const FailureKind&) = default;
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads the defaulted comparison
  friend std::strong_ordering operator<=>(const FailureKind&, const FailureKind&) = default;

  static const FailureKind kNone;
  static const FailureKind kNotFound;
  static const FailureKind kNotGrasped;
  static const FailureKind kNavigationFailed;
  static const FailureKind kNothingSeen;
  static const FailureKind kRobotLost;
  static const FailureKind kStopped;
  static const FailureKind kOther;

 private:
  std::string name_;
};

inline const FailureKind FailureKind::kNone{};
inline const FailureKind FailureKind::kNotFound{"not_found"};
inline const FailureKind FailureKind::kNotGrasped{"not_grasped"};
inline const FailureKind FailureKind::kNavigationFailed{"navigation_failed"};
inline const FailureKind FailureKind::kNothingSeen{"nothing_seen"};
inline const FailureKind FailureKind::kRobotLost{"robot_lost"};
inline const FailureKind FailureKind::kStopped{"stopped"};
inline const FailureKind FailureKind::kOther{"other"};

// "none" for none, else the kind's name.
std::string to_string(const FailureKind& k);
// The usual kinds, every robot's.
const std::vector<FailureKind>& usual_failure_kinds();
// A usual kind (or "none") by name; nullopt for any other name.
std::optional<FailureKind> parse_failure_kind(std::string_view s);

}  // namespace situate
