// A domain's own skills over DDS (situate/skill/command and result), perception's facts and
// the simulator's true facts, on the puddle domain (inference/domains/puddle) with a world
// where the pipe in the kitchen leaks (robot/sim/worlds/puddle.json): DdsRobot against SimNode
// in one process, and against a hand-made robot that answers what a faulty adapter might.
// On a DDS domain id of their own, a partition per test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <future>
#include <nlohmann/json.hpp>
#include <thread>
#include <tuple>

#include "robot/dds/core/dds_robot.hpp"
#include "robot/dds/core/wire.hpp"
#include "robot/sim/sim_node.hpp"
#include "tests/robot/run_support.hpp"

namespace situate::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using ::testing::HasSubstr;

constexpr std::uint32_t kDomain = 77;  // these tests' own domain

std::string unique_partition() {
  return std::string("skill-") + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
         "-" + std::to_string(::getpid());
}

DdsRobotOptions options_for(const std::string& partition) {
  DdsRobotOptions o;
  o.domain = kDomain;
  o.partition = partition;
  o.stopped_hold = 100ms;
  return o;
}

Term t(const std::string& text) {
  auto r = parse_term(text);
  if (!r) throw std::runtime_error(r.error().str());
  return std::move(r).value();
}

std::vector<std::string> strs(const std::vector<Term>& terms) {
  std::vector<std::string> out;
  out.reserve(terms.size());
  for (const auto& x : terms) out.push_back(x.str());
  return out;
}

// The puddle domain's robot behind SimNode; moves arrive at once unless `scale` says otherwise.
struct Puddle : ::testing::Test {
  Domain domain = testing::shipped_domain("puddle");
  sim::SimWorld world{domain, testing::shipped_world("puddle.json", domain)};
  std::string partition = unique_partition();
  double scale = 0.0;
  std::unique_ptr<sim::SimNode> node_;
  DdsRobot robot{options_for(partition)};

  void SetUp() override {
    node_ = std::make_unique<sim::SimNode>(world, domain, kDomain, partition,
                                           sim::SimNodeOptions{scale});
    node_->start();
    ASSERT_TRUE(robot.wait_for_robot(10s)) << to_string(robot.link());
  }
  void TearDown() override { node_.reset(); }  // before the world it serves

  std::vector<std::string> true_facts() {
    auto lock = node_->lock_world();
    return strs(world.facts());
  }
  // The facts of the simulator's latest SimTruth once `pred` holds of them (bounded: the truth
  // is republished just after the result of the command that changed it).
  template <class Pred>
  std::vector<std::string> truth_until(Pred pred) {
    std::vector<std::string> facts;
    const auto until = Clock::now() + 5s;
    while (Clock::now() < until) {
      if (const auto text = robot.sim_truth_facts()) {
        const auto j = nlohmann::json::parse(*text, nullptr, false);
        if (j.is_array()) facts = j.get<std::vector<std::string>>();
        if (pred(facts)) return facts;
      }
      std::this_thread::sleep_for(5ms);
    }
    return facts;
  }
};

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST_F(Puddle, ASkillGoesToTheRobotAndWhatItObservedComesBack) {
  ASSERT_TRUE(robot.move("kitchen").ok());
  const SkillResult r = robot.skill("inspect", {t("pipe")});
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(strs(r.observed), (std::vector<std::string>{"inspected(pipe)"}));
  EXPECT_TRUE(has(true_facts(), "inspected(pipe)"));
  auto lock = node_->lock_world();
  EXPECT_EQ(world.log(), (std::vector<std::string>{"move(kitchen)", "inspect(pipe)"}));
}

TEST_F(Puddle, ASkillWhosePreconditionsDoNotHoldFailsSayingSo) {
  ASSERT_TRUE(robot.move("door").ok());
  const SkillResult r = robot.skill("sweep", {t("door")});  // no broom in hand
  EXPECT_EQ(r.failure, FailureKind::kOther);
  EXPECT_THAT(r.detail, HasSubstr("preconditions of sweep do not hold"));
  EXPECT_TRUE(r.observed.empty());
  EXPECT_TRUE(has(true_facts(), "puddle(door)"));
  EXPECT_FALSE(has(true_facts(), "dry(door)"));
}

