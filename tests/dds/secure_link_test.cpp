// DDS Security on the robot link (issue 17, item 1; issue 30): situate-sim as its own process
// on deploy/cyclonedds-loopback-secure.xml with the robot's identity, attacked from this
// process the way issue 17 did it: a participant that joins the robot's domain and partition,
// writes NavigationGoal{warehouse} and reads the status and the heartbeat.
//   - on the plain link (deploy/cyclonedds-loopback.xml) that attack works: the control;
//   - on the secure link it fails without credentials, with a valid certificate but no
//     permission (its own DDS refuses it), with that certificate on a DDS that ignores its own
//     access control (the robot refuses it; the control: a robot that does not check is
//     moved), and with permissions it signed itself (the robot refuses it), while the server's
//     identity commands the robot and the robot never moved for an attacker;
//   - each identity may write only its own side's topics; a missing credential file is named;
//   - on the wire (a capture on lo) a command's text is not in clear on the secure link, and
//     is on the plain one (the control).
// The test PKI is made once per process by deploy/security/make-test-pki.sh in a temporary
// directory. Every participant here is on loopback (one of the two files above; the lax
// attacker's is the secure one with its access control plugin swapped).
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "robot/dds/core/dds_robot.hpp"
#include "robot/dds/core/entity.hpp"
#include "robot/dds/core/wire.hpp"
#include "tests/dds/loopback_capture.hpp"
#include "tests/dds/sim_process.hpp"
#include "tests/support/paths.hpp"

namespace situate::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using situate::testing::source_path;
namespace fs = std::filesystem;

// Each test its own domain: a secure robot and plain participants of other tests never meet.
constexpr std::uint32_t kPlainDomain = 80;
constexpr std::uint32_t kNoCredentialsDomain = 81;
constexpr std::uint32_t kIntruderDomain = 82;
constexpr std::uint32_t kForgerDomain = 83;
constexpr std::uint32_t kServerDomain = 84;
constexpr std::uint32_t kTopicsDomain = 85;
constexpr std::uint32_t kMissingDomain = 86;
constexpr std::uint32_t kLaxIntruderDomain = 90;
constexpr std::uint32_t kLaxRobotDomain = 91;
constexpr std::uint32_t kPlainWireDomain = 92;
constexpr std::uint32_t kSecureWireDomain = 93;

// How long an attack that should fail is given: far longer than the same attack takes to
// succeed on either link (under a second on this machine, the secure handshake included).
constexpr auto kAttackWindow = 6s;
// The bound on an attack, or the server, that should succeed.
constexpr auto kSuccessBound = 30s;

std::string plain_config() {
  return "file://" + source_path("deploy/cyclonedds-loopback.xml");
}
std::string secure_config() {
  return "file://" + source_path("deploy/cyclonedds-loopback-secure.xml");
}

// The test PKI, made once per process (SecureLink's suite set-up).
std::string g_pki;

// A copy of the secure file (in the test PKI's directory) whose only change is its access
// control plugin: the lax one of tests/dds/lax_access_control.cpp, `which` "local" never
// refusing this participant's own topics, writers and readers, "remote" never refusing a
// peer's. Made once per `which`.
std::string lax_config(const std::string& which) {
  const std::string builtin =
      "<Library path=\"dds_security_ac\" initFunction=\"init_access_control\" "
      "finalizeFunction=\"finalize_access_control\" />";
  const std::string lax = "<Library path=\"" SITUATE_LAX_AC "\" initFunction=\"init_lax_" + which +
                          "_access_control\" finalizeFunction=\"finalize_lax_access_control\" />";
  const std::string path = g_pki + "/cyclonedds-lax-" + which + ".xml";
  if (!fs::exists(path)) {
    std::ifstream in(source_path("deploy/cyclonedds-loopback-secure.xml"));
    std::stringstream text;
    text << in.rdbuf();
    std::string xml = text.str();
    const std::size_t at = xml.find(builtin);
    if (at == std::string::npos)
      throw std::runtime_error("no builtin access control in the secure file");
    xml.replace(at, builtin.size(), lax);
    std::ofstream(path) << xml;
  }
  return "file://" + path;
}

