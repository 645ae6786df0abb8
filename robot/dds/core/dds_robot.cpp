#include "robot/dds/core/dds_robot.hpp"

#include <atomic>
#include <deque>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include "robot/dds/core/endpoints.hpp"
#include "robot/dds/core/loopback.hpp"
#include "robot/interpretation.hpp"

namespace situate::dds {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::string to_string(RobotLink l) {
  switch (l) {
    case RobotLink::kNeverSeen:
      return "never_seen";
    case RobotLink::kAlive:
      return "alive";
    case RobotLink::kLost:
      return "lost";
  }
  return "lost";
}

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// A failure made here: the robot is lost (kRobotLost), or it is there but did not answer in
// time (kOther).
RobotResult failure(std::string detail) {
  const bool lost = detail.rfind("robot lost", 0) == 0;
  return {lost ? FailureKind::kRobotLost : FailureKind::kOther, std::move(detail), ""};
}

std::string ms_text(milliseconds d) {
  return std::to_string(d.count()) + " ms";
}

// Terms that came back from the robot: each string parsed; one that is not a ground term is
// dropped, and `detail` says so (the robot's own words first).
std::vector<Term> ground_terms(const dds_sequence_string& wire, const char* field,
                               std::string& detail) {
  std::vector<Term> out;
  std::string dropped;
  for (const std::string& text : from_wire(wire)) {
    auto t = parse_term(text);
    std::string why;
    if (!t)
      why = t.error().message;
    else if (!t->is_ground())
      why = "not ground";
    else {
      out.push_back(std::move(t).value());
      continue;
    }
    dropped += (dropped.empty() ? "" : ", ") + ("'" + text + "' (" + why + ")");
  }
  if (!dropped.empty())
    detail += (detail.empty() ? "" : "; ") + std::string("dropped from ") + field +
              " what is not a ground term: " + dropped;
  return out;
}

}  // namespace

struct DdsRobot::Impl {
  // A failure kind a robot reported: usual or declared by the domain (options.vocabulary);
  // any other is kOther (the robot's detail still says what happened).
  FailureKind declared(FailureKind k) const {
    if (k.none() || parse_failure_kind(k.name()) || !opt.vocabulary ||
        opt.vocabulary->declares_failure(k))
      return k;
    return FailureKind::kOther;
  }

  // Written by DDS listener threads: declared first so they outlive every entity.
  std::atomic<std::int64_t> last_heartbeat_ns{-1};
  std::atomic<bool> heartbeat_writer_gone{false};
  mutable std::mutex status_mu;
  std::optional<RobotStatusView> latest_status;
  dds_time_t latest_status_stamp = 0;  // when the robot wrote it (its clock)
  // The body commands (move, grasp, release, skills) under way, and the robot's stamp of the
  // last one's result (or this host's time when it failed here): a status written before it
  // may show the robot as it was before that command (whereabouts()).
  std::atomic<int> body_commands{0};
  std::atomic<dds_time_t> body_settled{0};

  DdsRobotOptions opt;
  Participant participant;
  Listener heartbeat_listener;
  Listener status_listener;
  // Set once `ep` is: the listeners take nothing before (their first samples are taken then).
  std::atomic<bool> endpoints_open{false};
  CommanderEndpoints ep;
  // Wake on a result of each kind.
  DataWait nav_wait, perception_wait, manipulation_wait, skill_wait, ack_wait;
  std::optional<std::string> truth, truth_facts, truth_handed_over;
  std::mutex safety_mu;

  std::uint64_t next_id;
  std::deque<InputEvent> heard;

  explicit Impl(DdsRobotOptions o)
      : opt(std::move(o)),
        participant(static_cast<dds_domainid_t>(opt.domain)),
        heartbeat_listener(this),
        status_listener(this),
        ep(open_commander_endpoints(
            opt.profile, {participant, opt.partition, opt.places, opt.ros2_distro, opt.ros2_names},
            *with_heartbeat_callbacks(heartbeat_listener), *with_status_callback(status_listener))),
        nav_wait(participant, ep.navigation_results->readers()),
        perception_wait(participant, ep.perception_results->readers()),
        manipulation_wait(participant, ep.manipulation_results->readers()),
        skill_wait(participant, ep.skill_results->readers()),
        ack_wait(participant, ep.acks->readers()) {
    std::random_device rd;
    next_id = (static_cast<std::uint64_t>(rd()) << 32) | 1;
    endpoints_open.store(true);
    // What arrived before: its listener found no endpoints yet.
    on_heartbeat(0, this);
    on_status(0, this);
  }

