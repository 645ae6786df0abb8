// situate-test-ros2-peer: a robot as a ROS 2 node on rmw_cyclonedds_cpp would be, for the test
// of a whole order over the ros2 profile (tests/api/ros2_peer_run_test.py). Its endpoints are
// spelt out here after ROS 2's name mapping, not taken from Situate's profile
// (robot/dds/ros2/ros2_profile.cpp): rt/<ns>/<topic>, rq/.../rr/... for the services of its actions
// with rmw_cyclonedds_cpp's request header, ROS 2's default QoS (reliable, volatile, keep last
// 10; its action status topic transient local, keep last 1), no partition. Only the types come
// from Situate's IDL of the ROS 2 interfaces. Behind them a SimWorld does what is asked.
//
// Its navigate_to_pose is a fake Nav2: the first goal is rejected, the second accepted and then
// cancelled (as Nav2 ends a goal its operator cancelled), every later one done. It prints one
// line per goal ("goal 1 shelf1: rejected") and per command on stdout.
//
// --ros2-distro humble|iron|jazzy (default jazzy) makes its navigate_to_pose the Nav2 of that
// distribution: its result std_msgs/Empty (Humble), error_code (Iron), or error_code and
// error_msg (Jazzy).
//
//   situate-test-ros2-peer --world FILE [--domain FILE] --dds-domain N --namespace /NAME
//                          [--ros2-distro humble|iron|jazzy]
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <thread>

#include "robot/dds/core/signal_stop.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"
#include "robot/sim/world.hpp"
#include "robot/specification.hpp"
#include "schemas/domain_io.hpp"

namespace {

using namespace situate;
using namespace situate::dds;

char* s(const std::string& text) {
  return const_cast<char*>(text.c_str());
}

// ROS 2's QoS profiles: rmw_qos_profile_default (and services'), and the action status topic's.
Qos ros_default() {
  return Qos().reliable().volatile_durability().keep_last(10);
}
Qos ros_latched() {
  return Qos().reliable().transient_local().keep_last(1);
}

template <class T>
struct Out {
  Topic<T> topic;
  Writer<T> writer;
  Out(const Participant& p, const Publisher& pub, const std::string& name, const Qos& q)
      : topic(p, name, q), writer(pub, topic, q) {}
};
template <class T>
struct In {
  Topic<T> topic;
  Reader<T> reader;
  In(const Participant& p, const Subscriber& sub, const std::string& name, const Qos& q)
      : topic(p, name, q), reader(sub, topic, q) {}
};

std::string uuid_key(const unique_identifier_msgs_msg_dds__UUID_& u) {
  return std::string(reinterpret_cast<const char*>(u.uuid), sizeof u.uuid);
}

// An action server after rclcpp_action's: send_goal, get_result, cancel_goal and status.
// `serve` answers an accepted goal at once with (status, a writer of the result's fields).
template <class SendReq, class SendRes, class ResReq, class ResRes>
class ActionServer {
 public:
  using Fill = std::function<void(ResRes&)>;
  // nullopt: reject; else the status the goal ended in and the result's fields.
  using Done = std::optional<std::pair<int, Fill>>;
  using Serve = std::function<Done(const SendReq&)>;

  ActionServer(const Participant& p, const Publisher& pub, const Subscriber& sub,
               const std::string& ns, const std::string& action, Serve serve)
      : goals_(p, sub, "rq" + ns + "/" + action + "/_action/send_goalRequest", ros_default()),
        accept_(p, pub, "rr" + ns + "/" + action + "/_action/send_goalReply", ros_default()),
        asks_(p, sub, "rq" + ns + "/" + action + "/_action/get_resultRequest", ros_default()),
        results_(p, pub, "rr" + ns + "/" + action + "/_action/get_resultReply", ros_default()),
        cancels_(p, sub, "rq" + ns + "/" + action + "/_action/cancel_goalRequest", ros_default()),
        cancel_replies_(p, pub, "rr" + ns + "/" + action + "/_action/cancel_goalReply",
                        ros_default()),
        status_(p, pub, "rt" + ns + "/" + action + "/_action/status", ros_latched()),
        serve_(std::move(serve)) {}