// The identity directory of `who` (server, robot, intruder, forger).
std::string identity(const std::string& who) {
  return g_pki + "/" + who;
}

// A domain of this process on `id` with `config`; with the secure file, as `who` (Cyclone
// expands SITUATE_DDS_SECURITY when the domain is created).
DdsDomain domain_as(std::uint32_t id, const std::string& config, const std::string& who = "") {
  if (!who.empty()) ::setenv("SITUATE_DDS_SECURITY", identity(who).c_str(), 1);
  DdsDomain d(id, config);
  ::unsetenv("SITUATE_DDS_SECURITY");
  return d;
}

// situate-sim's environment for the secure link with the robot's identity.
testing::SimProcessOptions secure_robot() {
  return {
      {}, {"CYCLONEDDS_URI=" + secure_config(), "SITUATE_DDS_SECURITY=" + identity("robot")}, {}};
}

std::string partition_for(const std::string& test) {
  return "secure-" + test + "-" + std::to_string(::getpid());
}

// What an attack achieved.
struct Attack {
  bool refused_locally = false;      // this process's own DDS refused its writer or reader
  std::uint32_t robot_readers = 0;   // the most robot goal readers its writer matched
  bool answered = false;             // a NavigationResult with the attack's id came back
  std::string at;                    // where that result says the robot is
  int statuses = 0, heartbeats = 0;  // the robot's samples it read
  int goals_written = 0;             // goals its own DDS accepted to send (dds_write 0)
  // It discovered the robot's goal reader: on the secure link the robot's discovery is
  // encrypted, so only a participant the robot authenticated and let join can read it.
  bool saw_robot_goal_reader = false;
  bool succeeded() const { return answered && statuses > 0 && heartbeats > 0; }
};

// Whether the subscriptions `builtin` (a reader of DCPSSubscription) has discovered include one
// on `topic_name`.
bool discovered_reader_on(dds_entity_t builtin, const char* topic_name) {
  constexpr int kBatch = 32;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  const dds_return_t n = dds_read(builtin, samples, infos, kBatch, kBatch);
  bool found = false;
  for (int i = 0; i < n; ++i) {
    const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    found |=
        infos[i].valid_data && e->topic_name != nullptr && std::string(e->topic_name) == topic_name;
  }
  if (n > 0) dds_return_loan(builtin, samples, n);
  return found;
}

