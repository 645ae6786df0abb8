#include "robot/dds/sim_node.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "robot/dds/loopback.hpp"
#include "robot/dds/wire.hpp"
#include "robot/specification.hpp"

namespace situate::dds {

namespace {

// The robot's side of every topic.
struct RobotSide {
  Participant participant;
  Publisher pub;
  Subscriber sub;
  Topic<situate_wire_NavigationGoal> t_goal;
  Topic<situate_wire_NavigationResult> t_nav_res;
  Topic<situate_wire_PerceptionRequest> t_perc;
  Topic<situate_wire_PerceptionResult> t_perc_res;
  Topic<situate_wire_ManipulationCommand> t_manip;
  Topic<situate_wire_ManipulationResult> t_manip_res;
  Topic<situate_wire_FaceCommand> t_face;
  Topic<situate_wire_SpeechOut> t_speech_out;
  Topic<situate_wire_CommandAck> t_ack;
  Topic<situate_wire_SpeechIn> t_speech_in;
  Topic<situate_wire_RobotStatus> t_status;
  Topic<situate_wire_Heartbeat> t_heartbeat;
  Topic<situate_wire_SimControl> t_control;
  Topic<situate_wire_SimTruth> t_truth;
  Reader<situate_wire_NavigationGoal> goals;
  Reader<situate_wire_PerceptionRequest> perception;
  Reader<situate_wire_ManipulationCommand> manipulation;
  Reader<situate_wire_FaceCommand> faces;
  Reader<situate_wire_SpeechOut> speech_out;
  Reader<situate_wire_SimControl> control;
  Writer<situate_wire_NavigationResult> nav_results;
  Writer<situate_wire_PerceptionResult> perception_results;
  Writer<situate_wire_ManipulationResult> manipulation_results;
  Writer<situate_wire_CommandAck> acks;
  Writer<situate_wire_SpeechIn> speech_in;
  Writer<situate_wire_RobotStatus> status;
  Writer<situate_wire_Heartbeat> heartbeat;
  Writer<situate_wire_SimTruth> truth;
  Entity waitset;

  RobotSide(std::uint32_t domain, const std::string& partition)
      : participant(static_cast<dds_domainid_t>(domain)),
        pub(participant, partition_qos(partition)),
        sub(participant, partition_qos(partition)),
        t_goal(participant, topic::kNavigationGoal, command_qos()),
        t_nav_res(participant, topic::kNavigationResult, result_qos()),
        t_perc(participant, topic::kPerceptionRequest, command_qos()),
        t_perc_res(participant, topic::kPerceptionResult, result_qos()),
        t_manip(participant, topic::kManipulationCommand, command_qos()),
        t_manip_res(participant, topic::kManipulationResult, result_qos()),
        t_face(participant, topic::kFace, command_qos()),
        t_speech_out(participant, topic::kSpeechOut, command_qos()),
        t_ack(participant, topic::kAck, result_qos()),
        t_speech_in(participant, topic::kSpeechIn, speech_in_qos()),
        t_status(participant, topic::kStatus, status_qos()),
        t_heartbeat(participant, topic::kHeartbeat, heartbeat_qos()),
        t_control(participant, topic::kSimControl, command_qos()),
        t_truth(participant, topic::kSimTruth, status_qos()),
        goals(sub, t_goal, command_qos()),
        perception(sub, t_perc, command_qos()),
        manipulation(sub, t_manip, command_qos()),
        faces(sub, t_face, command_qos()),
        speech_out(sub, t_speech_out, command_qos()),
        control(sub, t_control, command_qos()),
        nav_results(pub, t_nav_res, result_qos()),
        perception_results(pub, t_perc_res, result_qos()),
        manipulation_results(pub, t_manip_res, result_qos()),
        acks(pub, t_ack, result_qos()),
        speech_in(pub, t_speech_in, speech_in_qos()),
        status(pub, t_status, status_qos()),
        heartbeat(pub, t_heartbeat, heartbeat_qos()),
        truth(pub, t_truth, status_qos()),
        waitset(dds_create_waitset(participant.get()), "create waitset") {
    // Wake on data on any command reader; each reader is its own status condition.
    for (dds_entity_t r : {goals.get(), perception.get(), manipulation.get(), faces.get(),
                           speech_out.get(), control.get()}) {
      check(dds_set_status_mask(r, DDS_DATA_AVAILABLE_STATUS), "status mask");
      check(dds_waitset_attach(waitset.get(), r, r), "attach reader");
    }
  }
};

class Simulator {
 public:
  Simulator(RobotSide& dds, sim::SimWorld& world, const Domain& domain, std::string name)
      : dds_(dds), world_(world), domain_(domain), name_(std::move(name)) {}

