#pragma once
// The robot's end of a ROS 2 action (robot/dds/ros2/ros2_profile.cpp), as an rclcpp action server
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

#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/ros2/ros2_action_ends.hpp"
#include "robot/dds/ros2/ros2_node.hpp"

namespace situate::dds::ros2 {

// As rmw_cyclonedds_cpp before it replies: waits (at most 100 ms) until `reply_writer` has
// matched the reply reader of the client whose request writer `request_writer` (from the
// request's sample info) is. A client that announces no id is taken to be there.
void await_client(dds_entity_t request_reader, dds_entity_t reply_writer,
                  dds_instance_handle_t request_writer);
// The same for a service of an action's server.
template <class Request, class Reply>
void await_client(const ServiceEnds<End::kServer, Request, Reply>& service,
                  dds_instance_handle_t request_writer) {
  await_client(service.requests.reader.get(), service.replies.writer.get(), request_writer);
}

template <class A>
class ActionServer : public Inbox<typename A::Command>, public Outbox<typename A::Outcome> {
 public:
  using Command = typename A::Command;
  using Outcome = typename A::Outcome;
  using Each = typename Inbox<Command>::Each;

  // A reply waits (briefly) for the client's reply reader (await_client), as
  // rmw_cyclonedds_cpp's.
  ActionServer(NodePtr n, const std::string& action) : node_(std::move(n)), ends_(*node_, action) {}

  std::size_t take_all(const Each& each) override {
    std::lock_guard lock(mu_);
    bool changed = false;
    auto& send_goal = ends_.send_goal;
    std::size_t n = send_goal.requests.reader.take_each(
        [&](const typename A::SendGoalRequest& q, const dds_sample_info_t& info) {
          await_client(send_goal, info.publication_handle);
          // Answers the goal (accepted or rejected); returns the answer's stamp.
          const auto answer = [&](bool accepted) {
            auto r = reply_to<typename A::SendGoalResponse>(q);
            r.accepted = accepted;
            r.stamp = ros_now();
            send_goal.replies.writer.write(r);
            return r.stamp;
          };
          const bool accept = A::command(q, *node_, [&](const Command& c) {
            const RosTime accepted_at = answer(true);
            goals_[command_id_of(q.goal_id)] = {q.goal_id, accepted_at, kStatusExecuting, {}, {}};
            each(c, info);
          });
          if (!accept) answer(false);
          changed = true;
        });
    n += ends_.get_result.requests.reader.take_each(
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
    auto& cancel = ends_.cancel_goal;
    n += cancel.requests.reader.take_each(
        [&](const CancelRequest& q, const dds_sample_info_t& info) {
          await_client(cancel, info.publication_handle);
          auto r = reply_to<CancelResponse>(q);
          r.return_code = kCancelRejected;
          cancel.replies.writer.write(r);
        });
    if (changed) publish_status();
    return n;
  }
  bool matched() const override { return ends_.send_goal.matched() && ends_.get_result.matched(); }
  std::vector<dds_entity_t> readers() const override {
    return {ends_.send_goal.requests.reader.get(), ends_.get_result.requests.reader.get(),
            ends_.cancel_goal.requests.reader.get()};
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

  dds_return_t reply(const Goal& g, const Asked& asked) {
    await_client(ends_.get_result, asked.writer);
    return g.reply(ends_.get_result.replies.writer, asked.guid, asked.seq);
  }

  void publish_status() {
    std::vector<action_msgs_msg_dds__GoalStatus_> list;
    for (const auto& [id, g] : goals_)
      list.push_back({{g.uuid, g.accepted_at}, static_cast<std::int8_t>(g.status)});
    GoalStatusArray a{};
    a.status_list._length = a.status_list._maximum = static_cast<std::uint32_t>(list.size());
    a.status_list._buffer = list.data();
    a.status_list._release = false;
    ends_.status.writer.write(a);
  }

  NodePtr node_;
  ActionEnds<End::kServer, A> ends_;
  std::map<std::uint64_t, Goal> goals_;  // by command id
  std::deque<std::uint64_t> finished_;
  std::mutex mu_;
};

}  // namespace situate::dds::ros2