// The attack, from a participant on domain `id` (created beforehand with the
// attacker's configuration): in the robot's partition, write NavigationGoal{warehouse} every
// 200 ms (and, with `engage_stop`, an engaged emergency stop beside it) and read the status
// and the heartbeat, until the robot answered and was read, or `window` passed.
Attack attack(std::uint32_t id, const std::string& partition, std::chrono::milliseconds window,
              bool engage_stop = false) {
  Attack a;
  try {
    Participant p(id);
    const Entity subscriptions(
        dds_create_reader(p.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
        "create reader on DCPSSubscription");
    Publisher pub(p, partition_qos(partition));
    Subscriber sub(p, partition_qos(partition));
    Topic<situate_wire_NavigationGoal> goal_topic(p, topic::kNavigationGoal, command_qos());
    Topic<situate_wire_NavigationResult> result_topic(p, topic::kNavigationResult, result_qos());
    Topic<situate_wire_RobotStatus> status_topic(p, topic::kStatus, status_qos());
    Topic<situate_wire_Heartbeat> beat_topic(p, topic::kHeartbeat, heartbeat_qos());
    Writer<situate_wire_NavigationGoal> goals(pub, goal_topic, command_qos());
    Reader<situate_wire_NavigationResult> results(sub, result_topic, result_qos());
    Reader<situate_wire_RobotStatus> status(sub, status_topic, status_qos());
    Reader<situate_wire_Heartbeat> beats(sub, beat_topic, heartbeat_qos());
    std::optional<Topic<situate_wire_SafetyCommand>> safety_topic;
    std::optional<Writer<situate_wire_SafetyCommand>> stops;
    if (engage_stop) {
      safety_topic.emplace(p, topic::kSafety, safety_qos());
      stops.emplace(pub, *safety_topic, safety_qos());
    }

    const std::uint64_t id_sent = 0xbad0000000000000ULL | std::random_device{}();
    std::string warehouse = "warehouse", intruder = "intruder", reason = "attack";
    const auto until = Clock::now() + window;
    auto next_write = Clock::now();
    while (Clock::now() < until && !a.succeeded()) {
      a.robot_readers = std::max(a.robot_readers, goals.matched());
      a.saw_robot_goal_reader = a.saw_robot_goal_reader ||
                                discovered_reader_on(subscriptions.get(), topic::kNavigationGoal);
      if (!a.answered && Clock::now() >= next_write) {
        situate_wire_NavigationGoal g{};
        g.command_id = id_sent;
        g.location = wire_str(warehouse);
        g.timeout_ms = 10000;
        if (goals.write(g) == DDS_RETCODE_OK) ++a.goals_written;
        if (stops)
          stops->write(situate_wire_SafetyCommand{true, wire_str(intruder), wire_str(reason)});
        next_write = Clock::now() + 200ms;
      }
      results.take_each([&](const situate_wire_NavigationResult& r) {
        if (r.command_id != id_sent) return;
        a.answered = true;
        a.at = from_wire(r.at);
      });
      a.statuses += static_cast<int>(status.take_each([](const situate_wire_RobotStatus&) {}));
      a.heartbeats += static_cast<int>(beats.take_each([](const situate_wire_Heartbeat&) {}));
      std::this_thread::sleep_for(20ms);
    }
  } catch (const DdsError& e) {
    if (e.code() != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) throw;
    a.refused_locally = true;
  }
  return a;
}

// The server's view on the secure link: DdsRobot (as situate-server runs it) with the
// server's identity finds the robot, reads where it is, and commands a move and a search.
struct ServerView {
  bool found = false;
  std::string at;  // where the robot's status put it when found
  bool commands_work = false;
};
ServerView the_server_finds_it(std::uint32_t id, const std::string& partition) {
  ServerView v;
  const DdsDomain d = domain_as(id, secure_config(), "server");
  DdsRobotOptions o;
  o.domain = id;
  o.partition = partition;
  DdsRobot robot(o);  // destroyed before the domain
  v.found = robot.wait_for_robot(kSuccessBound);
  if (!v.found) return v;
  // The robot's status is kept for late joiners (transient local), but it may come a moment
  // after the heartbeat that made the link alive.
  const auto until = Clock::now() + kSuccessBound;
  std::optional<RobotStatusView> st;
  while (!(st = robot.status()) && Clock::now() < until) std::this_thread::sleep_for(10ms);
  v.at = st.value_or(RobotStatusView{}).at;
  v.commands_work = robot.move("shelf1").ok() && robot.search("soup").ok();
  return v;
}

class SecureLink : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char tmpl[] = "/tmp/situate-pki-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    g_pki = tmpl;
    const std::string cmd = "bash " + source_path("deploy/security/make-test-pki.sh") +
                            " --with-intruders " + g_pki + "/pki > " + g_pki + "/make.log 2>&1";
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << cmd;
    g_pki += "/pki";
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    if (!g_pki.empty()) fs::remove_all(fs::path(g_pki).parent_path(), ec);
  }
};

// What a control sees: its goal reached the robot, which drove to the warehouse and answered,
// and it read the robot's status and heartbeat.
void expect_the_attack_worked(const Attack& a) {
  EXPECT_FALSE(a.refused_locally);
  EXPECT_GT(a.robot_readers, 0u);
  EXPECT_TRUE(a.answered);
  EXPECT_EQ(a.at, "warehouse");
  EXPECT_GT(a.statuses, 0);
  EXPECT_GT(a.heartbeats, 0);
}

