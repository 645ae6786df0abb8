// The ros2 profile's actions (ros2_actions.hpp): Situate's commands as their goals, and the
// goals' results as Situate's.
#include "robot/dds/ros2/ros2_actions.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace situate::dds::ros2 {

namespace {

// A result's outcome as the GoalStatus a server reports: succeeded, or aborted.
template <class O>
int succeeded_or_aborted(const O& o) {
  return o.outcome == situate_wire_OUTCOME_OK ? kStatusSucceeded : kStatusAborted;
}

// A string sequence (a field about to be written) over `ptrs`.
dds_sequence_string strings(const std::vector<std::string>& s, std::vector<char*>& ptrs) {
  return wire_strs(s, ptrs);
}
std::vector<std::string> owned(const dds_sequence_string& q) {
  return from_wire(q);
}

// The outcome a situate_msgs result carries, as Situate's (the GoalStatus a cancelled goal
// ended in says more: stopped).
situate_wire_Outcome outcome_of(std::int8_t status, std::uint8_t value) {
  if (status == kStatusCanceled) return situate_wire_OUTCOME_STOPPED;
  if (status != kStatusSucceeded && status != kStatusAborted) return situate_wire_OUTCOME_OTHER;
  return value <= situate_wire_OUTCOME_STOPPED ? static_cast<situate_wire_Outcome>(value)
                                               : situate_wire_OUTCOME_OTHER;
}
// "a; b", or whichever is not empty.
std::string joined(const std::string& a, const std::string& b) {
  return a.empty() ? b : b.empty() ? a : a + "; " + b;
}
std::string status_detail(std::int8_t status) {
  if (status == kStatusCanceled) return "the goal was cancelled";
  if (status == kStatusSucceeded || status == kStatusAborted) return "";
  return "the goal ended in status " + std::to_string(status);
}

// The result of a situate_msgs goal the robot rejected: other, `why`.
template <class O>
void rejected_as(std::uint64_t id, const std::string& why, const OnEach<O>& each) {
  O o{};
  o.command_id = id;
  o.outcome = situate_wire_OUTCOME_OTHER;
  o.detail = wire_str(why);
  each(o);
}

// A GetResult reply to request (guid, seq): the goal ended in `status`.
template <class R>
R result_reply(std::uint64_t guid, std::int64_t seq, int status) {
  R r{};
  r.client_guid = guid;
  r.sequence_number = seq;
  r.status = static_cast<std::int8_t>(status);
  return r;
}

}  // namespace

// ---- NavigateToPose --------------------------------------------------------------------------
namespace {
constexpr std::uint16_t kUnknown = 9000;  // NavigateToPose's result UNKNOWN
const std::string kMapFrame = "map", kNone, kRejected = "the navigation goal was rejected";
}  // namespace

namespace {
// A result of distribution D: Jazzy's has a code and a message, Iron's a code, Humble's nothing.
template <Ros2Distro D, class Result>
void fill_result(Result& r, std::uint16_t code, const std::string& msg) {
  if constexpr (D != Ros2Distro::kHumble)
    r.error_code = code;
  else
    (void)code;
  if constexpr (D == Ros2Distro::kJazzy)
    r.error_msg = wire_str(msg);
  else
    (void)msg;
}
}  // namespace