  void spin() {
    goals_.reader.take_each([&](const SendReq& q) {
      auto done = serve_(q);
      SendRes r{};
      r.client_guid = q.client_guid;
      r.sequence_number = q.sequence_number;
      r.accepted = done.has_value();
      accept_.writer.write(r);
      if (done) {
        done_[uuid_key(q.goal_id)] = std::move(*done);
        std::vector<action_msgs_msg_dds__GoalStatus_> list(1);
        list[0].goal_info.goal_id = q.goal_id;
        list[0].status = static_cast<std::int8_t>(done_[uuid_key(q.goal_id)].first);
        action_msgs_msg_dds__GoalStatusArray_ a{};
        a.status_list._length = a.status_list._maximum = 1;
        a.status_list._buffer = list.data();
        status_.writer.write(a);
      }
    });
    asks_.reader.take_each([&](const ResReq& q) {
      const auto it = done_.find(uuid_key(q.goal_id));
      ResRes r{};
      r.client_guid = q.client_guid;
      r.sequence_number = q.sequence_number;
      r.status = 0;  // STATUS_UNKNOWN: not a goal of ours
      if (it != done_.end()) {
        r.status = static_cast<std::int8_t>(it->second.first);
        it->second.second(r);
      }
      results_.writer.write(r);
    });
    cancels_.reader.take_each([&](const action_msgs_srv_dds__CancelGoal_Request_& q) {
      action_msgs_srv_dds__CancelGoal_Response_ r{};
      r.client_guid = q.client_guid;
      r.sequence_number = q.sequence_number;
      r.return_code = 3;  // ERROR_GOAL_TERMINATED: every goal here ends at once
      cancel_replies_.writer.write(r);
    });
  }