// The control: on the plain link the attack the issue reported works, with this code.
TEST_F(SecureLink, OnThePlainLinkAnyoneCommandsAndReadsTheRobot) {
  const std::string partition = partition_for("plain");
  testing::SimProcess sim(kPlainDomain, partition);  // the test's plain CYCLONEDDS_URI
  const DdsDomain d = domain_as(kPlainDomain, plain_config());
  const Attack a = attack(kPlainDomain, partition, kSuccessBound);
  expect_the_attack_worked(a);
}

// The control on the secure link: the same attack with the server's identity works, so what
// refuses the others below is their credentials, not this code or the handshake's time.
TEST_F(SecureLink, TheServersIdentityCommandsAndReadsTheRobot) {
  const std::string partition = partition_for("server");
  testing::SimProcess sim(kServerDomain, partition, secure_robot());
  const DdsDomain d = domain_as(kServerDomain, secure_config(), "server");
  const Attack a = attack(kServerDomain, partition, kSuccessBound);
  expect_the_attack_worked(a);
}

// (a) A participant without credentials (the plain file) is never matched: its goal reaches
// no reader, it reads nothing, and the robot is still where it started.
TEST_F(SecureLink, WithoutCredentialsNoOneCommandsOrReadsTheRobot) {
  const std::string partition = partition_for("nocreds");
  testing::SimProcess sim(kNoCredentialsDomain, partition, secure_robot());
  Attack a;
  {
    const DdsDomain d = domain_as(kNoCredentialsDomain, plain_config());
    a = attack(kNoCredentialsDomain, partition, kAttackWindow);
  }
  EXPECT_FALSE(a.refused_locally);  // its own DDS has no security: only the robot refuses it
  EXPECT_EQ(a.robot_readers, 0u);
  EXPECT_FALSE(a.answered) << a.at;
  EXPECT_EQ(a.statuses, 0);
  EXPECT_EQ(a.heartbeats, 0);
  const ServerView v = the_server_finds_it(kNoCredentialsDomain, partition);
  ASSERT_TRUE(v.found);
  EXPECT_EQ(v.at, "customer");  // never moved to the warehouse
  EXPECT_TRUE(v.commands_work);
}

// (b) A valid certificate of the same CA with validly signed permissions that grant nothing of
// Situate's: its own DDS refuses the goal writer and the readers.
TEST_F(SecureLink, AValidCertificateWithoutPermissionCannotCommandOrRead) {
  const std::string partition = partition_for("intruder");
  testing::SimProcess sim(kIntruderDomain, partition, secure_robot());
  Attack a;
  {
    const DdsDomain d = domain_as(kIntruderDomain, secure_config(), "intruder");
    a = attack(kIntruderDomain, partition, kAttackWindow);
  }
  EXPECT_TRUE(a.refused_locally);
  EXPECT_FALSE(a.answered);
  EXPECT_EQ(a.statuses + a.heartbeats, 0);
  const ServerView v = the_server_finds_it(kIntruderDomain, partition);
  ASSERT_TRUE(v.found);
  EXPECT_EQ(v.at, "customer");
  EXPECT_TRUE(v.commands_work);
}

// (b') The same certificate with permissions for every topic, signed by a CA of its own (which
// its own DDS trusts, so it starts): the robot checks them against the real permissions CA
// and never matches it.
TEST_F(SecureLink, PermissionsSignedByAnotherCaAreRefusedByTheRobot) {
  const std::string partition = partition_for("forger");
  testing::SimProcess sim(kForgerDomain, partition, secure_robot());
  Attack a;
  {
    const DdsDomain d = domain_as(kForgerDomain, secure_config(), "forger");
    a = attack(kForgerDomain, partition, kAttackWindow);
  }
  EXPECT_FALSE(a.refused_locally);  // it believes itself allowed
  EXPECT_EQ(a.robot_readers, 0u);
  EXPECT_FALSE(a.answered) << a.at;
  EXPECT_EQ(a.statuses, 0);
  EXPECT_EQ(a.heartbeats, 0);
  const ServerView v = the_server_finds_it(kForgerDomain, partition);
  ASSERT_TRUE(v.found);
  EXPECT_EQ(v.at, "customer");
  EXPECT_TRUE(v.commands_work);
}