template <Ros2Distro D>
void Navigation<D>::fill_goal(const Command& c, SendGoalRequest& q) {
  q.goal.pose.header.stamp = ros_now();
  q.goal.pose.header.frame_id = wire_str(kMapFrame);
  q.goal.pose.pose.position = {c.pose.x, c.pose.y, 0.0};
  q.goal.pose.pose.orientation = {0.0, 0.0, std::sin(c.pose.theta / 2), std::cos(c.pose.theta / 2)};
  q.goal.behavior_tree = wire_str(kNone);
}
template <Ros2Distro D>
void Navigation<D>::outcome(std::uint64_t id, const GetResultResponse& r,
                            const OnEach<Outcome>& each) {
  // What the result carries besides the status: Jazzy's a code and a message, Iron's a code,
  // Humble's nothing.
  std::string detail;
  std::optional<std::uint16_t> code;
  if constexpr (D == Ros2Distro::kJazzy) detail = from_wire(r.result.error_msg);
  if constexpr (D != Ros2Distro::kHumble) code = r.result.error_code;
  Outcome o{};
  o.command_id = id;
  if (r.status == kStatusSucceeded)
    o.outcome = situate_wire_OUTCOME_OK;
  else if (r.status == kStatusCanceled)
    o.outcome = situate_wire_OUTCOME_STOPPED;
  else
    o.outcome = situate_wire_OUTCOME_NAVIGATION_FAILED;
  if (detail.empty()) detail = status_detail(r.status);
  if (detail.empty() && r.status == kStatusAborted)
    detail = code ? "navigation aborted (error code " + std::to_string(*code) + ")"
                  : std::string("navigation aborted");
  o.detail = wire_str(detail);
  o.at = wire_str(kNone);
  o.kind = wire_str(kNone);
  each(o);
}
template <Ros2Distro D>
void Navigation<D>::rejected(std::uint64_t id, const OnEach<Outcome>& each) {
  Outcome o{id, situate_wire_OUTCOME_NAVIGATION_FAILED, wire_str(kRejected), wire_str(kNone),
            wire_str(kNone)};
  each(o);
}
// The place at the goal's pose (a goal carries no place's name): within 1 cm on the map.
template <Ros2Distro D>
bool Navigation<D>::command(const SendGoalRequest& q, const Node& n, const OnEach<Command>& each) {
  const auto& p = q.goal.pose.pose.position;
  for (const auto& [place, pose] : n.places)
    if (std::hypot(pose.x - p.x, pose.y - p.y) <= 0.01) {
      const auto& o = q.goal.pose.pose.orientation;
      Command c{};
      c.command_id = command_id_of(q.goal_id);
      c.location = wire_str(place);
      c.pose = {p.x, p.y, 2 * std::atan2(o.z, o.w)};
      each(c);
      return true;
    }
  return false;
}
template <Ros2Distro D>
int Navigation<D>::status_of(const Outcome& o) {
  if (o.outcome == situate_wire_OUTCOME_OK) return kStatusSucceeded;
  return o.outcome == situate_wire_OUTCOME_STOPPED ? kStatusCanceled : kStatusAborted;
}
template <Ros2Distro D>
ResultReply<typename Navigation<D>::GetResultResponse> Navigation<D>::reply(const Outcome& o,
                                                                            int status) {
  const std::uint16_t code = o.outcome == situate_wire_OUTCOME_OK ? 0 : kUnknown;
  return [status, code, msg = from_wire(o.detail)](const Writer<GetResultResponse>& w,
                                                   std::uint64_t guid, std::int64_t seq) {
    auto r = result_reply<GetResultResponse>(guid, seq, status);
    fill_result<D>(r.result, code, msg);
    return w.write(r);
  };
}

template struct Navigation<Ros2Distro::kHumble>;
template struct Navigation<Ros2Distro::kIron>;
template struct Navigation<Ros2Distro::kJazzy>;

// ---- situate_msgs' actions -------------------------------------------------------------------
void Perception::fill_goal(const Command& c, SendGoalRequest& q) {
  q.goal.item = c.item;
  q.goal.timeout_ms = c.timeout_ms;
}
void Perception::outcome(std::uint64_t id, const GetResultResponse& r,
                         const OnEach<Outcome>& each) {
  const auto& x = r.result;
  std::vector<situate_wire_SeenItem> seen;
  for (std::uint32_t i = 0; i < x.seen._length; ++i) {
    const auto& s = x.seen._buffer[i];
    seen.push_back({s.item, s.confidence, {s.pose.position.x, s.pose.position.y, 0.0}});
  }
  const std::string detail = joined(from_wire(x.detail), status_detail(r.status));
  Outcome o{};
  o.command_id = id;
  o.outcome = outcome_of(r.status, x.outcome.value);
  o.detail = wire_str(detail);
  o.location = x.location;
  o.seen._length = o.seen._maximum = static_cast<std::uint32_t>(seen.size());
  o.seen._buffer = seen.data();
  o.facts = x.facts;
  o.kind = x.kind;
  each(o);
}
void Perception::rejected(std::uint64_t id, const OnEach<Outcome>& each) {
  static const std::string kWhy = "the perception goal was rejected";
  rejected_as(id, kWhy, each);
}
bool Perception::command(const SendGoalRequest& q, const Node&, const OnEach<Command>& each) {
  Command c{command_id_of(q.goal_id), q.goal.item, q.goal.timeout_ms};
  each(c);
  return true;
}
int Perception::status_of(const Outcome& o) {
  return succeeded_or_aborted(o);
}
ResultReply<Perception::GetResultResponse> Perception::reply(const Outcome& o, int status) {
  struct Seen {
    std::string item;
    double confidence;
    situate_wire_Pose2D pose;
  };
  std::vector<Seen> seen;
  for (std::uint32_t i = 0; i < o.seen._length; ++i)
    seen.push_back(
        {from_wire(o.seen._buffer[i].item), o.seen._buffer[i].confidence, o.seen._buffer[i].pose});
  return [status, value = static_cast<std::uint8_t>(o.outcome), detail = from_wire(o.detail),
          location = from_wire(o.location), kind = from_wire(o.kind), seen = std::move(seen),
          facts = owned(o.facts)](const Writer<GetResultResponse>& w, std::uint64_t guid,
                                  std::int64_t seq) {
    std::vector<situate_msgs_msg_dds__SeenItem_> items;
    for (const auto& s : seen) {
      situate_msgs_msg_dds__SeenItem_ it{};
      it.item = wire_str(s.item);
      it.confidence = s.confidence;
      it.pose.position = {s.pose.x, s.pose.y, 0.0};
      it.pose.orientation = {0.0, 0.0, std::sin(s.pose.theta / 2), std::cos(s.pose.theta / 2)};
      items.push_back(it);
    }
    std::vector<char*> ptrs;
    auto r = result_reply<GetResultResponse>(guid, seq, status);
    r.result.outcome.value = value;
    r.result.detail = wire_str(detail);
    r.result.location = wire_str(location);
    r.result.seen._length = r.result.seen._maximum = static_cast<std::uint32_t>(items.size());
    r.result.seen._buffer = items.data();
    r.result.facts = strings(facts, ptrs);
    r.result.kind = wire_str(kind);
    return w.write(r);
  };
}