TEST_F(Puddle, PerceptionReportsTheFactsItSeesBesidesItems) {
  ASSERT_TRUE(robot.move("door").ok());
  const SearchResult at_door = robot.search("");
  ASSERT_TRUE(at_door.ok()) << at_door.detail;
  EXPECT_TRUE(at_door.seen.empty());
  EXPECT_EQ(strs(at_door.facts), (std::vector<std::string>{"puddle(door)"}));
  ASSERT_TRUE(robot.move("closet").ok());
  const SearchResult broom = robot.search("broom");
  ASSERT_TRUE(broom.ok()) << broom.detail;
  EXPECT_EQ(broom.seen, (std::vector<std::string>{"broom"}));
  EXPECT_TRUE(broom.facts.empty());  // the puddle is at the door, not here
}

// The domain's plan for a broken pipe, command by command over DDS: the true facts follow,
// and the simulator's SimTruth says so (the static facts included: the broom is no longer
// stored once it is taken).
TEST_F(Puddle, FixingThePipeAndSweepingChangeTheTrueFacts) {
  const auto first = truth_until([](const auto& f) { return has(f, "puddle(door)"); });
  EXPECT_TRUE(has(first, "leaking(pipe)"));
  EXPECT_TRUE(has(first, "installed(pipe,kitchen)"));
  EXPECT_TRUE(has(first, "stored(broom,closet)"));

  ASSERT_TRUE(robot.move("kitchen").ok());
  for (const auto& [skill, arg] : std::vector<std::pair<std::string, std::string>>{
           {"inspect", "pipe"}, {"find", "leak"}, {"close", "faucet"}, {"plug", "hole"}}) {
    const SkillResult r = robot.skill(skill, {t(arg)});
    ASSERT_TRUE(r.ok()) << skill << ": " << r.detail;
  }
  EXPECT_FALSE(has(true_facts(), "leaking(pipe)"));
  ASSERT_TRUE(robot.move("closet").ok());
  const RobotResult take = robot.grasp("broom");
  ASSERT_TRUE(take.ok()) << take.detail;
  ASSERT_TRUE(robot.move("door").ok());
  const SkillResult sweep = robot.skill("sweep", {t("door")});
  ASSERT_TRUE(sweep.ok()) << sweep.detail;
  EXPECT_EQ(strs(sweep.observed), (std::vector<std::string>{"dry(door)"}));
  const SkillResult open = robot.skill("open", {t("faucet")});  // not in the kitchen
  EXPECT_EQ(open.failure, FailureKind::kOther) << open.detail;

  const auto facts = true_facts();
  EXPECT_TRUE(has(facts, "dry(door)"));
  EXPECT_FALSE(has(facts, "puddle(door)"));
  const auto truth = truth_until([](const auto& f) { return has(f, "dry(door)"); });
  EXPECT_TRUE(has(truth, "dry(door)"));
  EXPECT_FALSE(has(truth, "puddle(door)"));
  EXPECT_FALSE(has(truth, "leaking(pipe)"));
  EXPECT_FALSE(has(truth, "stored(broom,closet)"));
  EXPECT_TRUE(has(truth, "plugged(hole)"));
  EXPECT_TRUE(has(truth, "installed(pipe,kitchen)"));
  // The items at places are the other half of the truth: the broom is in an arm, not stored.
  const auto contents = nlohmann::json::parse(robot.sim_truth().value_or("{}"), nullptr, false);
  ASSERT_TRUE(contents.is_object());
  EXPECT_EQ(contents.value("closet", nlohmann::json::array()), nlohmann::json::array());
  // And perception at the door now sees it dry.
  const SearchResult seen = robot.search("");
  EXPECT_EQ(strs(seen.facts), (std::vector<std::string>{"dry(door)"}));
}

