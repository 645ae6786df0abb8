#pragma once
// The commander's end of a ROS 2 action (robot/dds/ros2/ros2_profile.cpp), as an rclcpp action
// client runs it: a command is sent as a goal (send_goal); once the goal is accepted its result is
// asked for (get_result), and it comes back as Situate's result; a goal rejected ends there, with a
// result of the action's (A::rejected). A command the commander gives up on is cancelled
// (cancel_goal), and its result is no longer awaited. A server cannot cancel a goal it has not
// accepted yet, so a goal given up before its acceptance is watched for (on a thread of the
// client's, every 20 ms, while there is one, for at most kWatchFor): accepted late, it is
// cancelled at once, and the robot does not go on with it untracked. The endpoints are
// ros2_action_ends.hpp's, the conversions the action's (ros2_actions.hpp).
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/ros2/ros2_action_ends.hpp"
#include "robot/dds/ros2/ros2_node.hpp"

namespace situate::dds::ros2 {

template <class A>
class ActionClient : public Outbox<typename A::Command>, public Inbox<typename A::Outcome> {
 public:
  using Command = typename A::Command;
  using Outcome = typename A::Outcome;
  using Each = typename Inbox<Outcome>::Each;

  // A request's header carries its writer's instance handle, as rmw_cyclonedds_cpp's, and a
  // reply is taken only when it carries the same.
  ActionClient(NodePtr n, const std::string& action)
      : node_(std::move(n)),
        ends_(*node_, action),
        send_goal_guid_(instance_handle(ends_.send_goal.requests.writer.get())),
        get_result_guid_(instance_handle(ends_.get_result.requests.writer.get())),
        cancel_guid_(instance_handle(ends_.cancel_goal.requests.writer.get())),
        salt_(random_u64()) {}

  ~ActionClient() override {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    wake_.notify_all();
    if (watcher_.joinable()) watcher_.join();
  }
  ActionClient(const ActionClient&) = delete;
  ActionClient& operator=(const ActionClient&) = delete;

  dds_return_t write(const Command& c) override {
    std::lock_guard lock(mu_);
    auto q = request<typename A::SendGoalRequest>(send_goal_guid_);
    q.goal_id = uuid_of(c.command_id, salt_);
    A::fill_goal(c, q);
    const dds_return_t rc = ends_.send_goal.requests.writer.write(q);
    if (rc >= 0) sent_[q.sequence_number] = {c.command_id, q.goal_id};
    return rc;
  }
  bool matched() const override { return ends_.send_goal.matched() && ends_.get_result.matched(); }
  void give_up(std::uint64_t command_id) override {
    std::lock_guard lock(mu_);
    for (auto* pending : {&sent_, &asked_})
      for (auto it = pending->begin(); it != pending->end(); ++it)
        if (it->second.command_id == command_id) {
          cancel(it->second.uuid);  // in case it was accepted already
          if (pending == &sent_) watch_for_acceptance(it->first, it->second);
          pending->erase(it);
          return;
        }
  }

  std::size_t take_all(const Each& each) override {
    std::lock_guard lock(mu_);
    std::size_t n = take_send_goal_replies();
    std::deque<Reply> replies;
    replies.swap(replies_);
    for (const Reply& reply : replies) {
      const auto& r = reply.first;
      const dds_sample_info_t& info = reply.second;
      const auto g = answered(sent_, send_goal_guid_, r);
      if (!g) continue;
      if (!r.accepted) {
        A::rejected(g->command_id, [&](const Outcome& o) { each(o, info); });
        continue;
      }
      auto q = request<typename A::GetResultRequest>(get_result_guid_);
      q.goal_id = g->uuid;
      if (ends_.get_result.requests.writer.write(q) >= 0) asked_[q.sequence_number] = *g;
    }
    n += ends_.get_result.replies.reader.take_each(
        [&](const typename A::GetResultResponse& r, const dds_sample_info_t& info) {
          const auto g = answered(asked_, get_result_guid_, r);
          if (g) A::outcome(g->command_id, r, [&](const Outcome& o) { each(o, info); });
        });
    // Cancellations are asked for and forgotten (the result says how the goal ended); feedback
    // and status are read, as an rclcpp client does, and not needed.
    ends_.cancel_goal.replies.reader.take_each([](const CancelResponse&) {});
    ends_.feedback.reader.take_each([](const typename A::FeedbackMessage&) {});
    ends_.status.reader.take_each([](const GoalStatusArray&) {});
    return n;
  }
  std::vector<dds_entity_t> readers() const override {
    return {ends_.send_goal.replies.reader.get(), ends_.get_result.replies.reader.get()};
  }

