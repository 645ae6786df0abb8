#pragma once
// The ros2 profile's plain topics as outboxes and inboxes (robot/dds/core/endpoints.hpp): a Situate
// message written as a ROS message, or a ROS message taken as Situate's, by a conversion
// (ros2_topics.hpp); and the acks of what has no reply in ROS 2 (face, speech out), which the
// commander makes itself.
//
// Only robot/dds includes this header (it brings in the DDS C headers, as entity.hpp).
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/ros2/ros2_node.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"

namespace situate::dds::ros2 {

// A Situate message written as the ROS message R: `convert` builds it and writes it.
template <class T, class R>
class ConvertingOutbox : public Outbox<T> {
 public:
  using Convert = std::function<dds_return_t(const T&, const Writer<R>&)>;
  ConvertingOutbox(NodePtr n, const std::string& name, const Qos& qos, Convert c)
      : node_(std::move(n)), w_(*node_, name, qos), convert_(std::move(c)) {}
  dds_return_t write(const T& s) override { return convert_(s, w_.writer); }
  bool matched() const override { return w_.writer.matched() > 0; }

 private:
  NodePtr node_;
  RosWriter<R> w_;
  Convert convert_;
};

// A ROS message R taken as Situate's T: `convert` calls `each` on what R means (zero or more).
template <class T, class R>
class ConvertingInbox : public Inbox<T> {
 public:
  using Each = typename Inbox<T>::Each;
  using Convert = std::function<void(const R&, const dds_sample_info_t&, const Each&)>;
  ConvertingInbox(NodePtr n, const std::string& name, const Qos& qos, Convert c,
                  const Listener* listener = nullptr)
      : node_(std::move(n)), r_(*node_, name, qos, listener), convert_(std::move(c)) {}
  std::size_t take_all(const Each& each) override {
    return r_.reader.take_each(
        [&](const R& r, const dds_sample_info_t& info) { convert_(r, info, each); });
  }
  bool matched() const override { return r_.reader.matched() > 0; }
  std::vector<dds_entity_t> readers() const override { return {r_.reader.get()}; }

 private:
  NodePtr node_;
  RosReader<R> r_;
  Convert convert_;
};

// The outbox and inbox of the node's topic `name` (one of ros2::name's: in its namespace,
// remapped).
template <class T, class R>
std::shared_ptr<ConvertingOutbox<T, R>> out(const NodePtr& n, const char* name, const Qos& qos,
                                            typename ConvertingOutbox<T, R>::Convert c) {
  return std::make_shared<ConvertingOutbox<T, R>>(n, ros2::topic(n->names.resolve(name)), qos,
                                                  std::move(c));
}
template <class T, class R>
std::shared_ptr<ConvertingInbox<T, R>> in(const NodePtr& n, const char* name, const Qos& qos,
                                          typename ConvertingInbox<T, R>::Convert c,
                                          const Listener* listener = nullptr) {
  return std::make_shared<ConvertingInbox<T, R>>(n, ros2::topic(n->names.resolve(name)), qos,
                                                 std::move(c), listener);
}

// What has no reply in ROS 2 (face, speech out): the commander's outbox acknowledges each
// sample it wrote here, and the ack inbox hands the acks on at once.
class LocalAcks : public Inbox<situate_wire_CommandAck> {
 public:
  void ok(std::uint64_t command_id) {
    std::lock_guard lock(mu_);
    acks_.push_back(command_id);
  }
  std::size_t take_all(const Each& each) override {
    std::deque<std::uint64_t> taken;
    {
      std::lock_guard lock(mu_);
      taken.swap(acks_);
    }
    dds_sample_info_t info{};
    info.valid_data = true;
    info.source_timestamp = dds_time();
    for (const std::uint64_t id : taken) {
      situate_wire_CommandAck a{id, situate_wire_OUTCOME_OK, wire_str(""), wire_str("")};
      each(a, info);
    }
    return taken.size();
  }
  bool matched() const override { return true; }
  std::vector<dds_entity_t> readers() const override { return {}; }

 private:
  std::mutex mu_;
  std::deque<std::uint64_t> acks_;
};

// `write`, then the command it wrote acknowledged in `acks` (the commander's face and speech out).
template <class T, class R>
typename ConvertingOutbox<T, R>::Convert acknowledged(std::shared_ptr<LocalAcks> acks,
                                                      dds_return_t (*write)(const T&,
                                                                            const Writer<R>&)) {
  return [acks = std::move(acks), write](const T& s, const Writer<R>& w) {
    const dds_return_t rc = write(s, w);
    if (rc >= 0) acks->ok(s.command_id);
    return rc;
  };
}

// The robot's side of LocalAcks: nothing to write.
class NoAcks : public Outbox<situate_wire_CommandAck> {
 public:
  dds_return_t write(const situate_wire_CommandAck&) override { return DDS_RETCODE_OK; }
  bool matched() const override { return true; }
};

}  // namespace situate::dds::ros2