TEST_F(Puddle, ASkillTheRobotDoesNotKnowFailsWithoutAHang) {
  const SkillResult fly = robot.skill("fly", {});
  EXPECT_EQ(fly.failure, FailureKind::kOther);
  EXPECT_THAT(fly.detail, HasSubstr("fly"));
  // A usual skill has its own command: the generic one does not do it behind the robot's back.
  const SkillResult grasp = robot.skill("grasp", {t("broom")});
  EXPECT_EQ(grasp.failure, FailureKind::kOther);
  EXPECT_THAT(grasp.detail, HasSubstr("usual skill"));
  auto lock = node_->lock_world();
  EXPECT_TRUE(world.holding().empty());
}

// What the robot is sent is checked there: a variable, or a string that is no term at all
// (written by hand, as a faulty commander might), is a failure naming it, and the robot
// serves on.
TEST_F(Puddle, ABadArgumentFailsCleanly) {
  ASSERT_TRUE(robot.move("kitchen").ok());
  const SkillResult variable = robot.skill("inspect", {Term("Pipe")});
  EXPECT_EQ(variable.failure, FailureKind::kOther);
  EXPECT_THAT(variable.detail, HasSubstr("bad argument"));
  EXPECT_THAT(variable.detail, HasSubstr("'Pipe'"));

  Participant participant{static_cast<dds_domainid_t>(kDomain)};
  Publisher pub(participant, partition_qos(partition));
  Subscriber sub(participant, partition_qos(partition));
  Topic<situate_wire_SkillCommand> cmd_topic(participant, topic::kSkillCommand, command_qos());
  Topic<situate_wire_SkillResult> res_topic(participant, topic::kSkillResult, result_qos());
  Writer<situate_wire_SkillCommand> writer(pub, cmd_topic, command_qos());
  Reader<situate_wire_SkillResult> reader(sub, res_topic, result_qos());
  const auto matched_until = Clock::now() + 10s;
  while ((writer.matched() == 0 || reader.matched() == 0) && Clock::now() < matched_until)
    std::this_thread::sleep_for(5ms);
  ASSERT_GT(writer.matched(), 0u);
  for (const auto& [id, name, arg] :
       std::vector<std::tuple<std::uint64_t, std::string, std::string>>{
           {9001, "inspect", "pipe)"}, {9002, "inspect", ""}, {9003, "Inspect", "pipe"}}) {
    const std::uint64_t command_id = id;  // clang 14 lambdas cannot capture a structured binding
    const std::vector<std::string> args{arg};
    std::vector<char*> ptrs;
    situate_wire_SkillCommand k{};
    k.command_id = id;
    k.skill = wire_str(name);
    k.args = wire_strs(args, ptrs);
    k.timeout_ms = 1000;
    ASSERT_GE(writer.write(k), 0);
    std::optional<std::pair<situate_wire_Outcome, std::string>> got;
    const auto until = Clock::now() + 5s;
    while (!got && Clock::now() < until) {
      reader.take_each([&](const situate_wire_SkillResult& r) {
        if (r.command_id == command_id) got = {r.outcome, from_wire(r.detail)};
      });
      if (!got) std::this_thread::sleep_for(5ms);
    }
    ASSERT_TRUE(got) << "no result for " << name << "(" << arg << ")";
    EXPECT_EQ(got->first, situate_wire_OUTCOME_OTHER) << got->second;
    EXPECT_THAT(got->second, HasSubstr(name == "Inspect" ? "'Inspect'" : "'" + arg + "'"));
  }
  const SkillResult ok = robot.skill("inspect", {t("pipe")});
  EXPECT_TRUE(ok.ok()) << ok.detail;
}

