// The ros2 profile (robot/dds/core/profile.hpp): DdsRobot against SimNode, both on ROS 2's names
// and types, in the same process; and DdsRobot against a fake Nav2: a peer that creates its
// endpoints as a ROS 2 node on rmw_cyclonedds_cpp would (the names spelt out here, not taken
// from the profile; ROS 2's default QoS; no partition), which accepts, rejects and cancels
// navigation goals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "robot/dds/core/dds_robot.hpp"
#include "robot/dds/ros2/ros2_topics.hpp"
#include "robot/dds/ros2/ros2_wire.hpp"
#include "robot/sim/sim_node.hpp"
#include "schemas/json_schema.hpp"
#include "tests/robot/run_support.hpp"

namespace situate::dds {
namespace {

using namespace std::chrono_literals;

constexpr std::uint32_t kDomain = 71;  // the in-process DDS tests' own domain

// A robot name of this test and process alone (a ROS name: letters, digits, underscores).
std::string unique_robot(const std::string& test) {
  return "ros2_" + test + "_" + std::to_string(::getpid());
}

DdsRobotOptions ros2_options(const std::string& robot, const Domain& domain) {
  DdsRobotOptions o;
  o.domain = kDomain;
  o.partition = robot;
  o.profile = DdsProfile::kRos2;
  o.places = place_poses(domain);
  o.lost_after = 2000ms;
  return o;
}

struct Ros2InProcess : ::testing::Test {
  Domain domain = testing::shipped_domain("supermarket");
  sim::SimWorld world{domain, testing::shipped_world("paper.json", domain)};
  std::string name = unique_robot(::testing::UnitTest::GetInstance()->current_test_info()->name());
  sim::SimNode node{world, domain, kDomain, name, sim::SimNodeOptions{0.0, DdsProfile::kRos2}};
  DdsRobot robot{ros2_options(name, domain)};

