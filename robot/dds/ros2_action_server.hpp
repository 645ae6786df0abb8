#pragma once
// The robot's end of a ROS 2 action (robot/dds/ros2_profile.cpp), as an rclcpp action server
// runs it: a goal (send_goal) that the action takes as a command (A::command) is accepted and
// handed on, one it does not is rejected; a result written for the command is the goal's result,
// for get_result requests before it and after it (kept for the last kKept goals), and the goals'
// states go on the status topic. It cancels nothing (cancel_goal is answered "rejected"). The
// endpoints are ros2_action_ends.hpp's, the conversions the action's (ros2_actions.hpp).
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "robot/dds/endpoints.hpp"
#include "robot/dds/ros2_action_ends.hpp"
#include "robot/dds/ros2_node.hpp"

namespace situate::dds::ros2 {

// As rmw_cyclonedds_cpp before it replies: waits (at most 100 ms) until `reply_writer` has
// matched the reply reader of the client whose request writer `request_writer` (from the
// request's sample info) is. A client that announces no id is taken to be there.
void await_client(dds_entity_t request_reader, dds_entity_t reply_writer,
                  dds_instance_handle_t request_writer);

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

}  // namespace situate::dds::ros2