  static const Listener* with_heartbeat_callbacks(const Listener& l) {
    dds_lset_data_available(l.get(), &Impl::on_heartbeat);
    dds_lset_liveliness_changed(l.get(), &Impl::on_liveliness_changed);
    return &l;
  }
  static const Listener* with_status_callback(const Listener& l) {
    dds_lset_data_available(l.get(), &Impl::on_status);
    return &l;
  }

  static void on_heartbeat(dds_entity_t, void* arg) {
    auto* self = static_cast<Impl*>(arg);
    if (!self->endpoints_open.load()) return;
    bool any = false;
    self->ep.heartbeats->take_each([&](const situate_wire_Heartbeat&) { any = true; });
    if (any) {
      self->last_heartbeat_ns.store(now_ns());
      self->heartbeat_writer_gone.store(false);
    }
  }
  static void on_liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t st,
                                    void* arg) {
    // alive_count 0 after a writer was seen: it left cleanly or its lease expired.
    if (st.alive_count == 0) static_cast<Impl*>(arg)->heartbeat_writer_gone.store(true);
  }
  static void on_status(dds_entity_t, void* arg) {
    auto* self = static_cast<Impl*>(arg);
    if (!self->endpoints_open.load()) return;
    self->ep.status->take_each([&](const situate_wire_RobotStatus& s,
                                   const dds_sample_info_t& info) {
      RobotStatusView v{from_wire(s.robot),       from_wire(s.at),
                        from_wire(s.state),       {},
                        from_wire(s.destination), s.busy_command_id,
                        from_wire(s.reactive),    from_wire(s.reactive_detail)};
      for (std::uint32_t i = 0; i < s.arms._length; ++i)
        v.arms.emplace_back(from_wire(s.arms._buffer[i].arm), from_wire(s.arms._buffer[i].holding));
      std::lock_guard lock(self->status_mu);
      self->latest_status = std::move(v);
      self->latest_status_stamp = info.source_timestamp;
    });
  }

  RobotLink link() const {
    const std::int64_t last = last_heartbeat_ns.load();
    if (last < 0) return RobotLink::kNeverSeen;
    if (heartbeat_writer_gone.load()) return RobotLink::kLost;
    const auto age = std::chrono::nanoseconds(now_ns() - last);
    return age > opt.lost_after ? RobotLink::kLost : RobotLink::kAlive;
  }

  std::string lost_detail() const {
    const std::int64_t last = last_heartbeat_ns.load();
    if (last < 0) return "robot lost: no heartbeat from '" + opt.partition + "' yet";
    const auto age =
        std::chrono::duration_cast<milliseconds>(std::chrono::nanoseconds(now_ns() - last));
    return "robot lost: no heartbeat from '" + opt.partition + "' for " + ms_text(age);
  }

  // Waits (at most lost_after, and never past `deadline`) until the robot is alive and the
  // channel is matched both ways. False: the robot is lost, or never appeared. A robot already
  // known to be lost (it was seen, and its heartbeat stopped) is not waited on at all: its loss
  // is one event, told at once, however it was lost (killed, frozen, cut off).
  template <class Ready>
  bool ready(Ready&& matched, Clock::time_point deadline) const {
    if (link() == RobotLink::kLost) return false;
    const auto until = std::min(deadline, Clock::now() + opt.lost_after);
    for (;;) {
      if (link() == RobotLink::kAlive && matched()) return true;
      if (Clock::now() >= until) return false;
      std::this_thread::sleep_for(std::min<Clock::duration>(milliseconds(5), until - Clock::now()));
    }
  }

  // Sends `cmd` on `writer` and waits for the result with its id on `reader`; `on_result`
  // turns the robot's sample into the caller's result. A `body` command (one that may change
  // where the robot is or what it holds) counts in body_commands while under way and sets
  // body_settled when it ends.
  template <class Cmd, class Res, class Out, class OnResult>
  Out run(Outbox<Cmd>& writer, Inbox<Res>& reader, const DataWait& wait, Cmd& cmd,
          milliseconds timeout, const char* what, OnResult&& on_result, bool body = false) {
    struct Body {
      Impl& impl;
      bool on;
      dds_time_t settled = 0;  // the result's stamp; 0: none came (now, here, at the end)
      Body(Impl& i, bool b) : impl(i), on(b) {
        if (on) ++impl.body_commands;
      }
      ~Body() {
        if (!on) return;
        impl.body_settled.store(settled != 0 ? settled : dds_time());
        --impl.body_commands;
      }
      Body(const Body&) = delete;
      Body& operator=(const Body&) = delete;
    } body_guard(*this, body);
    const auto start = Clock::now();
    const auto deadline = start + timeout;
    cmd.command_id = next_id++;
    auto fail = [](std::string d) {
      Out o;
      static_cast<RobotResult&>(o) = failure(std::move(d));
      return o;
    };
    if (!ready([&] { return writer.matched() && reader.matched(); }, deadline))
      return fail(lost_detail());
    if (const dds_return_t rc = writer.write(cmd); rc < 0)
      return fail(std::string("robot lost: ") + what + " not sent: " + dds_strretcode(rc));
    for (;;) {
      std::optional<Out> got;
      reader.take_each([&](const Res& r, const dds_sample_info_t& info) {
        if (got || r.command_id != cmd.command_id) return;
        got = on_result(r);
        body_guard.settled = info.source_timestamp;
      });
      if (got) {
        if (static_cast<const RobotResult&>(*got).failure == FailureKind::kStopped)
          hold_while_stopped();
        return std::move(*got);
      }
      if (link() == RobotLink::kLost) return fail(lost_detail() + " while waiting for " + what);
      const auto now = Clock::now();
      if (now >= deadline) {
        writer.give_up(cmd.command_id);
        return fail(std::string("timed out: no result for ") + what + " after " + ms_text(timeout));
      }
      wait.wait(std::min<Clock::duration>(opt.poll, deadline - now));
    }
  }

  // After a stopped result: until the robot's status shows no reactive system acting, at most
  // stopped_hold. The status that shows it may come a moment after the result, so this looks
  // at it after one poll at the earliest.
  void hold_while_stopped() const {
    const auto until = Clock::now() + opt.stopped_hold;
    for (bool first = true;; first = false) {
      if (!first) {
        std::lock_guard lock(status_mu);
        if (!latest_status || latest_status->reactive.empty()) return;
      }
      const auto now = Clock::now();
      if (now >= until || link() == RobotLink::kLost) return;
      std::this_thread::sleep_for(std::min<Clock::duration>(opt.poll, until - now));
    }
  }

  // Says `text` without waiting for the ack (listen() must not block); its ack is dropped by id.
  void say_now(const std::string& text) {
    situate_wire_SpeechOut s{};
    s.command_id = next_id++;
    s.text = wire_str(text);
    ep.speech_out->write(s);
  }

  RobotResult acked(const situate_wire_CommandAck& a) {
    return {declared(from_wire(a.outcome, a.kind)), from_wire(a.detail), ""};
  }
};