  void SetUp() override {
    node.start();
    ASSERT_TRUE(robot.wait_for_robot(10s)) << "robot never matched: " << to_string(robot.link());
  }
};

TEST(Ros2Names, NamespacesAreRosNames) {
  EXPECT_EQ(ros2_namespace("golem"), "/golem");
  EXPECT_EQ(ros2_namespace("sim-42"), "/sim_42");
  EXPECT_EQ(ros2_namespace("3po"), "/_3po");
  EXPECT_EQ(ros2::request_topic("/golem", ros2::action_service("navigate_to_pose", "send_goal")),
            "rq/golem/navigate_to_pose/_action/send_goalRequest");
  EXPECT_EQ(ros2::action_topic("/golem", "navigate_to_pose", "status"),
            "rt/golem/navigate_to_pose/_action/status");
  EXPECT_EQ(
      std::string(TopicType<nav2_msgs_action_dds__NavigateToPose_SendGoal_Request_>::descriptor()
                      .m_typename),
      "nav2_msgs::action::dds_::NavigateToPose_SendGoal_Request_");
  EXPECT_EQ(
      std::string(TopicType<diagnostic_msgs_msg_dds__DiagnosticArray_>::descriptor().m_typename),
      "diagnostic_msgs::msg::dds_::DiagnosticArray_");
  EXPECT_EQ(parse_dds_profile("ros2"), DdsProfile::kRos2);
  EXPECT_EQ(parse_dds_profile("situate"), DdsProfile::kSituate);
  EXPECT_FALSE(parse_dds_profile("ros"));
}

TEST_F(Ros2InProcess, ThePapersCommandsGoOverRos2) {
  EXPECT_EQ(robot.link(), RobotLink::kAlive);
  const auto moved = robot.move("shelf1");
  ASSERT_TRUE(moved.ok()) << moved.detail;
  auto seen = robot.search("soda");
  EXPECT_EQ(seen.failure, FailureKind::kNotFound) << seen.detail;
  EXPECT_EQ(seen.seen, (std::vector<std::string>{"soup", "beer"}));
  auto g = robot.grasp("soup");
  ASSERT_TRUE(g.ok()) << g.detail;
  EXPECT_FALSE(g.arm.empty());
  ASSERT_TRUE(robot.move("shelf2").ok());
  ASSERT_TRUE(robot.release("soup").ok());
  EXPECT_TRUE(robot.say("here is your soup").ok());
  EXPECT_TRUE(robot.face(Emotion::kHappy, 0.8).ok());
  const auto skill = robot.skill("sweep", {Term("door")});
  EXPECT_EQ(skill.failure, FailureKind::kOther) << "the supermarket has no sweep: " << skill.detail;
  // The status (situate_msgs/RobotStatus) shows where the robot is.
  for (int i = 0; i < 100 && !(robot.status() && robot.status()->at == "shelf2"); ++i)
    std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(robot.status());
  EXPECT_EQ(robot.status()->at, "shelf2");
  auto lock = node.lock_world();
  EXPECT_EQ(world.contents("shelf2"), (std::vector<std::string>{"cereal", "soup"}));
  EXPECT_EQ(world.log(),
            (std::vector<std::string>{"move(shelf1)", "search(soda)", "grasp(soup)", "move(shelf2)",
                                      "release(soup)", "sweep(door)"}));
  EXPECT_EQ(world.said(), (std::vector<std::string>{"here is your soup"}));
}

// A NavigateToPose goal carries a pose, not a place: a pose at no place of the robot's map is
// rejected (send_goal's accepted false), and the move fails as navigation.
TEST_F(Ros2InProcess, AGoalAtNoPlaceIsRejected) {
  auto o = ros2_options(name, domain);
  o.places["shelf3"].x += 5.0;
  DdsRobot wrong(o);
  ASSERT_TRUE(wrong.wait_for_robot(10s));
  const auto r = wrong.move("shelf3");
  EXPECT_EQ(r.failure, FailureKind::kNavigationFailed);
  EXPECT_NE(r.detail.find("rejected"), std::string::npos) << r.detail;
}

// The two profiles never meet: a commander on the situate profile finds no robot there.
TEST_F(Ros2InProcess, TheSituateProfileDoesNotSeeIt) {
  DdsRobotOptions o;
  o.domain = kDomain;
  o.partition = name;
  DdsRobot other(o);
  EXPECT_FALSE(other.wait_for_robot(1500ms));
  EXPECT_EQ(other.link(), RobotLink::kNeverSeen);
}

// ---- A fake Nav2 -----------------------------------------------------------------------------
using SendGoalRequest = nav2_msgs_action_dds__NavigateToPose_SendGoal_Request_;
using SendGoalResponse = nav2_msgs_action_dds__NavigateToPose_SendGoal_Response_;
using GetResultRequest = nav2_msgs_action_dds__NavigateToPose_GetResult_Request_;
using Diagnostics = diagnostic_msgs_msg_dds__DiagnosticArray_;

// ROS 2's default QoS (rmw_qos_profile_default, and services'): reliable, volatile, keep last 10.
Qos ros_default() {
  return Qos().reliable().volatile_durability().keep_last(10);
}

enum class Answer { kSucceed, kReject, kCancel, kAbort, kLateAccept };

// A ROS 2 node in namespace /<robot>: its diagnostics say it is alive every 100 ms, and its
// navigate_to_pose action server, Nav2's of ROS 2 distribution D, answers each goal by its place
// in `plan`: accepted and succeeded, rejected, accepted and cancelled (as Nav2 ends a goal its
// operator cancelled), accepted and aborted, or accepted 1.5 s late (and then succeeded). It
// counts the cancel_goal requests for goals it has accepted. Its result is D's: Jazzy's says why
// (error_code, error_msg), Iron's has only the code, Humble's nothing (std_msgs/Empty).
template <Ros2Distro D>
class FakeNav2 {
 public:
  using GetResultResponse = ros2::NavigateToPoseReply<D>;