  void publish_status(const std::string& state) {
    std::vector<situate_wire_ArmState> arms;
    std::vector<std::string> held;
    held.reserve(domain_.robot.arms.size());
    for (const auto& a : domain_.robot.arms) {
      auto it = world_.holding().find(a);
      held.push_back(it == world_.holding().end() ? "" : it->second);
    }
    for (std::size_t i = 0; i < domain_.robot.arms.size(); ++i)
      arms.push_back({wire_str(domain_.robot.arms[i]), wire_str(held[i])});
    situate_wire_RobotStatus s{};
    s.robot = wire_str(name_);
    s.at = wire_str(world_.robot_at());
    s.arms._length = s.arms._maximum = static_cast<std::uint32_t>(arms.size());
    s.arms._buffer = arms.data();
    s.arms._release = false;
    s.state = wire_str(state);
    dds_.status.write(s);
    publish_truth();
  }

  // The true contents of every location, after every command (only a simulator can).
  void publish_truth() {
    nlohmann::json contents = nlohmann::json::object();
    for (const auto& l : domain_.locations) contents[l.id] = world_.contents(l.id);
    const std::string text = contents.dump();
    situate_wire_SimTruth t{wire_str(name_), wire_str(text)};
    dds_.truth.write(t);
  }

  // Executes every waiting command; true when any was executed.
  bool step() {
    bool any = false;
    dds_.goals.take_each([&](const situate_wire_NavigationGoal& g) {
      // A goal pose that is not where the place is on our map: refuse rather than drive off.
      const std::string to = from_wire(g.location);
      const auto mine = place_pose(domain_, to);
      const bool posed = g.pose.x != 0.0 || g.pose.y != 0.0 || g.pose.theta != 0.0;
      const RobotResult r =
          posed && mine && (std::hypot(g.pose.x - mine->x, g.pose.y - mine->y) > 0.01)
              ? RobotResult{FailureKind::kNavigationFailed,
                            "the goal pose (" + std::to_string(g.pose.x) + ", " + std::to_string(g.pose.y) +
                                ") is not where " + to + " is on the map",
                            ""}
              : world_.move(to);
      const std::string at = world_.robot_at();
      situate_wire_NavigationResult out{g.command_id, to_wire(r.failure), wire_str(r.detail),
                                        wire_str(at)};
      dds_.nav_results.write(out);
      any = true;
    });
    dds_.perception.take_each([&](const situate_wire_PerceptionRequest& q) {
      const SearchResult r = world_.search(from_wire(q.item));
      std::vector<situate_wire_SeenItem> seen;
      const std::string at = world_.robot_at();
      const PlacePose here = place_pose(domain_, at).value_or(PlacePose{});
      for (std::size_t i = 0; i < r.seen.size(); ++i) {
        const PlacePose p = seen_pose(here, i, r.seen.size());
        double confidence = 1.0;  // the recognizer's, when it saw the item through the camera
        for (const auto& rec : world_.recognized())
          if (rec.item == r.seen[i]) confidence = rec.confidence;
        seen.push_back({wire_str(r.seen[i]), confidence, {p.x, p.y, p.theta}});
      }
      situate_wire_PerceptionResult out{};
      out.command_id = q.command_id;
      out.outcome = to_wire(r.failure);
      out.detail = wire_str(r.detail);
      out.location = wire_str(at);
      out.seen._length = out.seen._maximum = static_cast<std::uint32_t>(seen.size());
      out.seen._buffer = seen.data();
      out.seen._release = false;
      dds_.perception_results.write(out);
      any = true;
    });
    dds_.manipulation.take_each([&](const situate_wire_ManipulationCommand& m) {
      const std::string item = from_wire(m.item);
      const RobotResult r =
          m.action == situate_wire_MANIPULATION_GRASP ? world_.grasp(item) : world_.release(item);
      situate_wire_ManipulationResult out{m.command_id, m.action, to_wire(r.failure),
                                          wire_str(r.detail), wire_str(r.arm)};
      dds_.manipulation_results.write(out);
      any = true;
    });
    dds_.faces.take_each([&](const situate_wire_FaceCommand& f) {
      const RobotResult r = world_.face(from_wire(f.emotion), f.intensity);
      situate_wire_CommandAck out{f.command_id, to_wire(r.failure), wire_str(r.detail)};
      dds_.acks.write(out);
    });
    dds_.speech_out.take_each([&](const situate_wire_SpeechOut& s) {
      const RobotResult r = world_.say(from_wire(s.text));
      situate_wire_CommandAck out{s.command_id, to_wire(r.failure), wire_str(r.detail)};
      dds_.acks.write(out);
    });
    dds_.control.take_each([&](const situate_wire_SimControl& c) { control(c); });
    // What people said reaches the dialogue manager as speech in.
    for (ListenResult h = world_.listen(); h.heard; h = world_.listen()) {
      const std::string meaning = h.event.content.str();
      situate_wire_SpeechIn out{next_utterance_++, wire_str(meaning), wire_str(meaning),
                                wire_str(h.event.order_id), 1.0};
      dds_.speech_in.write(out);
    }
    return any;
  }

