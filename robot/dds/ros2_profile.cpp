// The ros2 profile (robot/dds/profile.hpp; names, types and QoS in ros2_wire.hpp): Situate's
// messages converted to and from ROS 2 interfaces.
//   navigation goal/result       Nav2's NavigateToPose action (the goal a PoseStamped in "map")
//   perception, grasp/release,   situate_msgs' Perceive, Manipulate and Skill actions
//   a domain's skill
//   face                         hri_msgs/Expression (expression: the emotion's name, arousal:
//                                its intensity)
//   speech out                   std_msgs/String
//   speech in                    situate_msgs/SpeechIn
//   heartbeat                    diagnostic_msgs/DiagnosticArray (ros2::kHeartbeatStatus)
//   status, emergency stop,      situate_msgs/RobotStatus, SafetyCommand, SimControl, SimTruth
//   sim control and truth
// A command's id travels in its goal's UUID (the first 8 bytes, little endian): the robot side
// hands it on as the command id, and the commander matches replies by request (the header's
// client GUID and sequence number), as an rclcpp action client does. Face and speech out are
// plain topics, with no reply in ROS 2: the commander acknowledges them itself once written.
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <iomanip>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "robot/dds/endpoints.hpp"
#include "robot/dds/ros2_action_ends.hpp"
#include "robot/dds/ros2_actions.hpp"
#include "robot/dds/ros2_node.hpp"
#include "robot/dds/ros2_topic_boxes.hpp"
#include "robot/dds/ros2_topics.hpp"
#include "robot/dds/ros2_wire.hpp"

namespace situate::dds {

namespace {

using namespace ros2;

std::uint64_t random_u64() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

// rmw_cyclonedds_cpp's id of a service or a client (get_unique_csid, csid_to_string): the
// participant's GUID prefix and a counter (big endian), in hex, "a1.2.f3...". A client's request
// writer and reply reader carry "clientid=<id>;" in their USER_DATA, a service's request reader
// and reply writer "serviceid=<id>;": a service then replies only once its reply writer has
// matched the reply reader of the client that asked.
std::string service_id(const Participant& p) {
  static std::atomic<std::uint32_t> counter{0};
  dds_guid_t guid{};
  dds_get_guid(p.get(), &guid);
  std::array<std::uint8_t, 16> id{};
  std::memcpy(id.data(), guid.v, 12);
  const std::uint32_t x = ++counter;
  for (int i = 0; i < 4; ++i) id[12 + i] = static_cast<std::uint8_t>(x >> (24 - 8 * i));
  std::ostringstream os;
  os << std::hex << std::setw(2) << static_cast<int>(id[0]);
  for (std::size_t i = 1; i < id.size(); ++i) os << "." << static_cast<int>(id[i]);
  return os.str();
}

// The value of `key` in a USER_DATA of "key=value;" pairs ("" when none).
std::string user_data_value(const dds_qos_t* qos, const std::string& key) {
  void* raw = nullptr;
  std::size_t size = 0;
  if (!qos || !dds_qget_userdata(qos, &raw, &size) || !raw) return "";
  const std::string data(static_cast<const char*>(raw), size);
  dds_free(raw);
  std::istringstream parts(data);
  for (std::string part; std::getline(parts, part, ';');)
    if (part.rfind(key + "=", 0) == 0) return part.substr(key.size() + 1);
  return "";
}

struct EndpointData {
  dds_builtintopic_endpoint_t* e;
  ~EndpointData() {
    if (!e) return;
    dds_delete_qos(e->qos);
    dds_free(e->topic_name);
    dds_free(e->type_name);
    dds_free(e);
  }
};

// As rmw_cyclonedds_cpp before it replies: waits (at most 100 ms) until `reply_writer` has
// matched the reply reader of the client whose request writer `request_writer` (from the
// request's sample info) is. A client that announces no id is taken to be there.
void await_client(dds_entity_t request_reader, dds_entity_t reply_writer,
                  dds_instance_handle_t request_writer) {
  const EndpointData w{dds_get_matched_publication_data(request_reader, request_writer)};
  if (!w.e) return;  // gone: the reply goes nowhere
  const std::string id = user_data_value(w.e->qos, "clientid");
  if (id.empty()) return;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  do {
    std::array<dds_instance_handle_t, 64> readers{};
    const dds_return_t n =
        dds_get_matched_subscriptions(reply_writer, readers.data(), readers.size());
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, readers.size()); ++i) {
      const EndpointData r{dds_get_matched_subscription_data(reply_writer, readers[i])};
      if (r.e && user_data_value(r.e->qos, "clientid") == id) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < until);
}

std::uint64_t instance_handle(dds_entity_t e) {
  dds_instance_handle_t h = 0;
  dds_get_instance_handle(e, &h);
  return h;
}

// ---- Actions ---------------------------------------------------------------------------------
// The traits A of an action are ros2_actions.hpp's.
struct ActionTopics {
  std::string send_goal, get_result, cancel, feedback, status;
  ActionTopics(const Node& n, const std::string& action) {
    send_goal = action_service(action, "send_goal");
    get_result = action_service(action, "get_result");
    cancel = action_service(action, "cancel_goal");
    feedback = action_topic(n.ns, action, "feedback");
    status = action_topic(n.ns, action, "status");
  }
};

template <class A>
class ActionClient : public Outbox<typename A::Command>, public Inbox<typename A::Outcome> {
 public:
  using Command = typename A::Command;
  using Outcome = typename A::Outcome;
  using Each = typename Inbox<Outcome>::Each;