  FakeNav2(const std::string& robot, std::vector<Answer> plan)
      : ns_("/" + robot),
        plan_(std::move(plan)),
        pub_(participant_, Qos()),
        sub_(participant_, Qos()),
        diag_topic_(participant_, "rt" + ns_ + "/diagnostics", ros_default()),
        goal_topic_(participant_, "rq" + ns_ + "/navigate_to_pose/_action/send_goalRequest",
                    ros_default()),
        accept_topic_(participant_, "rr" + ns_ + "/navigate_to_pose/_action/send_goalReply",
                      ros_default()),
        ask_topic_(participant_, "rq" + ns_ + "/navigate_to_pose/_action/get_resultRequest",
                   ros_default()),
        cancel_topic_(participant_, "rq" + ns_ + "/navigate_to_pose/_action/cancel_goalRequest",
                      ros_default()),
        result_topic_(participant_, "rr" + ns_ + "/navigate_to_pose/_action/get_resultReply",
                      ros_default()),
        diag_(pub_, diag_topic_, ros_default()),
        goals_(sub_, goal_topic_, ros_default()),
        accept_(pub_, accept_topic_, ros_default()),
        asks_(sub_, ask_topic_, ros_default()),
        cancels_(sub_, cancel_topic_, ros_default()),
        results_(pub_, result_topic_, ros_default()),
        thread_([this] { serve(); }) {}
  ~FakeNav2() {
    stop_.store(true);
    thread_.join();
  }
  FakeNav2(const FakeNav2&) = delete;
  FakeNav2& operator=(const FakeNav2&) = delete;

  int goals() const { return goals_seen_.load(); }
  // The USER_DATA of the writer of the last goal (rmw_cyclonedds_cpp's "clientid=<id>;").
  std::string user_data() const {
    std::lock_guard lock(mu_);
    return user_data_;
  }
  double last_x() const { return last_x_.load(); }
  // cancel_goal requests for a goal accepted by then.
  int cancels_of_accepted() const { return cancels_of_accepted_.load(); }

 private:
  void serve() {
    std::uint64_t seq = 0;
    while (!stop_.load()) {
      beat(++seq);
      goals_.take_each([&](const SendGoalRequest& q, const dds_sample_info_t& info) {
        note_user_data(info.publication_handle);
        const std::size_t i = static_cast<std::size_t>(goals_seen_++);
        const Answer a = i < plan_.size() ? plan_[i] : Answer::kSucceed;
        last_x_.store(q.goal.pose.pose.position.x);
        SendGoalResponse r{};
        r.client_guid = q.client_guid;
        r.sequence_number = q.sequence_number;
        r.accepted = a != Answer::kReject;
        if (a == Answer::kLateAccept) {
          late_.push_back({std::chrono::steady_clock::now() + 1500ms, r, key(q.goal_id)});
          return;
        }
        accept_.write(r);
        if (r.accepted) answers_[key(q.goal_id)] = a;
      });
      while (!late_.empty() && late_.front().due <= std::chrono::steady_clock::now()) {
        accept_.write(late_.front().reply);
        answers_[late_.front().goal] = Answer::kSucceed;
        late_.pop_front();
      }
      cancels_.take_each([&](const action_msgs_srv_dds__CancelGoal_Request_& q) {
        if (answers_.count(key(q.goal_info.goal_id))) ++cancels_of_accepted_;
      });
      asks_.take_each([&](const GetResultRequest& q) {
        const auto it = answers_.find(key(q.goal_id));
        if (it == answers_.end()) return;
        GetResultResponse r{};
        r.client_guid = q.client_guid;
        r.sequence_number = q.sequence_number;
        const Answer a = it->second;
        r.status = static_cast<std::int8_t>(a == Answer::kCancel  ? ros2::kStatusCanceled
                                            : a == Answer::kAbort ? ros2::kStatusAborted
                                                                  : ros2::kStatusSucceeded);
        if constexpr (D != Ros2Distro::kHumble)
          r.result.error_code = a == Answer::kAbort ? 9000 : 0;
        if constexpr (D == Ros2Distro::kJazzy)
          r.result.error_msg = const_cast<char*>(a == Answer::kCancel  ? "cancelled by the operator"
                                                 : a == Answer::kAbort ? "the door is locked"
                                                                       : "");
        results_.write(r);
      });
      std::this_thread::sleep_for(20ms);
    }
  }
  void beat(std::uint64_t seq) {
    if (seq % 5 != 1) return;  // every 100 ms
    const std::string robot = ns_.substr(1), n = std::to_string(seq);
    diagnostic_msgs_msg_dds__KeyValue_ kv{const_cast<char*>("seq"), const_cast<char*>(n.c_str())};
    diagnostic_msgs_msg_dds__DiagnosticStatus_ s{};
    s.name = const_cast<char*>("heartbeat");
    s.message = const_cast<char*>("alive");
    s.hardware_id = const_cast<char*>(robot.c_str());
    s.values._length = s.values._maximum = 1;
    s.values._buffer = &kv;
    Diagnostics d{};
    d.header.frame_id = const_cast<char*>("");
    d.status._length = d.status._maximum = 1;
    d.status._buffer = &s;
    diag_.write(d);
  }
  void note_user_data(dds_instance_handle_t writer) {
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(goals_.get(), writer);
    if (!e) return;
    void* raw = nullptr;
    std::size_t size = 0;
    if (dds_qget_userdata(e->qos, &raw, &size) && raw) {
      std::lock_guard lock(mu_);
      user_data_.assign(static_cast<const char*>(raw), size);
      dds_free(raw);
    }
    dds_delete_qos(e->qos);
    dds_free(e->topic_name);
    dds_free(e->type_name);
    dds_free(e);
  }
  static std::string key(const unique_identifier_msgs_msg_dds__UUID_& u) {
    return std::string(reinterpret_cast<const char*>(u.uuid), sizeof u.uuid);
  }