 private:
  void control(const situate_wire_SimControl& c) {
    const std::string verb = from_wire(c.verb), arg = from_wire(c.arg), arg2 = from_wire(c.arg2),
                      arg3 = from_wire(c.arg3);
    if (verb == "hear") {
      auto t = parse_term(arg);
      if (!t) {
        std::cerr << "situate-sim: control hear: " << t.error().str() << "\n";
        return;
      }
      world_.hear(std::move(t).value(), arg2);
    } else if (verb == "put") {
      if (!domain_.item(arg) || !domain_.location(arg2)) {
        std::cerr << "situate-sim: control put: unknown item or place '" << arg << "', '" << arg2
                  << "'\n";
        return;
      }
      world_.put(arg, arg2);
    } else if (verb == "inject") {
      auto kind = parse_failure_kind(arg2);
      if (!kind || c.times <= 0) {
        std::cerr << "situate-sim: control inject: bad kind '" << arg2 << "' or count\n";
        return;
      }
      world_.inject(arg, *kind, c.times, arg3);
    } else {
      std::cerr << "situate-sim: control: unknown verb '" << verb << "'\n";
    }
  }

  RobotSide& dds_;
  sim::SimWorld& world_;
  const Domain& domain_;
  std::string name_;
  std::uint64_t next_utterance_ = 1;
};

}  // namespace

struct SimNode::Impl {
  RobotSide side;
  Simulator sim;
  Impl(sim::SimWorld& world, const Domain& domain, std::uint32_t dds_domain,
       const std::string& robot)
      : side(dds_domain, robot), sim(side, world, domain, robot) {}
};

SimNode::SimNode(sim::SimWorld& world, const Domain& domain, std::uint32_t dds_domain,
                 std::string robot) {
  if (ensure_loopback_config().empty())
    throw std::runtime_error(
        "no DDS configuration: CYCLONEDDS_URI is unset and deploy/cyclonedds-loopback.xml was not "
        "found");
  impl_ = std::make_unique<Impl>(world, domain, dds_domain, robot);
  impl_->sim.publish_status("idle");
  beat_ = std::thread([this, robot] {
    std::uint64_t seq = 0;
    while (!stop_.load()) {
      const auto now = std::chrono::steady_clock::now();
      if (beating_.load()) {
        situate_wire_Heartbeat h{
            wire_str(robot), ++seq,
            std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count(),
            static_cast<std::uint32_t>(kHeartbeatPeriod.count())};
        impl_->side.heartbeat.write(h);
      }
      std::this_thread::sleep_until(now + kHeartbeatPeriod);
    }
  });
}

SimNode::~SimNode() {
  stop_.store(true);
  if (serve_.joinable()) serve_.join();
  if (beat_.joinable()) beat_.join();
}

void SimNode::run(const std::atomic<bool>& stop) {
  while (!stop.load() && !stop_.load()) {
    dds_attach_t triggered[8];
    dds_waitset_wait(impl_->side.waitset.get(), triggered, 8,
                     to_dds(std::chrono::milliseconds(50)));
    std::lock_guard lock(world_mu_);
    if (impl_->sim.step()) impl_->sim.publish_status("idle");
  }
  std::lock_guard lock(world_mu_);
  impl_->sim.publish_status("stopping");
}

void SimNode::start() {
  serve_ = std::thread([this] { run(stop_); });
}

}  // namespace situate::dds