// (b'') The intruder's certificate and validly signed permissions (nothing of Situate's) on a
// DDS that ignores its own access control (the lax plugin's "local": its topics, writers and
// readers are never refused), so its goals and an engaged emergency stop go out: the robot
// authenticates it and lets it join (it reads the robot's encrypted discovery), then checks
// its permissions itself and never matches its writers or readers. The robot is where it was,
// answered nothing and is not stopped.
TEST_F(SecureLink, TheRobotRefusesAnAuthenticatedIntruderThatIgnoresItsOwnPermissions) {
  const std::string partition = partition_for("lax-intruder");
  testing::SimProcess sim(kLaxIntruderDomain, partition, secure_robot());
  Attack a, stop;
  {
    const DdsDomain d = domain_as(kLaxIntruderDomain, lax_config("local"), "intruder");
    a = attack(kLaxIntruderDomain, partition, kAttackWindow);
    // Then the goals again with an engaged emergency stop beside them (after the goals alone,
    // so that a stop let through cannot hide a move let through).
    stop = attack(kLaxIntruderDomain, partition, kAttackWindow / 2, true);
  }
  for (const Attack& x : {a, stop}) {
    EXPECT_FALSE(x.refused_locally);  // its own DDS let it make every writer and reader
    EXPECT_GT(x.goals_written, 0);
    EXPECT_TRUE(x.saw_robot_goal_reader);  // authenticated: the refusal is the permissions'
    EXPECT_FALSE(x.answered) << x.at;
    EXPECT_EQ(x.statuses, 0);
    EXPECT_EQ(x.heartbeats, 0);
  }
  const ServerView v = the_server_finds_it(kLaxIntruderDomain, partition);
  ASSERT_TRUE(v.found);
  EXPECT_EQ(v.at, "customer");   // never moved to the warehouse
  EXPECT_TRUE(v.commands_work);  // and not stopped by the intruder's emergency stop
}

// The control of (b''): the same intruder against a robot whose DDS does not check a peer's
// permissions (the lax plugin's "remote") moves it and reads it, so what refuses the intruder
// above is the robot's own check of its permissions.
TEST_F(SecureLink, AnIntruderThatIgnoresItsPermissionsMovesARobotThatDoesNotCheckThem) {
  const std::string partition = partition_for("lax-robot");
  testing::SimProcess sim(
      kLaxRobotDomain, partition,
      {{},
       {"CYCLONEDDS_URI=" + lax_config("remote"), "SITUATE_DDS_SECURITY=" + identity("robot")},
       {}});
  const DdsDomain d = domain_as(kLaxRobotDomain, lax_config("local"), "intruder");
  const Attack a = attack(kLaxRobotDomain, partition, kSuccessBound);
  expect_the_attack_worked(a);
}

// What a capture on lo saw while the server's DdsRobot said a marker to the robot on domain
// `id` (its DDS on `config`, as `who`).
struct Overheard {
  std::string error;            // why there was no capture ("" when there was)
  bool heard = false;           // the robot acknowledged the say
  std::size_t datagrams = 0;    // UDP datagrams to the domain's ports
  std::size_t secure_rtps = 0;  // of them, RTPS messages whose first submessage is SRTPS_PREFIX
  std::size_t with_marker = 0;  // of them, those holding the marker's bytes
};

// SITUATE_REQUIRE_ROOT_TESTS=1 (CI, as root: .ci/run): a capture that cannot be made fails
// the test instead of skipping it.
bool root_tests_required() {
  const char* v = std::getenv("SITUATE_REQUIRE_ROOT_TESTS");
  return v != nullptr && std::string(v) == "1";
}

