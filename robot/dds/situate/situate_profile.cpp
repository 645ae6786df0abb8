// The situate profile: one topic per message, named and typed as schemas/robot.idl and
// robot/dds/core/wire.hpp say, with wire.hpp's QoS, every topic of a robot in the partition named
// after it.
#include <memory>

#include "robot/dds/core/endpoints.hpp"

namespace situate::dds {

namespace {

// The publisher and subscriber of the robot's partition, shared by its endpoints.
struct Partition {
  Publisher pub;
  Subscriber sub;
  Partition(const Participant& p, const std::string& robot)
      : pub(p, partition_qos(robot)), sub(p, partition_qos(robot)) {}
};

template <class T>
class TopicOutbox : public Outbox<T> {
 public:
  TopicOutbox(const EndpointPlace& where, const std::shared_ptr<Partition>& part, const char* name,
              const Qos& qos)
      : part_(part), topic_(where.participant, name, qos), writer_(part->pub, topic_, qos) {}
  dds_return_t write(const T& sample) override { return writer_.write(sample); }
  bool matched() const override { return writer_.matched() > 0; }

 private:
  std::shared_ptr<Partition> part_;
  Topic<T> topic_;
  Writer<T> writer_;
};

template <class T>
class TopicInbox : public Inbox<T> {
 public:
  TopicInbox(const EndpointPlace& where, const std::shared_ptr<Partition>& part, const char* name,
             const Qos& qos, const Listener* listener = nullptr)
      : part_(part),
        topic_(where.participant, name, qos),
        reader_(part->sub, topic_, qos, listener) {}
  std::size_t take_all(const typename Inbox<T>::Each& each) override {
    return reader_.take_each(each);
  }
  bool matched() const override { return reader_.matched() > 0; }
  std::vector<dds_entity_t> readers() const override { return {reader_.get()}; }

 private:
  std::shared_ptr<Partition> part_;
  Topic<T> topic_;
  Reader<T> reader_;
};

template <class T, class... A>
OutboxPtr<T> out(A&&... a) {
  return std::make_shared<TopicOutbox<T>>(std::forward<A>(a)...);
}
template <class T, class... A>
InboxPtr<T> in(A&&... a) {
  return std::make_shared<TopicInbox<T>>(std::forward<A>(a)...);
}

}  // namespace

CommanderEndpoints open_situate_commander(const EndpointPlace& w, const Listener& heartbeat,
                                          const Listener& status) {
  auto p = std::make_shared<Partition>(w.participant, w.robot);
  CommanderEndpoints e;
  e.navigation_goals =
      out<situate_wire_NavigationGoal>(w, p, topic::kNavigationGoal, command_qos());
  e.navigation_results =
      in<situate_wire_NavigationResult>(w, p, topic::kNavigationResult, result_qos());
  e.perception_requests =
      out<situate_wire_PerceptionRequest>(w, p, topic::kPerceptionRequest, command_qos());
  e.perception_results =
      in<situate_wire_PerceptionResult>(w, p, topic::kPerceptionResult, result_qos());
  e.manipulation_commands =
      out<situate_wire_ManipulationCommand>(w, p, topic::kManipulationCommand, command_qos());
  e.manipulation_results =
      in<situate_wire_ManipulationResult>(w, p, topic::kManipulationResult, result_qos());
  e.skill_commands = out<situate_wire_SkillCommand>(w, p, topic::kSkillCommand, command_qos());
  e.skill_results = in<situate_wire_SkillResult>(w, p, topic::kSkillResult, result_qos());
  e.faces = out<situate_wire_FaceCommand>(w, p, topic::kFace, command_qos());
  e.speech_out = out<situate_wire_SpeechOut>(w, p, topic::kSpeechOut, command_qos());
  e.acks = in<situate_wire_CommandAck>(w, p, topic::kAck, result_qos());
  e.speech_in = in<situate_wire_SpeechIn>(w, p, topic::kSpeechIn, speech_in_qos());
  e.heartbeats = in<situate_wire_Heartbeat>(w, p, topic::kHeartbeat, heartbeat_qos(), &heartbeat);
  e.status = in<situate_wire_RobotStatus>(w, p, topic::kStatus, status_qos(), &status);
  e.truth = in<situate_wire_SimTruth>(w, p, topic::kSimTruth, status_qos());
  e.safety = out<situate_wire_SafetyCommand>(w, p, topic::kSafety, safety_qos());
  return e;
}

RobotEndpoints open_situate_robot(const EndpointPlace& w) {
  auto p = std::make_shared<Partition>(w.participant, w.robot);
  RobotEndpoints e;
  e.navigation_goals = in<situate_wire_NavigationGoal>(w, p, topic::kNavigationGoal, command_qos());
  e.navigation_results =
      out<situate_wire_NavigationResult>(w, p, topic::kNavigationResult, result_qos());
  e.perception_requests =
      in<situate_wire_PerceptionRequest>(w, p, topic::kPerceptionRequest, command_qos());
  e.perception_results =
      out<situate_wire_PerceptionResult>(w, p, topic::kPerceptionResult, result_qos());
  e.manipulation_commands =
      in<situate_wire_ManipulationCommand>(w, p, topic::kManipulationCommand, command_qos());
  e.manipulation_results =
      out<situate_wire_ManipulationResult>(w, p, topic::kManipulationResult, result_qos());
  e.skill_commands = in<situate_wire_SkillCommand>(w, p, topic::kSkillCommand, command_qos());
  e.skill_results = out<situate_wire_SkillResult>(w, p, topic::kSkillResult, result_qos());
  e.faces = in<situate_wire_FaceCommand>(w, p, topic::kFace, command_qos());
  e.speech_out = in<situate_wire_SpeechOut>(w, p, topic::kSpeechOut, command_qos());
  e.acks = out<situate_wire_CommandAck>(w, p, topic::kAck, result_qos());
  e.speech_in = out<situate_wire_SpeechIn>(w, p, topic::kSpeechIn, speech_in_qos());
  e.heartbeats = out<situate_wire_Heartbeat>(w, p, topic::kHeartbeat, heartbeat_qos());
  e.status = out<situate_wire_RobotStatus>(w, p, topic::kStatus, status_qos());
  e.truth = out<situate_wire_SimTruth>(w, p, topic::kSimTruth, status_qos());
  e.safety = in<situate_wire_SafetyCommand>(w, p, topic::kSafety, safety_qos());
  e.control = in<situate_wire_SimControl>(w, p, topic::kSimControl, command_qos());
  return e;
}

CommanderEndpoints open_commander_endpoints(DdsProfile profile, const EndpointPlace& where,
                                            const Listener& heartbeat, const Listener& status) {
  return profile == DdsProfile::kRos2 ? open_ros2_commander(where, heartbeat, status)
                                      : open_situate_commander(where, heartbeat, status);
}

RobotEndpoints open_robot_endpoints(DdsProfile profile, const EndpointPlace& where) {
  return profile == DdsProfile::kRos2 ? open_ros2_robot(where) : open_situate_robot(where);
}

}  // namespace situate::dds