  // Each of the action's three services is a client of its own, with its own id, as
  // rclcpp_action's; a request's header carries its writer's instance handle, as
  // rmw_cyclonedds_cpp's, and a reply is taken only when it carries the same.
  ActionClient(NodePtr n, const std::string& action)
      : node_(std::move(n)),
        names_(*node_, action),
        send_goal_qos_(client_qos(*node_)),
        get_result_qos_(client_qos(*node_)),
        cancel_qos_(client_qos(*node_)),
        send_goal_(*node_, request_topic(node_->ns, names_.send_goal), send_goal_qos_),
        accepted_(*node_, reply_topic(node_->ns, names_.send_goal), send_goal_qos_),
        get_result_(*node_, request_topic(node_->ns, names_.get_result), get_result_qos_),
        results_(*node_, reply_topic(node_->ns, names_.get_result), get_result_qos_),
        cancel_(*node_, request_topic(node_->ns, names_.cancel), cancel_qos_),
        cancelled_(*node_, reply_topic(node_->ns, names_.cancel), cancel_qos_),
        feedback_(*node_, names_.feedback, default_qos()),
        status_(*node_, names_.status, latched_qos()),
        send_goal_guid_(instance_handle(send_goal_.writer.get())),
        get_result_guid_(instance_handle(get_result_.writer.get())),
        cancel_guid_(instance_handle(cancel_.writer.get())),
        salt_(random_u64()) {}

  dds_return_t write(const Command& c) override {
    std::lock_guard lock(mu_);
    typename A::SendGoalRequest q{};
    q.client_guid = send_goal_guid_;
    q.sequence_number = ++seq_;
    q.goal_id = uuid_of(c.command_id, salt_);
    A::fill_goal(c, q);
    const dds_return_t rc = send_goal_.writer.write(q);
    if (rc >= 0) sent_[q.sequence_number] = {c.command_id, q.goal_id};
    return rc;
  }
  bool matched() const override {
    return send_goal_.writer.matched() > 0 && accepted_.reader.matched() > 0 &&
           get_result_.writer.matched() > 0 && results_.reader.matched() > 0;
  }
  void give_up(std::uint64_t command_id) override {
    std::lock_guard lock(mu_);
    for (auto* pending : {&sent_, &asked_})
      for (auto it = pending->begin(); it != pending->end(); ++it)
        if (it->second.command_id == command_id) {
          action_msgs_srv_dds__CancelGoal_Request_ q{};
          q.client_guid = cancel_guid_;
          q.sequence_number = ++seq_;
          q.goal_info.goal_id = it->second.uuid;
          cancel_.writer.write(q);
          pending->erase(it);
          return;
        }
  }

