#include "robot/sim/sim_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "inference/skill.hpp"
#include "robot/coordinator.hpp"
#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/core/loopback.hpp"
#include "robot/specification.hpp"
#include "schemas/json_io.hpp"

namespace situate::sim {

// The robot's side of the bridge: its endpoints, wire types and QoS are the DDS layer's.
using namespace dds;  // NOLINT(google-build-using-namespace)

namespace {

// The robot's side of every endpoint, in the profile asked for.
struct RobotSide {
  Participant participant;
  RobotEndpoints ep;
  Entity waitset;

  RobotSide(std::uint32_t domain, const std::string& robot, DdsProfile profile,
            std::map<std::string, PlacePose> places, Ros2Distro distro, Ros2Names names)
      : participant(static_cast<dds_domainid_t>(domain)),
        ep(open_robot_endpoints(profile,
                                {participant, robot, std::move(places), distro, std::move(names)})),
        waitset(dds_create_waitset(participant.get()), "create waitset") {
    // Wake on data on any command reader; each reader is its own status condition.
    std::vector<dds_entity_t> readers;
    for (const auto& r :
         {ep.navigation_goals->readers(), ep.perception_requests->readers(),
          ep.manipulation_commands->readers(), ep.skill_commands->readers(), ep.faces->readers(),
          ep.speech_out->readers(), ep.control->readers(), ep.safety->readers()})
      readers.insert(readers.end(), r.begin(), r.end());
    for (const dds_entity_t r : readers) {
      check(dds_set_status_mask(r, DDS_DATA_AVAILABLE_STATUS), "status mask");
      check(dds_waitset_attach(waitset.get(), r, r), "attach reader");
    }
  }
};

using Clock = std::chrono::steady_clock;

// A command taken off its topic, waiting for its turn while a move is under way.
struct Pending {
  enum Kind { kMove, kSearch, kGrasp, kRelease, kSkill } kind;
  std::uint64_t command_id;
  std::string arg;  // the place, the item, or the skill's name
  situate_wire_Pose2D pose{};
  std::vector<std::string> args{};  // a skill's arguments, as they came
};

// "sweep(door)" from the name and the arguments as they came (for the log and the details).
std::string shown(const std::string& name, const std::vector<std::string>& args) {
  std::string out = name;
  if (args.empty()) return out;
  out += "(";
  for (std::size_t i = 0; i < args.size(); ++i) out += (i ? "," : "") + args[i];
  return out + ")";
}

class Simulator {
 public:
  Simulator(RobotSide& dds, sim::SimWorld& world, const Domain& domain, std::string name,
            SimNodeOptions options)
      : dds_(dds),
        world_(world),
        domain_(domain),
        name_(std::move(name)),
        options_(std::move(options)) {}

  void publish_status(const std::string& state) {
    std::vector<situate_wire_ArmState> arms;
    std::vector<std::string> held;
    held.reserve(domain_.robot.arms.size());
    const auto whereabouts = world_.whereabouts();  // this robot's body, as the truth has it
    for (const auto& a : domain_.robot.arms) {
      auto it = whereabouts->holding.find(a);
      held.push_back(it == whereabouts->holding.end() ? "" : it->second);
    }
    for (std::size_t i = 0; i < domain_.robot.arms.size(); ++i)
      arms.push_back({wire_str(domain_.robot.arms[i]), wire_str(held[i])});
    const auto now = Clock::now();
    const std::string reactive = coordinator_.reactive(now),
                      detail = coordinator_.reactive_detail(now);
    const auto& m = coordinator_.motion();
    const std::string destination = m ? m->to : "";
    // Named, not a temporary: the sample points into it until the write (wire_str).
    const std::string shown_state = state.empty() ? (m ? "busy" : "idle") : state;
    situate_wire_RobotStatus s{};
    s.robot = wire_str(name_);
    s.at = wire_str(whereabouts->at);
    s.arms._length = s.arms._maximum = static_cast<std::uint32_t>(arms.size());
    s.arms._buffer = arms.data();
    s.arms._release = false;
    s.state = wire_str(shown_state);
    s.busy_command_id = m ? m->command_id : 0;
    s.destination = wire_str(destination);
    s.reactive = wire_str(reactive);
    s.reactive_detail = wire_str(detail);
    dds_.ep.status->write(s);
    published_reactive_ = reactive;
    publish_truth();
  }