namespace {
situate_wire_ManipulationAction action_of(std::uint8_t a) {
  return a == 1 ? situate_wire_MANIPULATION_RELEASE : situate_wire_MANIPULATION_GRASP;
}
}  // namespace

void Manipulation::fill_goal(const Command& c, SendGoalRequest& q) {
  q.goal.action = c.action == situate_wire_MANIPULATION_RELEASE ? 1 : 0;
  q.goal.item = c.item;
  q.goal.timeout_ms = c.timeout_ms;
}
void Manipulation::outcome(std::uint64_t id, const GetResultResponse& r,
                           const OnEach<Outcome>& each) {
  const std::string detail = joined(from_wire(r.result.detail), status_detail(r.status));
  // The result does not say whether it was a grasp or a release; the commander knows.
  Outcome o{id,
            situate_wire_MANIPULATION_GRASP,
            outcome_of(r.status, r.result.outcome.value),
            wire_str(detail),
            r.result.arm,
            r.result.kind};
  each(o);
}
void Manipulation::rejected(std::uint64_t id, const OnEach<Outcome>& each) {
  static const std::string kWhy = "the manipulation goal was rejected";
  rejected_as(id, kWhy, each);
}
bool Manipulation::command(const SendGoalRequest& q, const Node&, const OnEach<Command>& each) {
  Command c{command_id_of(q.goal_id), action_of(q.goal.action), q.goal.item, q.goal.timeout_ms};
  each(c);
  return true;
}
int Manipulation::status_of(const Outcome& o) {
  return succeeded_or_aborted(o);
}
ResultReply<Manipulation::GetResultResponse> Manipulation::reply(const Outcome& o, int status) {
  return [status, value = static_cast<std::uint8_t>(o.outcome), detail = from_wire(o.detail),
          arm = from_wire(o.arm), kind = from_wire(o.kind)](const Writer<GetResultResponse>& w,
                                                            std::uint64_t guid, std::int64_t seq) {
    auto r = result_reply<GetResultResponse>(guid, seq, status);
    r.result.outcome.value = value;
    r.result.detail = wire_str(detail);
    r.result.arm = wire_str(arm);
    r.result.kind = wire_str(kind);
    return w.write(r);
  };
}

void Skill::fill_goal(const Command& c, SendGoalRequest& q) {
  q.goal.skill = c.skill;
  q.goal.args = c.args;
  q.goal.timeout_ms = c.timeout_ms;
}
void Skill::outcome(std::uint64_t id, const GetResultResponse& r, const OnEach<Outcome>& each) {
  const std::string detail = joined(from_wire(r.result.detail), status_detail(r.status));
  Outcome o{};
  o.command_id = id;
  o.outcome = outcome_of(r.status, r.result.outcome.value);
  o.detail = wire_str(detail);
  o.observed = r.result.observed;
  o.kind = r.result.kind;
  each(o);
}
void Skill::rejected(std::uint64_t id, const OnEach<Outcome>& each) {
  static const std::string kWhy = "the skill goal was rejected";
  rejected_as(id, kWhy, each);
}
bool Skill::command(const SendGoalRequest& q, const Node&, const OnEach<Command>& each) {
  Command c{command_id_of(q.goal_id), q.goal.skill, q.goal.args, q.goal.timeout_ms};
  each(c);
  return true;
}
int Skill::status_of(const Outcome& o) {
  return succeeded_or_aborted(o);
}
ResultReply<Skill::GetResultResponse> Skill::reply(const Outcome& o, int status) {
  return [status, value = static_cast<std::uint8_t>(o.outcome), detail = from_wire(o.detail),
          observed = owned(o.observed), kind = from_wire(o.kind)](
             const Writer<GetResultResponse>& w, std::uint64_t guid, std::int64_t seq) {
    std::vector<char*> ptrs;
    auto r = result_reply<GetResultResponse>(guid, seq, status);
    r.result.outcome.value = value;
    r.result.detail = wire_str(detail);
    r.result.observed = strings(observed, ptrs);
    r.result.kind = wire_str(kind);
    return w.write(r);
  };
}

}  // namespace situate::dds::ros2