DdsRobot::DdsRobot(DdsRobotOptions options) : options_(std::move(options)) {
  if (ensure_loopback_config().empty())
    throw std::runtime_error(
        "no DDS configuration: CYCLONEDDS_URI is unset and deploy/cyclonedds-loopback.xml was not "
        "found");
  impl_ = std::make_unique<Impl>(options_);
}

DdsRobot::~DdsRobot() = default;

RobotResult DdsRobot::move(const std::string& location) {
  situate_wire_NavigationGoal g{};
  g.location = wire_str(location);
  if (const auto it = options_.places.find(location); it != options_.places.end())
    g.pose = {it->second.x, it->second.y, it->second.theta};
  g.timeout_ms = static_cast<std::uint32_t>(options_.move_timeout.count());
  auto& e = impl_->ep;
  return impl_->run<situate_wire_NavigationGoal, situate_wire_NavigationResult, RobotResult>(
      *e.navigation_goals, *e.navigation_results, impl_->nav_wait, g, options_.move_timeout,
      ("move(" + location + ")").c_str(),
      [this](const situate_wire_NavigationResult& r) {
        return RobotResult{impl_->declared(from_wire(r.outcome, r.kind)), from_wire(r.detail), ""};
      },
      true);
}

SearchResult DdsRobot::search(const std::string& item) {
  situate_wire_PerceptionRequest q{};
  q.item = wire_str(item);
  q.timeout_ms = static_cast<std::uint32_t>(options_.search_timeout.count());
  auto& e = impl_->ep;
  return impl_->run<situate_wire_PerceptionRequest, situate_wire_PerceptionResult, SearchResult>(
      *e.perception_requests, *e.perception_results, impl_->perception_wait, q,
      options_.search_timeout, ("search(" + item + ")").c_str(),
      [this](const situate_wire_PerceptionResult& r) {
        SearchResult s;
        s.failure = impl_->declared(from_wire(r.outcome, r.kind));
        s.detail = from_wire(r.detail);
        for (std::uint32_t i = 0; i < r.seen._length; ++i)
          s.seen.push_back(from_wire(r.seen._buffer[i].item));
        s.facts = ground_terms(r.facts, "facts", s.detail);
        return s;
      });
}