  std::string ns_;
  std::vector<Answer> plan_;
  Participant participant_{kDomain};
  Publisher pub_;
  Subscriber sub_;
  Topic<Diagnostics> diag_topic_;
  Topic<SendGoalRequest> goal_topic_;
  Topic<SendGoalResponse> accept_topic_;
  Topic<GetResultRequest> ask_topic_;
  Topic<action_msgs_srv_dds__CancelGoal_Request_> cancel_topic_;
  Topic<GetResultResponse> result_topic_;
  Writer<Diagnostics> diag_;
  Reader<SendGoalRequest> goals_;
  Writer<SendGoalResponse> accept_;
  Reader<GetResultRequest> asks_;
  Reader<action_msgs_srv_dds__CancelGoal_Request_> cancels_;
  Writer<GetResultResponse> results_;
  std::map<std::string, Answer> answers_;  // accepted goals, by UUID
  struct Late {
    std::chrono::steady_clock::time_point due;
    SendGoalResponse reply{};
    std::string goal;
  };
  std::deque<Late> late_;
  std::atomic<int> goals_seen_{0}, cancels_of_accepted_{0};
  std::atomic<double> last_x_{0.0};
  mutable std::mutex mu_;
  std::string user_data_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(Ros2FakeNav2, GoalsSucceedAreRejectedAndCancelled) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string name = unique_robot("nav2");
  FakeNav2<Ros2Distro::kJazzy> nav2(name, {Answer::kSucceed, Answer::kReject, Answer::kCancel});
  auto o = ros2_options(name, domain);
  o.stopped_hold = 0ms;
  DdsRobot robot(o);
  const auto ok = robot.move("shelf1");
  EXPECT_TRUE(ok.ok()) << ok.detail;
  EXPECT_DOUBLE_EQ(nav2.last_x(), o.places.at("shelf1").x) << "the goal is the place's pose";
  const auto rejected = robot.move("shelf2");
  EXPECT_EQ(rejected.failure, FailureKind::kNavigationFailed) << rejected.detail;
  EXPECT_NE(rejected.detail.find("rejected"), std::string::npos) << rejected.detail;
  const auto cancelled = robot.move("shelf3");
  EXPECT_EQ(cancelled.failure, FailureKind::kStopped) << cancelled.detail;
  EXPECT_EQ(cancelled.detail, "cancelled by the operator");
  EXPECT_EQ(nav2.goals(), 3);
  // As rmw_cyclonedds_cpp's, the client names itself in its writer's USER_DATA: a ROS 2 service
  // replies once it has matched that client's reply reader.
  const std::string id = nav2.user_data();
  ASSERT_EQ(id.rfind("clientid=", 0), 0U) << id;
  EXPECT_EQ(id.back(), ';') << id;
  EXPECT_EQ(std::count(id.begin(), id.end(), '.'), 15) << "16 bytes: " << id;
}

// A move given up before Nav2 accepted it (its acceptance comes after the timeout) is cancelled
// once the acceptance comes: the robot does not drive on untracked.
TEST(Ros2FakeNav2, ALateAcceptanceOfAGoalGivenUpIsCancelled) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string name = unique_robot("late");
  FakeNav2<Ros2Distro::kJazzy> nav2(name, {Answer::kLateAccept});
  auto o = ros2_options(name, domain);
  o.move_timeout = 500ms;
  DdsRobot robot(o);
  const auto r = robot.move("shelf1");
  EXPECT_EQ(r.failure, FailureKind::kOther) << r.detail;
  EXPECT_EQ(r.detail.rfind("timed out", 0), 0U) << r.detail;
  EXPECT_EQ(nav2.cancels_of_accepted(), 0) << "nothing was accepted yet";
  // The acceptance comes about 1 s later, with the commander idle: it is cancelled all the same.
  for (int i = 0; i < 100 && nav2.cancels_of_accepted() == 0; ++i)
    std::this_thread::sleep_for(50ms);
  EXPECT_EQ(nav2.cancels_of_accepted(), 1) << "the late acceptance was cancelled";
}

// Faces go as hri_msgs/Expression names them (its constants NEUTRAL "neutral", HAPPY "happy",
// SURPRISED "surprised", SAD "sad", ANGRY "angry", SCARED "scared"), read here by a ROS 2
// subscriber of the robot's; and a robot's side takes those names back.
TEST(Ros2Faces, ExpressionsAreHriMsgsNames) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string name = unique_robot("faces");
  FakeNav2<Ros2Distro::kJazzy> nav2(name, {});  // the robot's heartbeat
  Participant p(kDomain);
  Subscriber sub(p, Qos());
  Topic<hri_msgs_msg_dds__Expression_> topic(p, "rt/" + name + "/robot_face/expression",
                                             ros_default());
  Reader<hri_msgs_msg_dds__Expression_> faces(sub, topic, ros_default());
  DdsRobot robot(ros2_options(name, domain));
  for (int i = 0; i < 200 && (faces.matched() == 0 || robot.link() != RobotLink::kAlive); ++i)
    std::this_thread::sleep_for(10ms);
  const std::vector<std::pair<Emotion, std::string>> expected = {
      {Emotion::kNeutral, "neutral"}, {Emotion::kHappy, "happy"}, {Emotion::kSurprise, "surprised"},
      {Emotion::kSad, "sad"},         {Emotion::kAngry, "angry"}, {Emotion::kFear, "scared"}};
  std::vector<std::string> got;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    ASSERT_TRUE(robot.face(expected[k].first, 0.5).ok()) << expected[k].second;
    for (int i = 0; i < 200 && got.size() <= k; ++i) {
      faces.take_each(
          [&](const hri_msgs_msg_dds__Expression_& e) { got.emplace_back(e.expression); });
      std::this_thread::sleep_for(5ms);
    }
  }
  std::vector<std::string> names;
  names.reserve(expected.size());
  for (const auto& [emotion, expression] : expected) names.push_back(expression);
  EXPECT_EQ(got, names);
  for (const auto& [emotion, expression] : expected)
    EXPECT_EQ(ros2::emotion_of_expression(expression), emotion) << expression;
  EXPECT_FALSE(ros2::emotion_of_expression("surprise")) << "Situate's name, not hri_msgs'";
  EXPECT_FALSE(ros2::emotion_of_expression("disgusted")) << "no emotion of Situate's";
}