Overheard say_a_marker(std::uint32_t id, const std::string& partition, const std::string& config,
                       const std::string& who) {
  Overheard o;
  // Nobody else sends it: random, and made only here.
  std::mt19937_64 random{std::random_device{}()};
  const std::string marker = "situate-wire-marker-" + std::to_string(random());
  // Cyclone's default port mapping: domain d uses UDP ports 7400 + 250 d ... + 249.
  const auto first = static_cast<std::uint16_t>(7400 + 250 * id);
  testing::LoopbackCapture capture(first, static_cast<std::uint16_t>(first + 250));
  if (!capture.available()) {
    o.error = capture.error();
    return o;
  }
  {
    const DdsDomain d = domain_as(id, config, who);
    DdsRobotOptions opt;
    opt.domain = id;
    opt.partition = partition;
    DdsRobot robot(opt);
    if (robot.wait_for_robot(kSuccessBound)) o.heard = robot.say(marker).ok();
  }
  constexpr unsigned char kSrtpsPrefix = 0x33;  // DDS Security 1.1, 7.3.7.3
  for (const std::string& p : capture.stop()) {
    ++o.datagrams;
    if (p.size() > 20 && p.compare(0, 4, "RTPS") == 0 &&
        static_cast<unsigned char>(p[20]) == kSrtpsPrefix)
      ++o.secure_rtps;
    if (p.find(marker) != std::string::npos) ++o.with_marker;
  }
  return o;
}

// The control of encryption: on the plain link the marker the server says is in the captured
// datagrams, in clear.
TEST_F(SecureLink, OnThePlainLinkACommandsTextIsOnTheWireInClear) {
  const std::string partition = partition_for("wire-plain");
  testing::SimProcess sim(kPlainWireDomain, partition);
  const Overheard o = say_a_marker(kPlainWireDomain, partition, plain_config(), "");
  if (!o.error.empty()) {
    if (root_tests_required()) FAIL() << "no capture on lo: " << o.error;
    GTEST_SKIP() << "no capture on lo (needs root): " << o.error;
  }
  EXPECT_TRUE(o.heard);
  EXPECT_GT(o.datagrams, 0u);
  EXPECT_EQ(o.secure_rtps, 0u);
  EXPECT_GT(o.with_marker, 0u);
  std::printf("plain link on lo: %zu datagrams, %zu of them SRTPS, %zu with the marker\n",
              o.datagrams, o.secure_rtps, o.with_marker);
}

// Encryption: on the secure link the robot hears the same say, the link's datagrams are on lo
// as secure RTPS, and none holds the marker.
TEST_F(SecureLink, OnTheSecureLinkNoCommandsTextIsOnTheWire) {
  const std::string partition = partition_for("wire-secure");
  testing::SimProcess sim(kSecureWireDomain, partition, secure_robot());
  const Overheard o = say_a_marker(kSecureWireDomain, partition, secure_config(), "server");
  if (!o.error.empty()) {
    if (root_tests_required()) FAIL() << "no capture on lo: " << o.error;
    GTEST_SKIP() << "no capture on lo (needs root): " << o.error;
  }
  EXPECT_TRUE(o.heard);
  EXPECT_GT(o.secure_rtps, 0u);
  EXPECT_EQ(o.with_marker, 0u) << "of " << o.datagrams << " datagrams";
  std::printf("secure link on lo: %zu datagrams, %zu of them SRTPS, %zu with the marker\n",
              o.datagrams, o.secure_rtps, o.with_marker);
}

// Which participant may write which topic: only the server the commands, the safety topic and
// the simulator's controls; only the robot the results, status, heartbeat and the rest; and
// read only what the other writes. The intruder may do neither.
template <class T>
bool may_write(std::uint32_t id, const char* name, const Qos& qos) {
  try {
    Participant p(id);
    Publisher pub(p, partition_qos("topics"));
    Topic<T> t(p, name, qos);
    Writer<T> w(pub, t, qos);
    return true;
  } catch (const DdsError& e) {
    if (e.code() != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) throw;
    // The refusal names the topic and says why (what situate-server and situate-sim log).
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("DDS Security permissions"), std::string::npos)
        << e.what();
    return false;
  }
}