 private:
  In<SendReq> goals_;
  Out<SendRes> accept_;
  In<ResReq> asks_;
  Out<ResRes> results_;
  In<action_msgs_srv_dds__CancelGoal_Request_> cancels_;
  Out<action_msgs_srv_dds__CancelGoal_Response_> cancel_replies_;
  Out<action_msgs_msg_dds__GoalStatusArray_> status_;
  Serve serve_;
  std::map<std::string, std::pair<int, std::function<void(ResRes&)>>> done_;
};

constexpr int kSucceeded = 4, kCanceled = 5, kAborted = 6;

// hri_msgs/Expression's constants (NEUTRAL, HAPPY, SURPRISED, SAD, ANGRY, SCARED) for the
// emotions a face shows.
const std::map<std::string, Emotion> kExpressions = {
    {"neutral", Emotion::kNeutral}, {"happy", Emotion::kHappy}, {"surprised", Emotion::kSurprise},
    {"sad", Emotion::kSad},         {"angry", Emotion::kAngry}, {"scared", Emotion::kFear}};

int status_of(const FailureKind& k) {
  return k.none() ? kSucceeded : kAborted;
}
std::uint8_t outcome_of(const FailureKind& k) {
  if (k.none()) return 0;
  if (k == FailureKind::kNotFound) return 1;
  if (k == FailureKind::kNotGrasped) return 2;
  if (k == FailureKind::kNavigationFailed) return 3;
  if (k == FailureKind::kNothingSeen) return 4;
  if (k == FailureKind::kStopped) return 6;
  return 5;
}

struct Args {
  std::string world, domain, ns = "/golem";
  int dds_domain = 0;
  Ros2Distro distro = Ros2Distro::kJazzy;
};

// The result of Nav2 of distribution D: Jazzy's has the code and the message, Iron's the code,
// Humble's nothing (std_msgs/Empty).
template <Ros2Distro D, class Result>
void nav_result(Result& r, std::uint16_t code, const std::string& msg) {
  if constexpr (D != Ros2Distro::kHumble)
    r.error_code = code;
  else
    (void)code;
  if constexpr (D == Ros2Distro::kJazzy)
    r.error_msg = s(msg);
  else
    (void)msg;
}

template <Ros2Distro D>
int run(const Args& a, const std::atomic<bool>& stop) {
  auto domain = load_domain_file(a.domain);
  if (!domain) {
    std::cerr << domain.error().str() << "\n";
    return 2;
  }
  auto spec = sim::load_world_file(a.world, *domain);
  if (!spec) {
    std::cerr << spec.error().str() << "\n";
    return 2;
  }
  sim::SimWorld world(*domain, std::move(spec).value());
  const auto places = place_poses(*domain);
  const std::string robot = a.ns.substr(a.ns.rfind('/') + 1);  // its hardware_id: the last token

  Participant p(static_cast<dds_domainid_t>(a.dds_domain));
  Publisher pub(p, Qos());
  Subscriber sub(p, Qos());
  const std::string& ns = a.ns;

  int goals = 0;
  using Nav = ActionServer<nav2_msgs_action_dds__NavigateToPose_SendGoal_Request_,
                           nav2_msgs_action_dds__NavigateToPose_SendGoal_Response_,
                           nav2_msgs_action_dds__NavigateToPose_GetResult_Request_,
                           ros2::NavigateToPoseReply<D>>;
  std::string nav_msg;
  Nav nav(
      p, pub, sub, ns, "navigate_to_pose",
      [&](const nav2_msgs_action_dds__NavigateToPose_SendGoal_Request_& q) -> typename Nav::Done {
        const auto& pos = q.goal.pose.pose.position;
        std::string to;
        for (const auto& [place, pose] : places)
          if (std::hypot(pose.x - pos.x, pose.y - pos.y) <= 0.01) to = place;
        ++goals;
        const std::string frame = q.goal.pose.header.frame_id ? q.goal.pose.header.frame_id : "";
        if (goals == 1 || to.empty() || frame != "map") {
          std::cout << "goal " << goals << " " << to << ": rejected" << std::endl;
          return std::nullopt;
        }
        if (goals == 2) {
          std::cout << "goal " << goals << " " << to << ": cancelled" << std::endl;
          nav_msg = "cancelled by the operator";
          return std::pair{
              kCanceled, typename Nav::Fill([&](auto& r) { nav_result<D>(r.result, 0, nav_msg); })};
        }
        const RobotResult r = world.move(to);
        std::cout << "goal " << goals << " " << to << ": "
                  << (r.ok() ? "succeeded" : "aborted: " + r.detail) << std::endl;
        nav_msg = r.detail;
        return std::pair{r.ok() ? kSucceeded : kAborted,
                         typename Nav::Fill([&, ok = r.ok()](auto& res) {
                           nav_result<D>(res.result, ok ? 0 : 9000, nav_msg);
                         })};
      });

  // The results' strings live here until the next command of their kind.
  struct Kept {
    std::string detail, location, kind, arm;
    std::vector<std::string> seen_items, facts, observed;
    std::vector<situate_msgs_msg_dds__SeenItem_> seen;
    std::vector<char*> fact_ptrs, observed_ptrs;
  };
  Kept perceived, manipulated, skilled;

  using Perceive = ActionServer<situate_msgs_action_dds__Perceive_SendGoal_Request_,
                                situate_msgs_action_dds__Perceive_SendGoal_Response_,
                                situate_msgs_action_dds__Perceive_GetResult_Request_,
                                situate_msgs_action_dds__Perceive_GetResult_Response_>;
  Perceive perceive(p, pub, sub, ns, "perceive", [&](const auto& q) -> Perceive::Done {
    const SearchResult r = world.search(q.goal.item ? q.goal.item : "");
    std::cout << "perceive " << (q.goal.item ? q.goal.item : "") << ": " << r.seen.size() << " seen"
              << std::endl;
    Kept& k = perceived;
    k = Kept{};
    k.detail = r.detail;
    k.location = world.robot_at();
    k.kind = r.failure.none() || outcome_of(r.failure) != 5 ? "" : r.failure.name();
    k.seen_items = r.seen;
    for (const auto& item : k.seen_items) {
      situate_msgs_msg_dds__SeenItem_ it{};
      it.item = s(item);
      it.confidence = 1.0;
      it.pose.orientation.w = 1.0;
      k.seen.push_back(it);
    }
    for (const auto& f : r.facts) k.facts.push_back(f.str());
    for (auto& f : k.facts) k.fact_ptrs.push_back(s(f));
    const std::uint8_t outcome = outcome_of(r.failure);
    return std::pair{status_of(r.failure), Perceive::Fill([&k, outcome](auto& res) {
                       res.result.outcome.value = outcome;
                       res.result.detail = s(k.detail);
                       res.result.location = s(k.location);
                       res.result.seen._length = res.result.seen._maximum =
                           static_cast<std::uint32_t>(k.seen.size());
                       res.result.seen._buffer = k.seen.data();
                       res.result.facts._length = res.result.facts._maximum =
                           static_cast<std::uint32_t>(k.fact_ptrs.size());
                       res.result.facts._buffer = k.fact_ptrs.data();
                       res.result.kind = s(k.kind);
                     })};
  });

  using Manipulate = ActionServer<situate_msgs_action_dds__Manipulate_SendGoal_Request_,
                                  situate_msgs_action_dds__Manipulate_SendGoal_Response_,
                                  situate_msgs_action_dds__Manipulate_GetResult_Request_,
                                  situate_msgs_action_dds__Manipulate_GetResult_Response_>;
  Manipulate manipulate(p, pub, sub, ns, "manipulate", [&](const auto& q) -> Manipulate::Done {
    const std::string item = q.goal.item ? q.goal.item : "";
    const RobotResult r = q.goal.action == 0 ? world.grasp(item) : world.release(item);
    std::cout << (q.goal.action == 0 ? "grasp " : "release ") << item << ": "
              << (r.ok() ? "done" : r.detail) << std::endl;
    Kept& k = manipulated;
    k = Kept{};
    k.detail = r.detail;
    k.arm = r.arm;
    k.kind = outcome_of(r.failure) == 5 ? r.failure.name() : "";
    const std::uint8_t outcome = outcome_of(r.failure);
    return std::pair{status_of(r.failure), Manipulate::Fill([&k, outcome](auto& res) {
                       res.result.outcome.value = outcome;
                       res.result.detail = s(k.detail);
                       res.result.arm = s(k.arm);
                       res.result.kind = s(k.kind);
                     })};
  });

  using Skill = ActionServer<situate_msgs_action_dds__Skill_SendGoal_Request_,
                             situate_msgs_action_dds__Skill_SendGoal_Response_,
                             situate_msgs_action_dds__Skill_GetResult_Request_,
                             situate_msgs_action_dds__Skill_GetResult_Response_>;
  Skill skill(p, pub, sub, ns, "skill", [&](const auto&) -> Skill::Done {
    Kept& k = skilled;
    k = Kept{};
    k.detail = "this robot has no skills of a domain";
    return std::pair{kAborted, Skill::Fill([&k](auto& res) {
                       res.result.outcome.value = 5;
                       res.result.detail = s(k.detail);
                       res.result.observed._length = 0;
                       res.result.kind = s(k.kind);
                     })};
  });

  In<std_msgs_msg_dds__String_> say(p, sub, "rt" + ns + "/speech/say", ros_default());
  In<hri_msgs_msg_dds__Expression_> face(p, sub, "rt" + ns + "/robot_face/expression",
                                         ros_default());
  In<situate_msgs_msg_dds__SafetyCommand_> safety(p, sub, "rt" + ns + "/emergency_stop",
                                                  ros_latched());
  Out<situate_msgs_msg_dds__SpeechIn_> heard(p, pub, "rt" + ns + "/speech/heard", ros_default());
  Out<situate_msgs_msg_dds__RobotStatus_> status(p, pub, "rt" + ns + "/robot_status",
                                                 ros_latched());
  Out<diagnostic_msgs_msg_dds__DiagnosticArray_> diagnostics(p, pub, "rt" + ns + "/diagnostics",
                                                             ros_default());

  auto publish_status = [&] {
    std::vector<std::string> held;
    const auto holding = world.holding();  // a copy: the truth is read under its lock
    for (const auto& arm : domain->robot.arms) {
      const auto it = holding.find(arm);
      held.push_back(it == holding.end() ? "" : it->second);
    }
    std::vector<situate_msgs_msg_dds__ArmState_> arms;
    for (std::size_t i = 0; i < held.size(); ++i)
      arms.push_back({s(domain->robot.arms[i]), s(held[i])});
    const std::string& at = world.robot_at();
    const std::string empty;
    situate_msgs_msg_dds__RobotStatus_ st{};
    st.robot = s(robot);
    st.at = s(at);
    st.arms._length = st.arms._maximum = static_cast<std::uint32_t>(arms.size());
    st.arms._buffer = arms.data();
    st.state = s(std::string("idle"));
    st.destination = s(empty);
    st.reactive = s(empty);
    st.reactive_detail = s(empty);
    status.writer.write(st);
  };
  publish_status();

  std::uint64_t beat = 0, utterance = 0;
  auto next_beat = std::chrono::steady_clock::now();
  std::cout << "ready" << std::endl;
  while (!stop.load()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_beat) {
      const std::string seq = std::to_string(++beat), period = "100";
      diagnostic_msgs_msg_dds__KeyValue_ kv[2] = {{s(std::string("seq")), s(seq)},
                                                  {s(std::string("period_ms")), s(period)}};
      diagnostic_msgs_msg_dds__DiagnosticStatus_ st{};
      const std::string name = "heartbeat", message = "alive", frame;
      st.name = s(name);
      st.message = s(message);
      st.hardware_id = s(robot);
      st.values._length = st.values._maximum = 2;
      st.values._buffer = kv;
      diagnostic_msgs_msg_dds__DiagnosticArray_ d{};
      d.header.frame_id = s(frame);
      d.status._length = d.status._maximum = 1;
      d.status._buffer = &st;
      diagnostics.writer.write(d);
      next_beat = now + std::chrono::milliseconds(100);
    }
    const std::string before = world.robot_at();
    const auto held = world.holding();
    nav.spin();
    perceive.spin();
    manipulate.spin();
    skill.spin();
    say.reader.take_each([&](const std_msgs_msg_dds__String_& m) {
      world.say(m.data ? m.data : "");
      std::cout << "say: " << (m.data ? m.data : "") << std::endl;
    });
    face.reader.take_each([&](const hri_msgs_msg_dds__Expression_& e) {
      const std::string expression = e.expression ? e.expression : "";
      const auto it = kExpressions.find(expression);
      world.face(it == kExpressions.end() ? Emotion::kNeutral : it->second, e.arousal);
      std::cout << "face: " << expression << std::endl;
    });
    safety.reader.take_each([](const situate_msgs_msg_dds__SafetyCommand_&) {});
    for (ListenResult h = world.listen(); h.heard; h = world.listen()) {
      const std::string meaning = h.event.content.str(), order = h.event.order_id.str();
      situate_msgs_msg_dds__SpeechIn_ in{++utterance, s(meaning), s(meaning), s(order), 1.0};
      heard.writer.write(in);
    }
    if (world.robot_at() != before || world.holding() != held) publish_status();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::cout << "goals " << goals << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--world")
      a.world = v;
    else if (k == "--domain")
      a.domain = v;
    else if (k == "--dds-domain")
      a.dds_domain = std::stoi(v);
    else if (k == "--namespace")
      a.ns = v;
    else if (k == "--ros2-distro" && parse_ros2_distro(v))
      a.distro = *parse_ros2_distro(v);
    else {
      std::cerr << "usage: situate-test-ros2-peer --world FILE --domain FILE --dds-domain N "
                   "--namespace /NAME [--ros2-distro humble|iron|jazzy]\n";
      return 2;
    }
  }
  if (a.world.empty() || a.domain.empty()) {
    std::cerr << "--world and --domain are required\n";
    return 2;
  }
  const std::atomic<bool>& stop = stop_on_signals();
  try {
    switch (a.distro) {
      case Ros2Distro::kHumble:
        return run<Ros2Distro::kHumble>(a, stop);
      case Ros2Distro::kIron:
        return run<Ros2Distro::kIron>(a, stop);
      case Ros2Distro::kJazzy:
        break;
    }
    return run<Ros2Distro::kJazzy>(a, stop);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