  // The true contents of every location and every true fact, after every command (only a
  // simulator can).
  void publish_truth() {
    const sim::Truth truth = world_.truth();  // every robot's doing, not only this one's
    nlohmann::json contents = nlohmann::json::object();
    for (const auto& l : domain_.locations) {
      const auto it = truth.contents.find(l.id);
      contents[l.id] = it == truth.contents.end() ? std::vector<std::string>{} : it->second;
    }
    nlohmann::json facts = nlohmann::json::array();
    for (const auto& f : truth.facts) facts.push_back(f.str());
    // dump_text: a fact may hold an argument a commander sent, in bytes that are not UTF-8.
    const std::string text = dump_text(contents), facts_text = dump_text(facts);
    const std::string handed_text = dump_text(nlohmann::json(truth.handed_over));
    situate_wire_SimTruth t{wire_str(name_), wire_str(text), wire_str(facts_text),
                            wire_str(handed_text)};
    dds_.ep.truth->write(t);
  }

  // Takes what arrived, lets the reactive systems act, ends or starts motion and executes the
  // commands whose turn it is. True when the status changed (the caller publishes it).
  bool step() {
    bool changed = false;
    auto now = Clock::now();
    // The emergency stop first: it acts before any command waiting here can start.
    dds_.ep.safety->take_each([&](const situate_wire_SafetyCommand& c) {
      const bool was = coordinator_.engaged();
      finish(coordinator_.emergency_stop(c.emergency_stop, from_wire(c.source), now));
      if (was != c.emergency_stop) {
        spdlog::info("emergency stop {}{}", c.emergency_stop ? "engaged" : "released",
                     c.source ? std::string(" by ") + c.source : std::string());
        changed = true;
      }
    });
    dds_.ep.control->take_each([&](const situate_wire_SimControl& c) { changed |= control(c); });
    finish(coordinator_.poll(now));
    dds_.ep.navigation_goals->take_each([&](const situate_wire_NavigationGoal& g) {
      pending_.push_back({Pending::kMove, g.command_id, from_wire(g.location), g.pose});
    });
    dds_.ep.perception_requests->take_each([&](const situate_wire_PerceptionRequest& q) {
      pending_.push_back({Pending::kSearch, q.command_id, from_wire(q.item), {}});
    });
    dds_.ep.manipulation_commands->take_each([&](const situate_wire_ManipulationCommand& m) {
      pending_.push_back(
          {m.action == situate_wire_MANIPULATION_GRASP ? Pending::kGrasp : Pending::kRelease,
           m.command_id,
           from_wire(m.item),
           {}});
    });
    dds_.ep.skill_commands->take_each([&](const situate_wire_SkillCommand& k) {
      pending_.push_back(
          {Pending::kSkill, k.command_id, from_wire(k.skill), {}, from_wire(k.args)});
    });
    // The face and speech never wait for a move.
    dds_.ep.faces->take_each([&](const situate_wire_FaceCommand& f) {
      const RobotResult r = world_.face(from_wire(f.emotion), f.intensity);
      const std::string kind = wire_kind(r.failure);
      situate_wire_CommandAck out{f.command_id, to_wire(r.failure), wire_str(r.detail),
                                  wire_str(kind)};
      dds_.ep.acks->write(out);
    });
    dds_.ep.speech_out->take_each([&](const situate_wire_SpeechOut& s) {
      const RobotResult r = world_.say(from_wire(s.text));
      const std::string kind = wire_kind(r.failure);
      situate_wire_CommandAck out{s.command_id, to_wire(r.failure), wire_str(r.detail),
                                  wire_str(kind)};
      dds_.ep.acks->write(out);
    });
    // Commands in order, one move at a time.
    now = Clock::now();
    while (!pending_.empty() && !coordinator_.moving()) {
      Pending p = std::move(pending_.front());
      pending_.pop_front();
      execute(p, now);
      changed = true;
    }
    // What people said reaches the dialogue manager as speech in.
    for (ListenResult h = world_.listen(); h.heard; h = world_.listen()) {
      const std::string meaning = h.event.content.str(), order = h.event.order_id.str();
      situate_wire_SpeechIn out{next_utterance_++, wire_str(meaning), wire_str(meaning),
                                wire_str(order), 1.0};
      dds_.ep.speech_in->write(out);
    }
    if (changed_) changed = true;
    changed_ = false;
    return changed || coordinator_.reactive(now) != published_reactive_;
  }