  std::size_t take_all(const Each& each) override {
    std::lock_guard lock(mu_);
    std::size_t n = accepted_.reader.take_each(
        [&](const typename A::SendGoalResponse& r, const dds_sample_info_t& info) {
          const auto it =
              r.client_guid == send_goal_guid_ ? sent_.find(r.sequence_number) : sent_.end();
          if (it == sent_.end()) return;
          const Goal g = it->second;
          sent_.erase(it);
          if (!r.accepted) {
            A::rejected(g.command_id, [&](const Outcome& o) { each(o, info); });
            return;
          }
          typename A::GetResultRequest q{};
          q.client_guid = get_result_guid_;
          q.sequence_number = ++seq_;
          q.goal_id = g.uuid;
          if (get_result_.writer.write(q) >= 0) asked_[q.sequence_number] = g;
        });
    n += results_.reader.take_each(
        [&](const typename A::GetResultResponse& r, const dds_sample_info_t& info) {
          const auto it =
              r.client_guid == get_result_guid_ ? asked_.find(r.sequence_number) : asked_.end();
          if (it == asked_.end()) return;
          const Goal g = it->second;
          asked_.erase(it);
          A::outcome(g.command_id, r, [&](const Outcome& o) { each(o, info); });
        });
    // Cancellations are asked for and forgotten (the result says how the goal ended); feedback
    // and status are read, as an rclcpp client does, and not needed.
    cancelled_.reader.take_each([](const action_msgs_srv_dds__CancelGoal_Response_&) {});
    feedback_.reader.take_each([](const typename A::FeedbackMessage&) {});
    status_.reader.take_each([](const action_msgs_msg_dds__GoalStatusArray_&) {});
    return n;
  }
  std::vector<dds_entity_t> readers() const override {
    return {accepted_.reader.get(), results_.reader.get()};
  }

 private:
  struct Goal {
    std::uint64_t command_id;
    Uuid uuid;
  };
  static Qos client_qos(const Node& n) {
    return default_qos().user_data("clientid=" + service_id(n.participant) + ";");
  }

  NodePtr node_;
  ActionTopics names_;
  Qos send_goal_qos_, get_result_qos_, cancel_qos_;
  RosWriter<typename A::SendGoalRequest> send_goal_;
  RosReader<typename A::SendGoalResponse> accepted_;
  RosWriter<typename A::GetResultRequest> get_result_;
  RosReader<typename A::GetResultResponse> results_;
  RosWriter<action_msgs_srv_dds__CancelGoal_Request_> cancel_;
  RosReader<action_msgs_srv_dds__CancelGoal_Response_> cancelled_;
  RosReader<typename A::FeedbackMessage> feedback_;
  RosReader<action_msgs_msg_dds__GoalStatusArray_> status_;
  std::uint64_t send_goal_guid_, get_result_guid_, cancel_guid_, salt_;
  std::int64_t seq_ = 0;
  std::map<std::int64_t, Goal> sent_, asked_;  // by request: awaiting acceptance, the result
  std::mutex mu_;
};

template <class A>
class ActionServer : public Inbox<typename A::Command>, public Outbox<typename A::Outcome> {
 public:
  using Command = typename A::Command;
  using Outcome = typename A::Outcome;
  using Each = typename Inbox<Command>::Each;

  // Each of the three services has its own id, as rclcpp_action's; a reply waits (briefly) for
  // the client's reply reader (await_client), as rmw_cyclonedds_cpp's.
  ActionServer(NodePtr n, const std::string& action)
      : node_(std::move(n)),
        names_(*node_, action),
        send_goal_qos_(service_qos(*node_)),
        get_result_qos_(service_qos(*node_)),
        cancel_qos_(service_qos(*node_)),
        goals_in_(*node_, request_topic(node_->ns, names_.send_goal), send_goal_qos_),
        accept_(*node_, reply_topic(node_->ns, names_.send_goal), send_goal_qos_),
        asks_(*node_, request_topic(node_->ns, names_.get_result), get_result_qos_),
        results_(*node_, reply_topic(node_->ns, names_.get_result), get_result_qos_),
        cancels_(*node_, request_topic(node_->ns, names_.cancel), cancel_qos_),
        cancel_replies_(*node_, reply_topic(node_->ns, names_.cancel), cancel_qos_),
        feedback_(*node_, names_.feedback, default_qos()),
        status_(*node_, names_.status, latched_qos()) {}