// ---- Namespaces and remapping ------------------------------------------------------------------
TEST(Ros2Names, NamespacesRootNestedAndRemapped) {
  EXPECT_EQ(Ros2Resolver("golem", {}).resolve("diagnostics"), "/golem/diagnostics");
  EXPECT_EQ(Ros2Resolver("sim-42", {}).resolve("robot_status"), "/sim_42/robot_status");
  EXPECT_EQ(Ros2Resolver("golem", {"/", {}}).resolve("navigate_to_pose"), "/navigate_to_pose");
  EXPECT_EQ(Ros2Resolver("golem", {"/site/floor2/golem", {}}).resolve("speech/say"),
            "/site/floor2/golem/speech/say");
  const Ros2Resolver r(
      "golem", {"/site/golem",
                {"diagnostics:=/diagnostics", "robot_status:=state", "navigate_to_pose:=nav/go"}});
  EXPECT_EQ(r.resolve("diagnostics"), "/diagnostics");
  EXPECT_EQ(r.resolve("robot_status"), "/site/golem/state");
  EXPECT_EQ(r.resolve("navigate_to_pose"), "/site/golem/nav/go");
  EXPECT_EQ(r.resolve("perceive"), "/site/golem/perceive");
  for (const char* ns : {"golem", "/golem/", "/a//b", "/3po", "/go-lem", "//"}) {
    EXPECT_FALSE(is_ros2_namespace(ns)) << ns;
    EXPECT_THROW(Ros2Resolver("golem", {ns, {}}), std::invalid_argument) << ns;
  }
  EXPECT_TRUE(is_ros2_namespace("/"));
  EXPECT_TRUE(is_ros2_namespace("/_3po/x_1"));
  for (const char* rule : {"diagnostic:=/d", "diagnostics=/d", "diagnostics:=", "diagnostics:=/",
                           "diagnostics:=a//b", "diagnostics:=/a/"}) {
    EXPECT_FALSE(parse_ros2_remap(rule)) << rule;
    EXPECT_THROW(Ros2Resolver("golem", {"", {rule}}), std::invalid_argument) << rule;
  }
  EXPECT_EQ(parse_ros2_remap("sim/truth:=/truth"),
            (std::pair<std::string, std::string>{"sim/truth", "/truth"}));
}