  // How long the serving loop may sleep before step() has something timed to do.
  std::optional<Clock::time_point> next_change() const { return coordinator_.next_change(); }

  void obstacle(const std::string& way, std::chrono::milliseconds stays) {
    const auto now = Clock::now();
    std::optional<Clock::time_point> until;
    if (stays.count() > 0) until = now + stays;
    finish(coordinator_.obstacle(way, until, now));
    changed_ = true;
  }
  void clear_obstacle() {
    coordinator_.clear_obstacle();
    changed_ = true;
  }

 private:
  // A move that arrived or was stopped: the world follows, then the status, then the result.
  void finish(const std::optional<Coordinator::Ended>& e) {
    if (!e) return;
    if (e->arrived) world_.arrive(e->motion.to);
    // The operator's log: every move's start and end (a real robot's bridge logs the same).
    spdlog::info("move {} -> {}{}", e->motion.from, e->motion.to,
                 e->arrived ? ": arrived" : ": stopped (" + e->by + "): " + e->reason);
    changed_ = true;
    publish_status("");  // the reactive state is known before the stopped result arrives
    nav_result(e->motion.command_id, e->arrived ? FailureKind::kNone : FailureKind::kStopped,
               e->reason);
  }

  void nav_result(std::uint64_t id, const FailureKind& k, const std::string& detail) {
    const std::string at = world_.robot_at();
    const std::string kind = wire_kind(k);
    situate_wire_NavigationResult out{id, to_wire(k), wire_str(detail), wire_str(at),
                                      wire_str(kind)};
    dds_.ep.navigation_results->write(out);
  }

  void execute(const Pending& p, Clock::time_point now) {
    switch (p.kind) {
      case Pending::kMove:
        return move(p, now);
      case Pending::kSearch:
        return search(p);
      case Pending::kGrasp:
      case Pending::kRelease:
        return manipulate(p, now);
      case Pending::kSkill:
        return skill(p, now);
    }
  }

  void move(const Pending& g, Clock::time_point now) {
    // A goal pose that is not where the place is on our map: refuse rather than drive off.
    const std::string& to = g.arg;
    const auto mine = place_pose(domain_, to);
    const bool posed = g.pose.x != 0.0 || g.pose.y != 0.0 || g.pose.theta != 0.0;
    if (posed && mine && (std::hypot(g.pose.x - mine->x, g.pose.y - mine->y) > 0.01))
      return nav_result(g.command_id, FailureKind::kNavigationFailed,
                        "the goal pose (" + std::to_string(g.pose.x) + ", " +
                            std::to_string(g.pose.y) + ") is not where " + to + " is on the map");
    if (const auto why = coordinator_.refusal("move", to, now))
      return nav_result(g.command_id, FailureKind::kStopped, *why);
    const double seconds = world_.travel_time(to) * options_.time_scale;
    const std::string from = world_.robot_at();
    const RobotResult r = world_.depart(to);
    if (!r.ok() || !(seconds > 0.0)) {
      if (r.ok()) world_.arrive(to);
      return nav_result(g.command_id, r.failure, r.detail);
    }
    const auto duration =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    coordinator_.start({g.command_id, from, to, now, now + duration});
    spdlog::info("move {} -> {}: under way, {:.2f} s", from, to, seconds);
  }

  void search(const Pending& q) {
    const SearchResult r = world_.search(q.arg);
    std::vector<situate_wire_SeenItem> seen;
    const std::string at = world_.robot_at();
    const PlacePose here = place_pose(domain_, at).value_or(PlacePose{});
    for (std::size_t i = 0; i < r.seen.size(); ++i) {
      const PlacePose pose = seen_pose(here, i, r.seen.size());
      double confidence = 1.0;  // the recognizer's, when it saw the item through the camera
      for (const auto& rec : world_.recognized())
        if (rec.item == r.seen[i]) confidence = rec.confidence;
      seen.push_back({wire_str(r.seen[i]), confidence, {pose.x, pose.y, pose.theta}});
    }
    std::vector<std::string> facts;
    for (const Term& f : r.facts) facts.push_back(f.str());
    std::vector<char*> fact_ptrs;
    situate_wire_PerceptionResult out{};
    out.command_id = q.command_id;
    const std::string kind = wire_kind(r.failure);
    out.outcome = to_wire(r.failure);
    out.kind = wire_str(kind);
    out.detail = wire_str(r.detail);
    out.location = wire_str(at);
    out.seen._length = out.seen._maximum = static_cast<std::uint32_t>(seen.size());
    out.seen._buffer = seen.data();
    out.seen._release = false;
    out.facts = wire_strs(facts, fact_ptrs);
    dds_.ep.perception_results->write(out);
  }