  std::size_t take_all(const Each& each) override {
    std::lock_guard lock(mu_);
    bool changed = false;
    std::size_t n = goals_in_.reader.take_each(
        [&](const typename A::SendGoalRequest& q, const dds_sample_info_t& info) {
          await_client(goals_in_.reader.get(), accept_.writer.get(), info.publication_handle);
          const bool accept = A::command(q, *node_, [&](const Command& c) {
            typename A::SendGoalResponse r{};
            r.client_guid = q.client_guid;
            r.sequence_number = q.sequence_number;
            r.accepted = true;
            r.stamp = ros_now();
            accept_.writer.write(r);
            goals_[command_id_of(q.goal_id)] = {q.goal_id, r.stamp, kStatusExecuting, {}, {}};
            each(c, info);
          });
          if (!accept) {
            typename A::SendGoalResponse r{};
            r.client_guid = q.client_guid;
            r.sequence_number = q.sequence_number;
            r.accepted = false;
            r.stamp = ros_now();
            accept_.writer.write(r);
          }
          changed = true;
        });
    n += asks_.reader.take_each(
        [&](const typename A::GetResultRequest& q, const dds_sample_info_t& info) {
          const auto it = goals_.find(command_id_of(q.goal_id));
          if (it == goals_.end()) return;  // not a goal of ours
          const Asked asked{q.client_guid, q.sequence_number, info.publication_handle};
          if (it->second.reply)
            reply(it->second, asked);
          else
            it->second.waiting.push_back(asked);
        });
    // This robot does not cancel a command under way (a move ends by itself or by the emergency
    // stop); it says so.
    n += cancels_.reader.take_each([&](const action_msgs_srv_dds__CancelGoal_Request_& q,
                                       const dds_sample_info_t& info) {
      await_client(cancels_.reader.get(), cancel_replies_.writer.get(), info.publication_handle);
      action_msgs_srv_dds__CancelGoal_Response_ r{};
      r.client_guid = q.client_guid;
      r.sequence_number = q.sequence_number;
      r.return_code = kCancelRejected;
      cancel_replies_.writer.write(r);
    });
    if (changed) publish_status();
    return n;
  }
  bool matched() const override {
    return goals_in_.reader.matched() > 0 && accept_.writer.matched() > 0 &&
           asks_.reader.matched() > 0 && results_.writer.matched() > 0;
  }
  std::vector<dds_entity_t> readers() const override {
    return {goals_in_.reader.get(), asks_.reader.get(), cancels_.reader.get()};
  }

  dds_return_t write(const Outcome& o) override {
    std::lock_guard lock(mu_);
    const auto it = goals_.find(o.command_id);
    if (it == goals_.end()) return DDS_RETCODE_PRECONDITION_NOT_MET;
    it->second.status = A::status_of(o);
    it->second.reply = A::reply(o, it->second.status);
    dds_return_t rc = DDS_RETCODE_OK;
    for (const Asked& asked : it->second.waiting) rc = std::min(rc, reply(it->second, asked));
    it->second.waiting.clear();
    finished_.push_back(o.command_id);
    // A finished goal's result is kept for the last kKept goals, as a ROS 2 action server keeps
    // results for a while.
    while (finished_.size() > kKept) {
      goals_.erase(finished_.front());
      finished_.pop_front();
    }
    publish_status();
    return rc;
  }

 private:
  static constexpr std::size_t kKept = 64;
  // A get_result request: its header, and the instance handle of the writer that sent it.
  struct Asked {
    std::uint64_t guid;
    std::int64_t seq;
    dds_instance_handle_t writer;
  };
  struct Goal {
    Uuid uuid{};
    RosTime accepted_at{};
    int status = kStatusUnknown;
    ResultReply<typename A::GetResultResponse> reply;
    std::vector<Asked> waiting;  // get_result requests before the result
  };

  static Qos service_qos(const Node& n) {
    return default_qos().user_data("serviceid=" + service_id(n.participant) + ";");
  }
  dds_return_t reply(const Goal& g, const Asked& asked) {
    await_client(asks_.reader.get(), results_.writer.get(), asked.writer);
    return g.reply(results_.writer, asked.guid, asked.seq);
  }

  void publish_status() {
    std::vector<action_msgs_msg_dds__GoalStatus_> list;
    for (const auto& [id, g] : goals_)
      list.push_back({{g.uuid, g.accepted_at}, static_cast<std::int8_t>(g.status)});
    action_msgs_msg_dds__GoalStatusArray_ a{};
    a.status_list._length = a.status_list._maximum = static_cast<std::uint32_t>(list.size());
    a.status_list._buffer = list.data();
    a.status_list._release = false;
    status_.writer.write(a);
  }

  NodePtr node_;
  ActionTopics names_;
  Qos send_goal_qos_, get_result_qos_, cancel_qos_;
  RosReader<typename A::SendGoalRequest> goals_in_;
  RosWriter<typename A::SendGoalResponse> accept_;
  RosReader<typename A::GetResultRequest> asks_;
  RosWriter<typename A::GetResultResponse> results_;
  RosReader<action_msgs_srv_dds__CancelGoal_Request_> cancels_;
  RosWriter<action_msgs_srv_dds__CancelGoal_Response_> cancel_replies_;
  RosWriter<typename A::FeedbackMessage> feedback_;
  RosWriter<action_msgs_msg_dds__GoalStatusArray_> status_;
  std::map<std::uint64_t, Goal> goals_;  // by command id
  std::deque<std::uint64_t> finished_;
  std::mutex mu_;
};

}  // namespace