// The server's configuration takes remappings of exactly the profile's names (its schema's
// pattern names them, schemas/config.schema.json).
TEST(Ros2Names, TheConfigurationRemapsExactlyTheProfilesNames) {
  const auto schema = nlohmann::json::parse(schemas::config_schema_json);
  const std::string pattern =
      schema["properties"]["ros2_remap"]["items"]["pattern"].get<std::string>();
  const auto open = pattern.find('('), close = pattern.find(')');
  ASSERT_NE(close, std::string::npos) << pattern;
  std::set<std::string> in_schema;
  std::string names = pattern.substr(open + 1, close - open - 1) + "|";
  for (std::size_t at; (at = names.find('|')) != std::string::npos; names.erase(0, at + 1))
    in_schema.insert(names.substr(0, at));
  EXPECT_EQ(in_schema, std::set<std::string>(ros2::kNames.begin(), ros2::kNames.end()));
}

// The robot's latest status as a ROS 2 subscriber of topic `dds_topic` reads it.
std::string status_at(const std::string& dds_topic, std::chrono::milliseconds within) {
  Participant p(kDomain);
  Subscriber sub(p, Qos());
  const Qos latched = Qos().reliable().transient_local().keep_last(1);
  Topic<situate_msgs_msg_dds__RobotStatus_> topic(p, dds_topic, latched);
  Reader<situate_msgs_msg_dds__RobotStatus_> reader(sub, topic, latched);
  std::string at;
  for (auto until = std::chrono::steady_clock::now() + within;
       at.empty() && std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(10ms))
    reader.take_each([&](const situate_msgs_msg_dds__RobotStatus_& st) { at = st.at; });
  return at;
}