namespace {
template <class Impl>
RobotResult manipulate(Impl& impl, const DdsRobotOptions& o, situate_wire_ManipulationAction action,
                       const std::string& item) {
  situate_wire_ManipulationCommand m{};
  m.action = action;
  m.item = wire_str(item);
  m.timeout_ms = static_cast<std::uint32_t>(o.manipulation_timeout.count());
  const std::string what =
      (action == situate_wire_MANIPULATION_GRASP ? "grasp(" : "release(") + item + ")";
  auto& e = impl.ep;
  return impl
      .template run<situate_wire_ManipulationCommand, situate_wire_ManipulationResult, RobotResult>(
          *e.manipulation_commands, *e.manipulation_results, impl.manipulation_wait, m,
          o.manipulation_timeout, what.c_str(),
          [&impl](const situate_wire_ManipulationResult& r) {
            return RobotResult{impl.declared(from_wire(r.outcome, r.kind)), from_wire(r.detail),
                               from_wire(r.arm)};
          },
          true);
}
}  // namespace

RobotResult DdsRobot::grasp(const std::string& item) {
  return manipulate(*impl_, options_, situate_wire_MANIPULATION_GRASP, item);
}

RobotResult DdsRobot::release(const std::string& item) {
  return manipulate(*impl_, options_, situate_wire_MANIPULATION_RELEASE, item);
}

SkillResult DdsRobot::skill(const std::string& name, const std::vector<Term>& args) {
  std::vector<std::string> texts;
  texts.reserve(args.size());
  for (const Term& a : args) texts.push_back(a.str());
  std::vector<char*> ptrs;
  situate_wire_SkillCommand k{};
  k.skill = wire_str(name);
  k.args = wire_strs(texts, ptrs);
  k.timeout_ms = static_cast<std::uint32_t>(options_.skill_timeout.count());
  auto& e = impl_->ep;
  return impl_->run<situate_wire_SkillCommand, situate_wire_SkillResult, SkillResult>(
      *e.skill_commands, *e.skill_results, impl_->skill_wait, k, options_.skill_timeout,
      Term(name, args).str().c_str(),
      [this](const situate_wire_SkillResult& r) {
        SkillResult s;
        s.failure = impl_->declared(from_wire(r.outcome, r.kind));
        s.detail = from_wire(r.detail);
        s.observed = ground_terms(r.observed, "observed", s.detail);
        return s;
      },
      true);
}

RobotResult DdsRobot::say(const std::string& text) {
  situate_wire_SpeechOut s{};
  s.text = wire_str(text);
  return impl_->run<situate_wire_SpeechOut, situate_wire_CommandAck, RobotResult>(
      *impl_->ep.speech_out, *impl_->ep.acks, impl_->ack_wait, s, options_.speech_timeout, "say",
      [this](const situate_wire_CommandAck& a) { return impl_->acked(a); });
}

RobotResult DdsRobot::face(Emotion emotion, double intensity) {
  situate_wire_FaceCommand f{};
  f.emotion = to_wire(emotion);
  f.intensity = intensity;
  f.gesture = situate_wire_GESTURE_STATIC;  // a dynamic gesture is a sequence of these
  return impl_->run<situate_wire_FaceCommand, situate_wire_CommandAck, RobotResult>(
      *impl_->ep.faces, *impl_->ep.acks, impl_->ack_wait, f, options_.face_timeout, "face",
      [this](const situate_wire_CommandAck& a) { return impl_->acked(a); });
}