  // A domain skill: its name and arguments checked, refused while the emergency stop is
  // engaged, then done on the world (its primitive's preconditions over the true facts).
  void skill(const Pending& k, Clock::time_point now) {
    const std::string what = shown(k.arg, k.args);
    SkillResult r;
    std::vector<Term> args;
    std::string bad;
    for (const auto& text : k.args) {
      auto t = parse_term(text);
      if (t && t->is_ground()) {
        args.push_back(std::move(t).value());
        continue;
      }
      bad += (bad.empty() ? "" : ", ") +
             ("'" + text + "' (" + (t ? std::string("not ground") : t.error().message) + ")");
    }
    const auto name = parse_term(k.arg);
    if (!name || !name->is_atom() || name->functor != k.arg) {
      r.failure = FailureKind::kOther;
      r.detail = "'" + k.arg + "' is not a skill's name (a lower-case word)";
    } else if (!bad.empty()) {
      r.failure = FailureKind::kOther;
      r.detail = "bad argument of the skill " + k.arg + ", not a ground term: " + bad;
    } else if (usual_skill(k.arg, args.size())) {
      r.failure = FailureKind::kOther;
      r.detail = what + " is a usual skill: it has its own command, not situate/skill/command";
    } else if (const auto why = coordinator_.refusal("skill", "", now, what)) {
      r.failure = FailureKind::kStopped;
      r.detail = *why;
    } else {
      r = world_.skill(k.arg, args);
    }
    spdlog::info("skill {}: {}", what,
                 r.ok() ? std::string("done") : to_string(r.failure) + ": " + r.detail);
    std::vector<std::string> observed;
    for (const Term& f : r.observed) observed.push_back(f.str());
    std::vector<char*> ptrs;
    situate_wire_SkillResult out{};
    out.command_id = k.command_id;
    const std::string kind = wire_kind(r.failure);
    out.outcome = to_wire(r.failure);
    out.kind = wire_str(kind);
    out.detail = wire_str(r.detail);
    out.observed = wire_strs(observed, ptrs);
    dds_.ep.skill_results->write(out);
  }

  void manipulate(const Pending& m, Clock::time_point now) {
    const bool grasp = m.kind == Pending::kGrasp;
    RobotResult r;
    if (const auto why = coordinator_.refusal(grasp ? "grasp" : "release", "", now))
      r = {FailureKind::kStopped, *why, ""};
    else
      r = grasp ? world_.grasp(m.arg) : world_.release(m.arg);
    const std::string kind = wire_kind(r.failure);
    situate_wire_ManipulationResult out{
        m.command_id,
        grasp ? situate_wire_MANIPULATION_GRASP : situate_wire_MANIPULATION_RELEASE,
        to_wire(r.failure),
        wire_str(r.detail),
        wire_str(r.arm),
        wire_str(kind)};
    dds_.ep.manipulation_results->write(out);
  }