// situate-sim and the commander in the root namespace (where a stock single-robot Nav2 runs) and in
// a nested one: the paper's first commands go, on the DDS topics ROS 2 gives those namespaces.
TEST(Ros2Namespaces, RootAndNestedNamespaces) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string nested = "/site/floor2/" + unique_robot("nested");
  for (const std::string& ns : {std::string("/"), nested}) {
    sim::SimWorld world{domain, testing::shipped_world("paper.json", domain)};
    const std::string name = unique_robot("ns");
    sim::SimNodeOptions so{0.0, DdsProfile::kRos2};
    so.ros2_names.ns = ns;
    sim::SimNode node{world, domain, kDomain, name, so};
    node.start();
    auto o = ros2_options(name, domain);
    o.ros2_names.ns = ns;
    DdsRobot robot(o);
    ASSERT_TRUE(robot.wait_for_robot(10s)) << ns;
    const auto moved = robot.move("shelf1");
    ASSERT_TRUE(moved.ok()) << ns << ": " << moved.detail;
    EXPECT_EQ(robot.search("soda").seen, (std::vector<std::string>{"soup", "beer"})) << ns;
    const std::string dds_topic = ns == "/" ? "rt/robot_status" : "rt" + ns + "/robot_status";
    EXPECT_EQ(status_at(dds_topic, 5s), "shelf1") << dds_topic;
    // A commander in the robot's name's namespace (the default) does not find it.
    DdsRobot other(ros2_options(name, domain));
    EXPECT_FALSE(other.wait_for_robot(500ms)) << ns;
  }
}

// diagnostic_updater publishes on the absolute /diagnostics and names each status
// "<node>: <task>": with diagnostics remapped to /diagnostics, a status "golem_driver: heartbeat"
// of the robot's hardware_id is its heartbeat, and another robot's on the same topic is not.
TEST(Ros2Namespaces, TheHeartbeatFromDiagnosticUpdatersDiagnostics) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string name = unique_robot("updater");
  Participant p(kDomain);
  Publisher pub(p, Qos());
  Topic<Diagnostics> topic(p, "rt/diagnostics", ros_default());
  Writer<Diagnostics> diagnostics(pub, topic, ros_default());
  auto beat = [&](const std::string& hardware_id) {
    diagnostic_msgs_msg_dds__KeyValue_ kv{const_cast<char*>("seq"), const_cast<char*>("1")};
    diagnostic_msgs_msg_dds__DiagnosticStatus_ st{};
    st.name = const_cast<char*>("golem_driver: heartbeat");
    st.message = const_cast<char*>("alive");
    st.hardware_id = const_cast<char*>(hardware_id.c_str());
    st.values._length = st.values._maximum = 1;
    st.values._buffer = &kv;
    Diagnostics d{};
    d.header.frame_id = const_cast<char*>("");
    d.status._length = d.status._maximum = 1;
    d.status._buffer = &st;
    diagnostics.write(d);
  };
  auto o = ros2_options(name, domain);
  o.ros2_names.remap = {"diagnostics:=/diagnostics"};
  DdsRobot robot(o);
  for (int i = 0; i < 30; ++i, std::this_thread::sleep_for(50ms)) beat(name + "_other");
  EXPECT_EQ(robot.link(), RobotLink::kNeverSeen) << "another robot's heartbeat";
  for (int i = 0; i < 100 && robot.link() != RobotLink::kAlive;
       ++i, std::this_thread::sleep_for(50ms))
    beat(name);
  EXPECT_EQ(robot.link(), RobotLink::kAlive);
}

// Humble's Nav2 (the most deployed LTS) ends its result with std_msgs/Empty: with ros2_distro
// humble its get_result replies are read, and the goal's status alone says how each move ended.
TEST(Ros2FakeNav2, AHumbleNav2IsReadByItsStatus) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string name = unique_robot("humble");
  FakeNav2<Ros2Distro::kHumble> nav2(name, {Answer::kSucceed, Answer::kAbort, Answer::kCancel});
  auto o = ros2_options(name, domain);
  o.ros2_distro = Ros2Distro::kHumble;
  o.stopped_hold = 0ms;
  o.move_timeout = 5s;
  DdsRobot robot(o);
  const auto ok = robot.move("shelf1");
  EXPECT_TRUE(ok.ok()) << ok.detail;
  const auto aborted = robot.move("shelf2");
  EXPECT_EQ(aborted.failure, FailureKind::kNavigationFailed) << aborted.detail;
  EXPECT_EQ(aborted.detail, "navigation aborted");
  const auto cancelled = robot.move("shelf3");
  EXPECT_EQ(cancelled.failure, FailureKind::kStopped) << cancelled.detail;
  EXPECT_EQ(cancelled.detail, "the goal was cancelled");
  EXPECT_EQ(nav2.goals(), 3);
}