ListenResult DdsRobot::listen() {
  std::vector<std::string> ask;  // clarifications, said once the samples are returned
  impl_->ep.speech_in->take_each([&](const situate_wire_SpeechIn& s) {
    const std::string order = from_wire(s.order_id), meaning = from_wire(s.meaning),
                      transcript = from_wire(s.transcript);
    if (meaning.empty() && options_.vocabulary && !transcript.empty()) {
      // Interpretation here: the words into the terms the expectations are about.
      const Interpretation in = interpret(*options_.vocabulary, transcript);
      if (!in.understood()) {
        ask.push_back(in.clarification);
        return;
      }
      for (const Term& t : in.meaning) impl_->heard.push_back(InputEvent{t, order});
      return;
    }
    auto t = meaning.empty() ? Result<Term>(Error{"", "", "no meaning"}) : parse_term(meaning);
    // Not understood on the robot and no domain here: hand the words on.
    impl_->heard.push_back(
        InputEvent{t ? std::move(t).value() : Term("utterance", {Term(transcript)}), order});
  });
  for (const auto& q : ask) impl_->say_now(q);
  if (impl_->heard.empty()) return {};
  ListenResult r{true, std::move(impl_->heard.front())};
  impl_->heard.pop_front();
  return r;
}

bool DdsRobot::emergency_stop(bool engage, const std::string& source, const std::string& reason) {
  situate_wire_SafetyCommand c{engage, wire_str(source), wire_str(reason)};
  std::lock_guard lock(impl_->safety_mu);
  return impl_->ep.safety->write(c) >= 0;
}

std::string DdsRobot::reactive() const {
  std::lock_guard lock(impl_->status_mu);
  return impl_->latest_status ? impl_->latest_status->reactive : "";
}

RobotLink DdsRobot::link() const {
  return impl_->link();
}

std::optional<milliseconds> DdsRobot::silence() const {
  const std::int64_t last = impl_->last_heartbeat_ns.load();
  if (last < 0) return std::nullopt;
  return std::chrono::duration_cast<milliseconds>(std::chrono::nanoseconds(now_ns() - last));
}

std::optional<RobotStatusView> DdsRobot::status() const {
  std::lock_guard lock(impl_->status_mu);
  return impl_->latest_status;
}

std::optional<RobotWhereabouts> DdsRobot::whereabouts() {
  if (link() != RobotLink::kAlive || impl_->body_commands.load() > 0) return std::nullopt;
  const dds_time_t settled = impl_->body_settled.load();
  std::lock_guard lock(impl_->status_mu);
  const auto& st = impl_->latest_status;
  // A status the robot wrote before its last body command's result may show it as it was
  // before that command; one of a move under way shows where it came from.
  if (!st || impl_->latest_status_stamp < settled || st->state == "busy") return std::nullopt;
  RobotWhereabouts w{st->at, {}};
  for (const auto& [arm, item] : st->arms)
    if (!item.empty()) w.holding[arm] = item;
  return w;
}

namespace {
template <class Impl>
void take_truth(Impl& impl) {
  impl.ep.truth->take_each([&](const situate_wire_SimTruth& t) {
    impl.truth = from_wire(t.contents_json);
    impl.truth_facts = from_wire(t.facts_json);
    impl.truth_handed_over = from_wire(t.handed_over_json);
  });
}
}  // namespace

std::optional<std::string> DdsRobot::sim_truth() {
  take_truth(*impl_);
  return impl_->truth;
}

std::optional<std::string> DdsRobot::sim_truth_facts() {
  take_truth(*impl_);
  return impl_->truth_facts;
}

std::optional<std::string> DdsRobot::sim_truth_handed_over() {
  take_truth(*impl_);
  return impl_->truth_handed_over;
}

bool DdsRobot::wait_for_robot(milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  auto& i = *impl_;
  for (;;) {
    const auto& e = i.ep;
    if (i.link() == RobotLink::kAlive && e.navigation_goals->matched() &&
        e.navigation_results->matched() && e.perception_requests->matched() &&
        e.perception_results->matched() && e.manipulation_commands->matched() &&
        e.manipulation_results->matched() && e.skill_commands->matched() &&
        e.skill_results->matched() && e.faces->matched() && e.speech_out->matched() &&
        e.acks->matched())
      return true;
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
}

}  // namespace situate::dds