CommanderEndpoints open_ros2_commander(const EndpointPlace& where, const Listener& heartbeat,
                                       const Listener& status) {
  auto n = std::make_shared<Node>(where);
  CommanderEndpoints e;
  auto nav = std::make_shared<ActionClient<Navigation>>(n, name::kNavigateToPose);
  e.navigation_goals = nav;
  e.navigation_results = nav;
  auto perceive = std::make_shared<ActionClient<Perception>>(n, name::kPerceive);
  e.perception_requests = perceive;
  e.perception_results = perceive;
  auto manipulate = std::make_shared<ActionClient<Manipulation>>(n, name::kManipulate);
  e.manipulation_commands = manipulate;
  e.manipulation_results = manipulate;
  auto skill = std::make_shared<ActionClient<Skill>>(n, name::kSkill);
  e.skill_commands = skill;
  e.skill_results = skill;
  auto acks = std::make_shared<LocalAcks>();
  e.acks = acks;
  e.faces = out<situate_wire_FaceCommand, Expression>(n, name::kFace, default_qos(),
                                                      acknowledged(acks, write_face));
  e.speech_out = out<situate_wire_SpeechOut, RosString>(n, name::kSay, default_qos(),
                                                        acknowledged(acks, write_speech_out));
  e.speech_in = in<situate_wire_SpeechIn, RosSpeechIn>(
      n, name::kHeard, Qos().reliable().volatile_durability().keep_last(64), take_speech_in);
  e.heartbeats = in<situate_wire_Heartbeat, Diagnostics>(n, name::kDiagnostics, sensor_reader_qos(),
                                                         take_heartbeat, &heartbeat);
  e.status = in<situate_wire_RobotStatus, RosStatus>(n, name::kStatus, latched_qos(), take_status,
                                                     &status);
  e.truth = in<situate_wire_SimTruth, RosTruth>(n, name::kSimTruth, latched_qos(), take_truth);
  e.safety =
      out<situate_wire_SafetyCommand, RosSafety>(n, name::kSafety, latched_qos(), write_safety);
  return e;
}

RobotEndpoints open_ros2_robot(const EndpointPlace& where) {
  auto n = std::make_shared<Node>(where);
  RobotEndpoints e;
  auto nav = std::make_shared<ActionServer<Navigation>>(n, name::kNavigateToPose);
  e.navigation_goals = nav;
  e.navigation_results = nav;
  auto perceive = std::make_shared<ActionServer<Perception>>(n, name::kPerceive);
  e.perception_requests = perceive;
  e.perception_results = perceive;
  auto manipulate = std::make_shared<ActionServer<Manipulation>>(n, name::kManipulate);
  e.manipulation_commands = manipulate;
  e.manipulation_results = manipulate;
  auto skill = std::make_shared<ActionServer<Skill>>(n, name::kSkill);
  e.skill_commands = skill;
  e.skill_results = skill;
  e.acks = std::make_shared<NoAcks>();
  e.faces = in<situate_wire_FaceCommand, Expression>(n, name::kFace, default_qos(), take_face);
  e.speech_out =
      in<situate_wire_SpeechOut, RosString>(n, name::kSay, default_qos(), take_speech_out);
  e.speech_in =
      out<situate_wire_SpeechIn, RosSpeechIn>(n, name::kHeard, default_qos(), write_speech_in);
  e.heartbeats = out<situate_wire_Heartbeat, Diagnostics>(n, name::kDiagnostics, default_qos(),
                                                          write_heartbeat);
  e.status =
      out<situate_wire_RobotStatus, RosStatus>(n, name::kStatus, latched_qos(), write_status);
  e.truth = out<situate_wire_SimTruth, RosTruth>(n, name::kSimTruth, latched_qos(), write_truth);
  e.safety =
      in<situate_wire_SafetyCommand, RosSafety>(n, name::kSafety, latched_qos(), take_safety);
  e.control =
      in<situate_wire_SimControl, RosControl>(n, name::kSimControl, default_qos(), take_control);
  return e;
}

}  // namespace situate::dds