  // True when it changed what the status shows.
  bool control(const situate_wire_SimControl& c) {
    const std::string verb = from_wire(c.verb), arg = from_wire(c.arg), arg2 = from_wire(c.arg2),
                      arg3 = from_wire(c.arg3);
    if (verb == "hear") {
      auto t = parse_term(arg);
      if (!t) {
        spdlog::warn("control hear: {}", t.error().str());
        return false;
      }
      world_.hear(std::move(t).value(), arg2);
    } else if (verb == "put") {
      if (!domain_.item(arg) || !domain_.location(arg2)) {
        spdlog::warn("control put: unknown item or place '{}', '{}'", arg, arg2);
        return false;
      }
      world_.put(arg, arg2);
      return true;
    } else if (verb == "inject") {
      std::optional<FailureKind> kind;
      if (!arg2.empty() && domain_.declares_failure(FailureKind(arg2))) kind = FailureKind(arg2);
      if (!kind || kind->none() || c.times <= 0) {
        spdlog::warn("control inject: bad kind '{}' or count", arg2);
        return false;
      }
      if (!injectable(arg)) {
        spdlog::warn(
            "control inject: '{}' is neither move, search, grasp, release nor a skill of "
            "the domain",
            arg);
        return false;
      }
      world_.inject(arg, *kind, c.times, arg3);
    } else if (verb == "obstacle") {
      if (!arg.empty() && !domain_.location(arg)) {
        spdlog::warn("control obstacle: unknown place '{}'", arg);
        return false;
      }
      if (arg2 == "clear")
        clear_obstacle();
      else if (!arg2.empty()) {
        spdlog::warn("control obstacle: arg2 is \"\" or \"clear\", not '{}'", arg2);
        return false;
      } else
        obstacle(arg, std::chrono::milliseconds(c.times > 0 ? c.times : 0));
      return true;
    } else {
      spdlog::warn("control: unknown verb '{}'", verb);
    }
    return false;
  }

  // What "inject" may name: the usual commands, and every skill of the domain (Domain::skills
  // also lists those its primitives are performed by without a declaration).
  bool injectable(const std::string& command) const {
    if (command == "move" || command == "search" || command == "grasp" || command == "release")
      return true;
    return domain_.skill(command) != nullptr;
  }

  RobotSide& dds_;
  sim::SimWorld& world_;
  const Domain& domain_;
  std::string name_;
  SimNodeOptions options_;
  Coordinator coordinator_;
  std::deque<Pending> pending_;
  std::string published_reactive_;
  bool changed_ = false;
  std::uint64_t next_utterance_ = 1;
};

}  // namespace

struct SimNode::Impl {
  RobotSide side;
  Simulator sim;
  Impl(sim::SimWorld& world, const Domain& domain, std::uint32_t dds_domain,
       const std::string& robot, const SimNodeOptions& options)
      : side(dds_domain, robot, options.profile, place_poses(domain), options.ros2_distro,
             options.ros2_names),
        sim(side, world, domain, robot, options) {}
};

SimNode::SimNode(sim::SimWorld& world, const Domain& domain, std::uint32_t dds_domain,
                 const std::string& robot, const SimNodeOptions& options) {
  if (ensure_loopback_config().empty())
    throw std::runtime_error(
        "no DDS configuration: CYCLONEDDS_URI is unset and deploy/cyclonedds-loopback.xml was not "
        "found");
  if (!(options.time_scale >= 0.0) || options.time_scale > 1e6)
    throw std::invalid_argument("SimNode: time_scale must be 0..1e6");
  impl_ = std::make_unique<Impl>(world, domain, dds_domain, robot, options);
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
        impl_->side.ep.heartbeats->write(h);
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
    // Wake on a command, at the next timed change (a move's end), or every 50 ms.
    auto wait = std::chrono::nanoseconds(std::chrono::milliseconds(50));
    {
      std::lock_guard lock(world_mu_);
      if (const auto next = impl_->sim.next_change())
        wait = std::clamp<std::chrono::nanoseconds>(*next - Clock::now(),
                                                    std::chrono::nanoseconds(0), wait);
    }
    dds_attach_t triggered[32];
    if (wait.count() > 0) dds_waitset_wait(impl_->side.waitset.get(), triggered, 32, to_dds(wait));
    std::lock_guard lock(world_mu_);
    if (impl_->sim.step()) impl_->sim.publish_status("");
  }
  std::lock_guard lock(world_mu_);
  impl_->sim.publish_status("stopping");
}

void SimNode::obstacle(const std::string& way, std::chrono::milliseconds stays) {
  std::lock_guard lock(world_mu_);
  impl_->sim.obstacle(way, stays);
  impl_->sim.publish_status("");
}

void SimNode::clear_obstacle() {
  std::lock_guard lock(world_mu_);
  impl_->sim.clear_obstacle();
  impl_->sim.publish_status("");
}

void SimNode::start() {
  serve_ = std::thread([this] { run(stop_); });
}

}  // namespace situate::sim