// Iron's result is the error code alone: an aborted move says it.
TEST(Ros2FakeNav2, AnIronNav2GivesItsErrorCode) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string name = unique_robot("iron");
  FakeNav2<Ros2Distro::kIron> nav2(name, {Answer::kSucceed, Answer::kAbort});
  auto o = ros2_options(name, domain);
  o.ros2_distro = Ros2Distro::kIron;
  o.move_timeout = 5s;
  DdsRobot robot(o);
  const auto ok = robot.move("shelf1");
  EXPECT_TRUE(ok.ok()) << ok.detail;
  const auto aborted = robot.move("shelf2");
  EXPECT_EQ(aborted.failure, FailureKind::kNavigationFailed) << aborted.detail;
  EXPECT_EQ(aborted.detail, "navigation aborted (error code 9000)");
}

// The layouts differ on the wire: a commander that reads Jazzy's result never takes a Humble
// Nav2's reply (DDS drops it, as it cannot read it), and its move times out.
TEST(Ros2FakeNav2, TheJazzyLayoutDoesNotReadHumblesResult) {
  const Domain domain = testing::shipped_domain("supermarket");
  const std::string name = unique_robot("mismatch");
  FakeNav2<Ros2Distro::kHumble> nav2(name, {Answer::kSucceed});
  auto o = ros2_options(name, domain);
  o.move_timeout = 2s;
  DdsRobot robot(o);
  const auto r = robot.move("shelf1");
  EXPECT_EQ(r.failure, FailureKind::kOther) << r.detail;
  EXPECT_EQ(r.detail.rfind("timed out", 0), 0U) << r.detail;
  EXPECT_EQ(nav2.goals(), 1) << "the goal went; its result did not come back";
}

// situate-sim as a Humble robot (--ros2-distro humble) and the commander on Humble meet.
TEST(Ros2Distros, SimNodeAndDdsRobotOnHumbleAndIron) {
  const Domain domain = testing::shipped_domain("supermarket");
  for (const Ros2Distro d : {Ros2Distro::kHumble, Ros2Distro::kIron}) {
    sim::SimWorld world{domain, testing::shipped_world("paper.json", domain)};
    const std::string name = unique_robot("sim_" + to_string(d));
    sim::SimNodeOptions so{0.0, DdsProfile::kRos2};
    so.ros2_distro = d;
    sim::SimNode node{world, domain, kDomain, name, so};
    node.start();
    auto o = ros2_options(name, domain);
    o.ros2_distro = d;
    o.move_timeout = 5s;
    DdsRobot robot(o);
    ASSERT_TRUE(robot.wait_for_robot(10s)) << to_string(d);
    const auto moved = robot.move("shelf1");
    EXPECT_TRUE(moved.ok()) << to_string(d) << ": " << moved.detail;
    auto lock = node.lock_world();
    EXPECT_EQ(world.robot_at(), "shelf1") << to_string(d);
  }
}

TEST(Ros2Distros, NamesParse) {
  EXPECT_EQ(parse_ros2_distro("humble"), Ros2Distro::kHumble);
  EXPECT_EQ(parse_ros2_distro("iron"), Ros2Distro::kIron);
  EXPECT_EQ(parse_ros2_distro("jazzy"), Ros2Distro::kJazzy);
  EXPECT_FALSE(parse_ros2_distro("rolling"));
  EXPECT_EQ(to_string(Ros2Distro::kHumble), "humble");
  EXPECT_EQ(
      std::string(
          TopicType<nav2_msgs_action_dds__humble_NavigateToPose_GetResult_Response_>::descriptor()
              .m_typename),
      "nav2_msgs::action::dds_::NavigateToPose_GetResult_Response_")
      << "on the wire, Humble's reply has the name a Humble Nav2 gives it";
}

}  // namespace
}  // namespace situate::dds