// An argument the robot takes into its true facts as it came (find(Y) finds whatever fault it
// is asked to), in bytes that are not UTF-8: the truth is still published, the robot serves on.
TEST_F(Puddle, AnArgumentThatIsNotUtf8DoesNotStopTheRobot) {
  ASSERT_TRUE(robot.move("kitchen").ok());
  ASSERT_TRUE(robot.skill("inspect", {t("pipe")}).ok());
  const SkillResult odd = robot.skill("find", {Term("le\xff"
                                                    "ak")});
  ASSERT_TRUE(odd.ok()) << odd.detail;
  ASSERT_EQ(odd.observed.size(), 1u);
  EXPECT_EQ(odd.observed[0], Term("found", {Term("le\xff"
                                                 "ak")}));
  const auto truth = truth_until([](const auto& f) {
    return std::any_of(f.begin(), f.end(),
                       [](const std::string& x) { return x.rfind("found(", 0) == 0; });
  });
  EXPECT_TRUE(std::any_of(truth.begin(), truth.end(),
                          [](const std::string& x) { return x.rfind("found(", 0) == 0; }));
  EXPECT_TRUE(robot.skill("find", {t("leak")}).ok());
}

TEST_F(Puddle, SkillsAreRefusedWhileTheEmergencyStopIsEngaged) {
  ASSERT_TRUE(robot.move("kitchen").ok());
  ASSERT_TRUE(robot.emergency_stop(true, "test"));
  const auto until = Clock::now() + 5s;
  while (robot.reactive() != "emergency_stop" && Clock::now() < until)
    std::this_thread::sleep_for(5ms);
  const SkillResult refused = robot.skill("inspect", {t("pipe")});
  EXPECT_EQ(refused.failure, FailureKind::kStopped);
  EXPECT_THAT(refused.detail, HasSubstr("inspect(pipe) refused"));
  EXPECT_FALSE(has(true_facts(), "inspected(pipe)"));
  ASSERT_TRUE(robot.emergency_stop(false, "test"));
  const auto released = Clock::now() + 5s;
  while (!robot.reactive().empty() && Clock::now() < released) std::this_thread::sleep_for(5ms);
  const SkillResult again = robot.skill("inspect", {t("pipe")});
  EXPECT_TRUE(again.ok()) << again.detail;
}

