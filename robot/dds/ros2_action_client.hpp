#pragma once
// The commander's end of a ROS 2 action (robot/dds/ros2_profile.cpp), as an rclcpp action client
// runs it: a command is sent as a goal (send_goal); once the goal is accepted its result is asked
// for (get_result), and it comes back as Situate's result; a goal rejected ends there, with a
// result of the action's (A::rejected). A command the commander gives up on is cancelled
// (cancel_goal), and its result is no longer awaited. The endpoints are ros2_action_ends.hpp's,
// the conversions the action's (ros2_actions.hpp).
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <cstdint>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "robot/dds/endpoints.hpp"
#include "robot/dds/ros2_action_ends.hpp"
#include "robot/dds/ros2_node.hpp"

namespace situate::dds::ros2 {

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
  static std::uint64_t instance_handle(dds_entity_t e) {
    dds_instance_handle_t h = 0;
    dds_get_instance_handle(e, &h);
    return h;
  }
  static std::uint64_t random_u64() {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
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

}  // namespace situate::dds::ros2