 private:
  struct Goal {
    std::uint64_t command_id;
    Uuid uuid;
  };
  using Pending = std::map<std::int64_t, Goal>;  // by request's sequence number
  // A goal given up before its acceptance, and when.
  struct GivenUp {
    Goal goal{};
    std::chrono::steady_clock::time_point at;
  };
  // A server that never answers must not keep the watcher going, nor grow what it watches: a goal
  // is watched for kWatchFor at most, and only the last kGivenUpKept.
  static constexpr std::size_t kGivenUpKept = 64;
  static constexpr std::chrono::seconds kWatchFor{60};

  // A send_goal reply as taken (SendGoalResponse is plain data: no strings, no sequences).
  using Reply = std::pair<typename A::SendGoalResponse, dds_sample_info_t>;

  // Asks the server to cancel goal `uuid` (the reply is not awaited). Under mu_.
  void cancel(const Uuid& uuid) {
    auto q = request<CancelRequest>(cancel_guid_);
    q.goal_info.goal_id = uuid;
    ends_.cancel_goal.requests.writer.write(q);
  }
  // Takes the send_goal replies: one to a goal given up before its acceptance ends here (an
  // accepted one is cancelled); the others wait in replies_ for take_all. Under mu_.
  std::size_t take_send_goal_replies() {
    return ends_.send_goal.replies.reader.take_each(
        [&](const typename A::SendGoalResponse& r, const dds_sample_info_t& info) {
          const auto it = r.client_guid == send_goal_guid_ ? given_up_.find(r.sequence_number)
                                                           : given_up_.end();
          if (it == given_up_.end()) {
            replies_.emplace_back(r, info);
            return;
          }
          if (r.accepted) cancel(it->second.goal.uuid);
          given_up_.erase(it);
        });
  }
  // Watches for the acceptance of goal `g`, given up while it was awaited: the watcher thread
  // takes the send_goal replies until no goal given up is left unanswered. Under mu_.
  void watch_for_acceptance(std::int64_t seq, const Goal& g) {
    given_up_[seq] = {g, std::chrono::steady_clock::now()};
    while (given_up_.size() > kGivenUpKept) given_up_.erase(given_up_.begin());
    if (watching_) return;
    if (watcher_.joinable()) watcher_.join();  // it has ended: watching_ is false
    watching_ = true;
    watcher_ = std::thread([this] {
      std::unique_lock lock(mu_);
      while (!stop_ && !given_up_.empty()) {
        wake_.wait_for(lock, std::chrono::milliseconds(20));
        if (stop_) break;
        take_send_goal_replies();
        const auto now = std::chrono::steady_clock::now();
        std::erase_if(given_up_, [&](const auto& e) { return now - e.second.at > kWatchFor; });
      }
      watching_ = false;
    });
  }

  // A request of the service whose request writer is `guid`: its header, with the next sequence
  // number.
  template <class Request>
  Request request(std::uint64_t guid) {
    Request q{};
    q.client_guid = guid;
    q.sequence_number = ++seq_;
    return q;
  }
  // The goal of the request that reply `r` answers, taken out of `pending`: none when `r` is not
  // a reply to one of them (another client's, whose GUID is not `guid`; or one forgotten).
  template <class Reply>
  static std::optional<Goal> answered(Pending& pending, std::uint64_t guid, const Reply& r) {
    const auto it = r.client_guid == guid ? pending.find(r.sequence_number) : pending.end();
    if (it == pending.end()) return std::nullopt;
    const Goal g = it->second;
    pending.erase(it);
    return g;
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
  ActionEnds<End::kClient, A> ends_;
  std::uint64_t send_goal_guid_, get_result_guid_, cancel_guid_, salt_;
  std::int64_t seq_ = 0;
  Pending sent_, asked_;                      // awaiting acceptance, awaiting the result
  std::map<std::int64_t, GivenUp> given_up_;  // by send_goal sequence number
  std::deque<Reply> replies_;
  std::mutex mu_;
  std::condition_variable wake_;
  bool stop_ = false, watching_ = false;
  std::thread watcher_;
};

}  // namespace situate::dds::ros2