// The simulator's control "inject" takes a domain skill as its command: the next call of it
// (on that argument) fails with the kind given.
TEST_F(Puddle, TheSimulatorsInjectControlTakesASkill) {
  Participant participant{static_cast<dds_domainid_t>(kDomain)};
  Publisher pub(participant, partition_qos(partition));
  Topic<situate_wire_SimControl> control_topic(participant, topic::kSimControl, command_qos());
  Writer<situate_wire_SimControl> control(pub, control_topic, command_qos());
  const auto matched_until = Clock::now() + 10s;
  while (control.matched() == 0 && Clock::now() < matched_until) std::this_thread::sleep_for(5ms);
  ASSERT_GT(control.matched(), 0u);
  auto send = [&](const std::string& verb, const std::string& arg, const std::string& arg2,
                  const std::string& arg3) {
    situate_wire_SimControl c{wire_str(verb), wire_str(arg), wire_str(arg2), wire_str(arg3), 1};
    ASSERT_GE(control.write(c), 0);
  };
  send("inject", "fly", "other", "");  // no such skill: refused, nothing injected
  send("inject", "inspect", "not_found", "pipe");
  // Controls are served in order: once the put shows in the truth, the inject was served too.
  send("put", "broom", "kitchen", "");
  const auto until = Clock::now() + 5s;
  for (;;) {
    const auto j = nlohmann::json::parse(robot.sim_truth().value_or("{}"), nullptr, false);
    if (j.is_object() &&
        j.value("kitchen", nlohmann::json::array()) == nlohmann::json::array({"broom"}))
      break;
    ASSERT_LT(Clock::now(), until) << "the put never showed in the truth";
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(robot.move("kitchen").ok());
  const SkillResult injected = robot.skill("inspect", {t("pipe")});
  EXPECT_EQ(injected.failure, FailureKind::kNotFound);
  EXPECT_THAT(injected.detail, HasSubstr("injected"));
  const SkillResult again = robot.skill("inspect", {t("pipe")});
  EXPECT_TRUE(again.ok()) << again.detail;
}

// Moves that take their travel time (street to kitchen: 5.6 m, 2.8 s at scale 0.5).
struct PuddleTimedMoves : Puddle {
  PuddleTimedMoves() { scale = 0.5; }
};

// A skill sent while a move is under way waits for it, as grasp does: it is done where the
// move arrives (inspect needs the kitchen), never where the robot set out from.
TEST_F(PuddleTimedMoves, ASkillWaitsForTheMoveUnderWay) {
  auto move = std::async(std::launch::async, [&] { return robot.move("kitchen"); });
  const auto until = Clock::now() + 5s;
  std::optional<RobotStatusView> st;
  while (Clock::now() < until && !((st = robot.status()) && st->state == "busy"))
    std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(st && st->state == "busy");
  DdsRobot second(options_for(partition));  // one command at a time per DdsRobot
  ASSERT_TRUE(second.wait_for_robot(10s));
  const SkillResult r = second.skill("inspect", {t("pipe")});
  EXPECT_TRUE(r.ok()) << r.detail;
  EXPECT_TRUE(move.get().ok());
  auto lock = node_->lock_world();
  EXPECT_EQ(world.log(), (std::vector<std::string>{"move(kitchen)", "inspect(pipe)"}));
}

// A robot adapter that answers badly: terms that are not ground terms are dropped and named,
// never taken as facts; a skill it never answers times out; the commander never crashes.
struct HandMadeRobot {
  Participant participant{static_cast<dds_domainid_t>(kDomain)};
  Publisher pub;
  Subscriber sub;
  Topic<situate_wire_SkillCommand> t_skill{participant, topic::kSkillCommand, command_qos()};
  Topic<situate_wire_SkillResult> t_skill_res{participant, topic::kSkillResult, result_qos()};
  Topic<situate_wire_PerceptionRequest> t_perc{participant, topic::kPerceptionRequest,
                                               command_qos()};
  Topic<situate_wire_PerceptionResult> t_perc_res{participant, topic::kPerceptionResult,
                                                  result_qos()};
  Topic<situate_wire_Heartbeat> t_heartbeat{participant, topic::kHeartbeat, heartbeat_qos()};
  Reader<situate_wire_SkillCommand> skills;
  Writer<situate_wire_SkillResult> skill_results;
  Reader<situate_wire_PerceptionRequest> perception;
  Writer<situate_wire_PerceptionResult> perception_results;
  Writer<situate_wire_Heartbeat> heartbeat;
  std::string name;
  std::atomic<bool> stop{false};
  std::thread serve;

  explicit HandMadeRobot(const std::string& partition)
      : pub(participant, partition_qos(partition)),
        sub(participant, partition_qos(partition)),
        skills(sub, t_skill, command_qos()),
        skill_results(pub, t_skill_res, result_qos()),
        perception(sub, t_perc, command_qos()),
        perception_results(pub, t_perc_res, result_qos()),
        heartbeat(pub, t_heartbeat, heartbeat_qos()),
        name(partition) {
    serve = std::thread([this] { run(); });
  }
  ~HandMadeRobot() {
    stop.store(true);
    serve.join();
  }

  void run() {
    const std::vector<std::string> terms{"dry(door)", "puddle(", "dry(P)", ""};
    std::vector<char*> ptrs;
    std::uint64_t seq = 0;
    auto next_beat = Clock::now();
    while (!stop.load()) {
      if (Clock::now() >= next_beat) {
        situate_wire_Heartbeat h{wire_str(name), ++seq, 0,
                                 static_cast<std::uint32_t>(kHeartbeatPeriod.count())};
        heartbeat.write(h);
        next_beat += kHeartbeatPeriod;
      }
      skills.take_each([&](const situate_wire_SkillCommand& k) {
        if (from_wire(k.skill) == "hang") return;  // never answered
        const std::string detail = "swept";
        situate_wire_SkillResult r{};
        r.command_id = k.command_id;
        r.outcome = situate_wire_OUTCOME_OK;
        r.detail = wire_str(detail);
        r.observed = wire_strs(terms, ptrs);
        skill_results.write(r);
      });
      perception.take_each([&](const situate_wire_PerceptionRequest& q) {
        const std::string none, here = "door";
        situate_wire_PerceptionResult r{};
        r.command_id = q.command_id;
        r.outcome = situate_wire_OUTCOME_OK;
        r.detail = wire_str(none);
        r.location = wire_str(here);
        r.facts = wire_strs(terms, ptrs);
        perception_results.write(r);
      });
      std::this_thread::sleep_for(2ms);
    }
  }
};

TEST(SkillWire, TermsThatAreNotGroundAreDroppedAndNamed) {
  const std::string partition = unique_partition();
  HandMadeRobot adapter(partition);
  DdsRobotOptions o = options_for(partition);
  o.skill_timeout = 300ms;
  DdsRobot robot(o);
  const auto until = Clock::now() + 10s;
  while (robot.link() != RobotLink::kAlive && Clock::now() < until)
    std::this_thread::sleep_for(5ms);
  ASSERT_EQ(robot.link(), RobotLink::kAlive);

  const SkillResult r = robot.skill("sweep", {t("door")});
  EXPECT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(strs(r.observed), (std::vector<std::string>{"dry(door)"}));
  EXPECT_THAT(r.detail, HasSubstr("swept; dropped from observed"));
  EXPECT_THAT(r.detail, HasSubstr("'puddle('"));
  EXPECT_THAT(r.detail, HasSubstr("'dry(P)' (not ground)"));
  EXPECT_THAT(r.detail, HasSubstr("''"));

  const SearchResult s = robot.search("");
  EXPECT_TRUE(s.ok()) << s.detail;
  EXPECT_EQ(strs(s.facts), (std::vector<std::string>{"dry(door)"}));
  EXPECT_THAT(s.detail, HasSubstr("dropped from facts"));
  EXPECT_THAT(s.detail, HasSubstr("'dry(P)'"));

  const SkillResult hang = robot.skill("hang", {});
  EXPECT_EQ(hang.failure, FailureKind::kOther);
  EXPECT_EQ(hang.detail.rfind("timed out", 0), 0u) << hang.detail;
  EXPECT_THAT(hang.detail, HasSubstr("hang"));
}

TEST(SkillWire, NoRobotIsALostRobotNotAHang) {
  DdsRobotOptions o = options_for(unique_partition());
  o.lost_after = 300ms;
  DdsRobot robot(o);
  const SkillResult r = robot.skill("sweep", {t("door")});
  EXPECT_EQ(r.failure, FailureKind::kRobotLost);
  EXPECT_EQ(r.detail.rfind("robot lost", 0), 0u) << r.detail;
}

}  // namespace
}  // namespace situate::dds

namespace situate::dds {
namespace {

// A failure kind the domain declares (door_locked) crosses the wire by name and comes back as
// itself; one it does not declare comes back as other.
TEST_F(Puddle, DeclaredFailureKindsComeBackByName) {
  DdsRobotOptions o = options_for(partition);
  o.vocabulary = &domain;
  DdsRobot strict(o);
  ASSERT_TRUE(strict.wait_for_robot(10s));
  {
    auto lock = node_->lock_world();
    world.inject("move", FailureKind("door_locked"), 1);
    world.inject("inspect", FailureKind("jammed"), 1);
  }
  const RobotResult moved = strict.move("kitchen");
  EXPECT_EQ(moved.failure, FailureKind("door_locked")) << moved.detail;
  EXPECT_TRUE(strict.move("kitchen").ok());
  const SkillResult r = strict.skill("inspect", {t("pipe")});
  EXPECT_EQ(r.failure, FailureKind::kOther) << r.detail;  // jammed: not a kind of this domain
}

}  // namespace
}  // namespace situate::dds