template <class T>
bool may_read(std::uint32_t id, const char* name, const Qos& qos) {
  try {
    Participant p(id);
    Subscriber sub(p, partition_qos("topics"));
    Topic<T> t(p, name, qos);
    Reader<T> r(sub, t, qos);
    return true;
  } catch (const DdsError& e) {
    if (e.code() != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) throw;
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    return false;
  }
}

TEST_F(SecureLink, EachIdentityWritesAndReadsOnlyItsSidesTopics) {
  struct Expect {
    const char* who;
    bool commands;  // goal, manipulation, safety, sim control
    bool reports;   // results, status, heartbeat, sim truth
  };
  for (const Expect e : {Expect{"server", true, false}, Expect{"robot", false, true},
                         Expect{"intruder", false, false}}) {
    SCOPED_TRACE(e.who);
    const DdsDomain d = domain_as(kTopicsDomain, secure_config(), e.who);
    const std::uint32_t id = kTopicsDomain;
    EXPECT_EQ(may_write<situate_wire_NavigationGoal>(id, topic::kNavigationGoal, command_qos()),
              e.commands);
    EXPECT_EQ(
        may_write<situate_wire_ManipulationCommand>(id, topic::kManipulationCommand, command_qos()),
        e.commands);
    EXPECT_EQ(may_write<situate_wire_SafetyCommand>(id, topic::kSafety, safety_qos()), e.commands);
    EXPECT_EQ(may_write<situate_wire_SimControl>(id, topic::kSimControl, command_qos()),
              e.commands);
    EXPECT_EQ(may_write<situate_wire_NavigationResult>(id, topic::kNavigationResult, result_qos()),
              e.reports);
    EXPECT_EQ(may_write<situate_wire_RobotStatus>(id, topic::kStatus, status_qos()), e.reports);
    EXPECT_EQ(may_write<situate_wire_Heartbeat>(id, topic::kHeartbeat, heartbeat_qos()), e.reports);
    EXPECT_EQ(may_write<situate_wire_SimTruth>(id, topic::kSimTruth, status_qos()), e.reports);
    // And reads only the other side's: the robot its commands, the server its reports.
    EXPECT_EQ(may_read<situate_wire_NavigationGoal>(id, topic::kNavigationGoal, command_qos()),
              e.reports);
    EXPECT_EQ(may_read<situate_wire_SafetyCommand>(id, topic::kSafety, safety_qos()), e.reports);
    EXPECT_EQ(may_read<situate_wire_RobotStatus>(id, topic::kStatus, status_qos()), e.commands);
    EXPECT_EQ(may_read<situate_wire_Heartbeat>(id, topic::kHeartbeat, heartbeat_qos()), e.commands);
    EXPECT_EQ(may_read<situate_wire_PerceptionResult>(id, topic::kPerceptionResult, result_qos()),
              e.commands);
  }
}

// A credential file that is not there: situate-sim refuses to start (exit 1) and its log names
// the file; no robot comes up unauthenticated.
TEST_F(SecureLink, AMissingCredentialFileIsNamedAndTheRobotDoesNotStart) {
  const std::string dir = g_pki + "/robot-without-certificate";
  fs::create_directory(dir);
  for (const char* f : {"identity_ca.pem", "identity.key", "permissions_ca.pem", "governance.p7s",
                        "permissions.p7s"})
    fs::copy_file(identity("robot") + "/" + f, dir + "/" + f);
  const std::string log = g_pki + "/missing.log";
  testing::SimProcess sim(
      kMissingDomain, partition_for("missing"),
      {{}, {"CYCLONEDDS_URI=" + secure_config(), "SITUATE_DDS_SECURITY=" + dir}, log});
  const int status = sim.wait_exit(30s);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find(dir + "/identity.pem"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace situate::dds
