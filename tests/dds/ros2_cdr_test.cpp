// The ros2 profile's bytes on the wire against an independent ROS 2 serialiser: every ROS 2
// message Situate writes (schemas/ros2/*.idl, compiled by idlc), filled with the same values,
// once through Cyclone DDS (written by a DDS writer and taken back as its serialized sample, the
// bytes that go on the wire) and once field by field, in the order of the ROS 2 .msg
// definitions, with eProsima Fast CDR, the serialiser of ROS 2's default middleware
// (Debian's libfastcdr-dev 1.0). Both must give the same XCDR1 little-endian bytes after the
// same encapsulation header (00 01: CDR_LE). Cyclone pads a sample to 4 bytes and counts the
// padding in the header's options (the last two bits); a ROS 2 reader reads the fields and stops,
// so the padding is checked to be zeros and left out of the comparison.
#include <dds/ddsi/ddsi_serdata.h>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "robot/dds/ros2/ros2_wire.hpp"

namespace situate::dds {
namespace {

constexpr std::uint32_t kDomain = 71;  // the in-process DDS tests' own domain

using Bytes = std::vector<unsigned char>;
using eprosima::fastcdr::Cdr;

char* s(const char* text) {
  return const_cast<char*>(text);
}

// The bytes Cyclone puts on the wire for `sample`: written, then taken back serialized.
template <class T>
Bytes cyclone_bytes(const T& sample) {
  static Participant participant(kDomain);
  static int n = 0;
  const std::string name = "cdr_test_" + std::to_string(::getpid()) + "_" + std::to_string(++n);
  const Qos qos = Qos().reliable().volatile_durability().keep_last(1);
  Topic<T> topic(participant, name, qos);
  Publisher pub(participant, Qos());
  Subscriber sub(participant, Qos());
  Reader<T> reader(sub, topic, qos);
  Writer<T> writer(pub, topic, qos);
  EXPECT_GE(writer.write(sample), 0);
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info{};
  Bytes out;
  for (int i = 0; i < 200 && dds_takecdr(reader.get(), &sd, 1, &info, DDS_ANY_STATE) <= 0; ++i)
    dds_sleepfor(DDS_MSECS(5));
  if (!sd) {
    ADD_FAILURE() << "no sample came back on " << name;
    return out;
  }
  out.resize(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
  ddsi_serdata_unref(sd);
  return out;
}

// The bytes Fast CDR gives: the encapsulation header, then what `fields` serialises, in a buffer
// that held `fill` before (Fast CDR skips alignment padding without writing it).
template <class F>
Bytes fast_cdr_bytes(F&& fields, char fill = 0) {
  std::vector<char> raw(1 << 16, fill);
  eprosima::fastcdr::FastBuffer buffer(raw.data(), raw.size());
  Cdr cdr(buffer, Cdr::LITTLE_ENDIANNESS, Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  fields(cdr);
  return Bytes(raw.begin(),
               raw.begin() + static_cast<std::ptrdiff_t>(cdr.getSerializedDataLength()));
}

std::string hex(const Bytes& b) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i) out += (i % 16 == 0) ? "\n" : " ";
    out += digits[b[i] >> 4];
    out += digits[b[i] & 15];
  }
  return out;
}

// Cyclone's bytes equal Fast CDR's, but for what no reader reads: the alignment padding between
// fields (Fast CDR skips it, Cyclone leaves in it whatever its buffer held; found as the bytes
// Fast CDR leaves as they were in two buffers of different contents), and Cyclone's declared
// padding to 4 bytes at the end.
template <class T, class F>
void expect_same_bytes(const T& sample, F&& fields) {
  const Bytes ours = cyclone_bytes(sample), theirs = fast_cdr_bytes(fields),
              theirs_ff = fast_cdr_bytes(fields, static_cast<char>(0xff));
  ASSERT_EQ(theirs.size(), theirs_ff.size());
  ASSERT_GE(ours.size(), 4U);
  ASSERT_GE(theirs.size(), 4U);
  EXPECT_EQ(ours[0], 0x00);
  EXPECT_EQ(ours[1], 0x01) << "XCDR1, little endian (CDR_LE)";
  EXPECT_EQ(theirs[1], 0x01);
  const std::size_t pad = ours[3] & 3U;
  ASSERT_GE(ours.size(), 4 + pad);
  Bytes body(ours.begin() + 4, ours.end() - static_cast<std::ptrdiff_t>(pad));
  for (std::size_t i = ours.size() - pad; i < ours.size(); ++i) EXPECT_EQ(ours[i], 0) << "padding";
  Bytes fast_body(theirs.begin() + 4, theirs.end());
  // Alignment padding compares as "..": neither side's content there means anything.
  std::size_t gaps = 0;
  for (std::size_t i = 0; i < fast_body.size(); ++i)
    if (theirs[4 + i] != theirs_ff[4 + i]) {
      ++gaps;
      fast_body[i] = 0xAA;
      if (i < body.size()) body[i] = 0xAA;
    }
  if (gaps) std::cout << "  (" << gaps << " bytes of alignment padding, not compared)\n";
  EXPECT_EQ(hex(body), hex(fast_body)) << "Cyclone (above) and Fast CDR (below) differ";
  EXPECT_EQ((body.size() + pad) % 4, 0U);
}

// ROS 2's nested types, field by field.
void time(Cdr& c, std::int32_t sec, std::uint32_t nanosec) {
  c << sec << nanosec;
}
void header(Cdr& c, std::int32_t sec, std::uint32_t nanosec, const std::string& frame) {
  time(c, sec, nanosec);
  c << frame;
}
void uuid(Cdr& c, const std::array<std::uint8_t, 16>& u) {
  c.serializeArray(u.data(), u.size());
}
void pose(Cdr& c, double x, double y, double z, double qx, double qy, double qz, double qw) {
  c << x << y << z << qx << qy << qz << qw;
}
void strings(Cdr& c, const std::vector<std::string>& v) {
  c << static_cast<std::uint32_t>(v.size());
  for (const auto& x : v) c << x;
}
void request_header(Cdr& c, std::uint64_t guid, std::int64_t seq) {
  c << guid << seq;
}

constexpr std::array<std::uint8_t, 16> kUuid = {1, 2,  3,  4,  5,  6,  7,  8,
                                                9, 10, 11, 12, 13, 14, 15, 16};
unique_identifier_msgs_msg_dds__UUID_ c_uuid() {
  unique_identifier_msgs_msg_dds__UUID_ u{};
  std::memcpy(u.uuid, kUuid.data(), kUuid.size());
  return u;
}
constexpr std::uint64_t kGuid = 0x0123456789abcdefULL;
constexpr std::int64_t kSeq = -7;  // odd, and negative: every byte counts

TEST(Ros2Cdr, NavigateToPoseSendGoalRequest) {
  nav2_msgs_action_dds__NavigateToPose_SendGoal_Request_ q{};
  q.client_guid = kGuid;
  q.sequence_number = kSeq;
  q.goal_id = c_uuid();
  q.goal.pose.header.stamp = {1700000000, 123456789};
  q.goal.pose.header.frame_id = s("map");
  q.goal.pose.pose.position = {1.5, -2.25, 0.0};
  q.goal.pose.pose.orientation = {0.0, 0.0, 0.3826834, 0.9238795};
  q.goal.behavior_tree = s("");
  expect_same_bytes(q, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    uuid(c, kUuid);
    header(c, 1700000000, 123456789, "map");
    pose(c, 1.5, -2.25, 0.0, 0.0, 0.0, 0.3826834, 0.9238795);
    c << std::string("");
  });
}

TEST(Ros2Cdr, NavigateToPoseSendGoalResponse) {
  nav2_msgs_action_dds__NavigateToPose_SendGoal_Response_ r{kGuid, kSeq, true, {-3, 999999999}};
  expect_same_bytes(r, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << true;
    time(c, -3, 999999999);
  });
}

TEST(Ros2Cdr, NavigateToPoseGetResult) {
  nav2_msgs_action_dds__NavigateToPose_GetResult_Request_ q{kGuid, kSeq, c_uuid()};
  expect_same_bytes(q, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    uuid(c, kUuid);
  });
  nav2_msgs_action_dds__NavigateToPose_GetResult_Response_ r{};
  r.client_guid = kGuid;
  r.sequence_number = kSeq;
  r.status = 6;
  r.result.error_code = 9000;
  r.result.error_msg = s("the door is locked");
  expect_same_bytes(r, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << static_cast<std::int8_t>(6) << static_cast<std::uint16_t>(9000)
      << std::string("the door is locked");
  });
}

// Humble's result is std_msgs/Empty (one uint8 member, as rosidl gives an empty message), Iron's
// the error code alone.
TEST(Ros2Cdr, NavigateToPoseGetResultOfHumbleAndIron) {
  nav2_msgs_action_dds__humble_NavigateToPose_GetResult_Response_ h{};
  h.client_guid = kGuid;
  h.sequence_number = kSeq;
  h.status = 4;
  expect_same_bytes(h, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << static_cast<std::int8_t>(4) << static_cast<std::uint8_t>(0);
  });
  nav2_msgs_action_dds__iron_NavigateToPose_GetResult_Response_ i{};
  i.client_guid = kGuid;
  i.sequence_number = kSeq;
  i.status = 6;
  i.result.error_code = 9000;
  expect_same_bytes(i, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << static_cast<std::int8_t>(6) << static_cast<std::uint16_t>(9000);
  });
}

TEST(Ros2Cdr, NavigateToPoseFeedback) {
  nav2_msgs_action_dds__NavigateToPose_FeedbackMessage_ f{};
  f.goal_id = c_uuid();
  f.feedback.current_pose.header.stamp = {5, 6};
  f.feedback.current_pose.header.frame_id = s("map");
  f.feedback.current_pose.pose.position = {1, 2, 3};
  f.feedback.current_pose.pose.orientation = {0, 0, 0, 1};
  f.feedback.navigation_time = {7, 8};
  f.feedback.estimated_time_remaining = {9, 10};
  f.feedback.number_of_recoveries = -2;
  f.feedback.distance_remaining = 4.5F;
  expect_same_bytes(f, [](Cdr& c) {
    uuid(c, kUuid);
    header(c, 5, 6, "map");
    pose(c, 1, 2, 3, 0, 0, 0, 1);
    time(c, 7, 8);
    time(c, 9, 10);
    c << static_cast<std::int16_t>(-2) << 4.5F;
  });
}

TEST(Ros2Cdr, ActionStatusAndCancel) {
  std::array<action_msgs_msg_dds__GoalStatus_, 2> list{
      {{{c_uuid(), {11, 12}}, 2}, {{c_uuid(), {13, 14}}, 4}}};
  action_msgs_msg_dds__GoalStatusArray_ a{};
  a.status_list._length = a.status_list._maximum = 2;
  a.status_list._buffer = list.data();
  expect_same_bytes(a, [](Cdr& c) {
    c << std::uint32_t{2};
    uuid(c, kUuid);
    time(c, 11, 12);
    c << static_cast<std::int8_t>(2);
    uuid(c, kUuid);
    time(c, 13, 14);
    c << static_cast<std::int8_t>(4);
  });
  action_msgs_srv_dds__CancelGoal_Request_ q{kGuid, kSeq, {c_uuid(), {0, 0}}};
  expect_same_bytes(q, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    uuid(c, kUuid);
    time(c, 0, 0);
  });
  action_msgs_msg_dds__GoalInfo_ info{c_uuid(), {1, 2}};
  action_msgs_srv_dds__CancelGoal_Response_ r{};
  r.client_guid = kGuid;
  r.sequence_number = kSeq;
  r.return_code = 1;
  r.goals_canceling._length = r.goals_canceling._maximum = 1;
  r.goals_canceling._buffer = &info;
  expect_same_bytes(r, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << static_cast<std::int8_t>(1) << std::uint32_t{1};
    uuid(c, kUuid);
    time(c, 1, 2);
  });
}

TEST(Ros2Cdr, DiagnosticsExpressionAndString) {
  std::array<diagnostic_msgs_msg_dds__KeyValue_, 2> kv{
      {{s("seq"), s("42")}, {s("period_ms"), s("100")}}};
  diagnostic_msgs_msg_dds__DiagnosticStatus_ st{};
  st.level = 0;
  st.name = s("heartbeat");
  st.message = s("alive");
  st.hardware_id = s("golem");
  st.values._length = st.values._maximum = 2;
  st.values._buffer = kv.data();
  diagnostic_msgs_msg_dds__DiagnosticArray_ d{};
  d.header.stamp = {100, 200};
  d.header.frame_id = s("");
  d.status._length = d.status._maximum = 1;
  d.status._buffer = &st;
  expect_same_bytes(d, [](Cdr& c) {
    header(c, 100, 200, "");
    c << std::uint32_t{1} << std::uint8_t{0} << std::string("heartbeat") << std::string("alive")
      << std::string("golem") << std::uint32_t{2} << std::string("seq") << std::string("42")
      << std::string("period_ms") << std::string("100");
  });
  hri_msgs_msg_dds__Expression_ e{{{1, 2}, s("face")}, s("happy"), 0.5F, 0.8F, 1.0F};
  expect_same_bytes(e, [](Cdr& c) {
    header(c, 1, 2, "face");
    c << std::string("happy") << 0.5F << 0.8F << 1.0F;
  });
  std_msgs_msg_dds__String_ t{s("here is your soda")};
  expect_same_bytes(t, [](Cdr& c) { c << std::string("here is your soda"); });
}

TEST(Ros2Cdr, SituateMessages) {
  std::array<situate_msgs_msg_dds__ArmState_, 2> arms{
      {{s("right"), s("soda")}, {s("left"), s("")}}};
  situate_msgs_msg_dds__RobotStatus_ st{};
  st.robot = s("golem");
  st.at = s("shelf3");
  st.arms._length = st.arms._maximum = 2;
  st.arms._buffer = arms.data();
  st.state = s("busy");
  st.busy_command_id = 0x1122334455667788ULL;
  st.destination = s("customer");
  st.reactive = s("");
  st.reactive_detail = s("");
  expect_same_bytes(st, [](Cdr& c) {
    c << std::string("golem") << std::string("shelf3") << std::uint32_t{2} << std::string("right")
      << std::string("soda") << std::string("left") << std::string("") << std::string("busy")
      << std::uint64_t{0x1122334455667788ULL} << std::string("customer") << std::string("")
      << std::string("");
  });
  situate_msgs_msg_dds__SpeechIn_ in{9, s("a soda please"), s("request(soda)"), s("17"), 0.75};
  expect_same_bytes(in, [](Cdr& c) {
    c << std::uint64_t{9} << std::string("a soda please") << std::string("request(soda)")
      << std::string("17") << 0.75;
  });
  situate_msgs_msg_dds__SafetyCommand_ stop{true, s("operator"), s("a child on the way")};
  expect_same_bytes(stop, [](Cdr& c) {
    c << true << std::string("operator") << std::string("a child on the way");
  });
  situate_msgs_msg_dds__SimControl_ ctl{s("inject"), s("grasp"), s("not_grasped"), s(""), -3};
  expect_same_bytes(ctl, [](Cdr& c) {
    c << std::string("inject") << std::string("grasp") << std::string("not_grasped")
      << std::string("") << std::int32_t{-3};
  });
  situate_msgs_msg_dds__SimTruth_ truth{s("golem"), s("{}"), s("[]"), s("{\"soda\":1}")};
  expect_same_bytes(truth, [](Cdr& c) {
    c << std::string("golem") << std::string("{}") << std::string("[]")
      << std::string("{\"soda\":1}");
  });
}

TEST(Ros2Cdr, SituateActions) {
  situate_msgs_action_dds__Perceive_SendGoal_Request_ pq{kGuid, kSeq, c_uuid(), {s("soda"), 15000}};
  expect_same_bytes(pq, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    uuid(c, kUuid);
    c << std::string("soda") << std::uint32_t{15000};
  });
  situate_msgs_msg_dds__SeenItem_ seen{s("soup"), 0.9, {{1, 2, 0}, {0, 0, 0, 1}}};
  std::array<char*, 1> facts{s("puddle(door)")};
  situate_msgs_action_dds__Perceive_GetResult_Response_ pr{};
  pr.client_guid = kGuid;
  pr.sequence_number = kSeq;
  pr.status = 6;
  pr.result.outcome.value = 1;
  pr.result.detail = s("no soda");
  pr.result.location = s("shelf1");
  pr.result.seen._length = pr.result.seen._maximum = 1;
  pr.result.seen._buffer = &seen;
  pr.result.facts._length = pr.result.facts._maximum = 1;
  pr.result.facts._buffer = facts.data();
  pr.result.kind = s("");
  expect_same_bytes(pr, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << static_cast<std::int8_t>(6) << std::uint8_t{1} << std::string("no soda")
      << std::string("shelf1") << std::uint32_t{1} << std::string("soup") << 0.9;
    pose(c, 1, 2, 0, 0, 0, 0, 1);
    strings(c, {"puddle(door)"});
    c << std::string("");
  });
  situate_msgs_action_dds__Manipulate_SendGoal_Request_ mq{
      kGuid, kSeq, c_uuid(), {1, s("soda"), 30000}};
  expect_same_bytes(mq, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    uuid(c, kUuid);
    c << std::uint8_t{1} << std::string("soda") << std::uint32_t{30000};
  });
  situate_msgs_action_dds__Manipulate_GetResult_Response_ mr{
      kGuid, kSeq, 4, {{0}, s(""), s("right"), s("")}};
  expect_same_bytes(mr, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << static_cast<std::int8_t>(4) << std::uint8_t{0} << std::string("") << std::string("right")
      << std::string("");
  });
  std::array<char*, 2> args{s("door"), s("fast")};
  situate_msgs_action_dds__Skill_SendGoal_Request_ kq{};
  kq.client_guid = kGuid;
  kq.sequence_number = kSeq;
  kq.goal_id = c_uuid();
  kq.goal.skill = s("sweep");
  kq.goal.args._length = kq.goal.args._maximum = 2;
  kq.goal.args._buffer = args.data();
  kq.goal.timeout_ms = 60000;
  expect_same_bytes(kq, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    uuid(c, kUuid);
    c << std::string("sweep");
    strings(c, {"door", "fast"});
    c << std::uint32_t{60000};
  });
  std::array<char*, 1> observed{s("dry(door)")};
  situate_msgs_action_dds__Skill_GetResult_Response_ kr{};
  kr.client_guid = kGuid;
  kr.sequence_number = kSeq;
  kr.status = 4;
  kr.result.outcome.value = 0;
  kr.result.detail = s("");
  kr.result.observed._length = kr.result.observed._maximum = 1;
  kr.result.observed._buffer = observed.data();
  kr.result.kind = s("");
  expect_same_bytes(kr, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << static_cast<std::int8_t>(4) << std::uint8_t{0} << std::string("");
    strings(c, {"dry(door)"});
    c << std::string("");
  });
}

// The rest of each situate_msgs action: its send_goal reply, get_result request and feedback,
// which are the same shape for all three.
template <class SendGoalResponse, class GetResultRequest, class FeedbackMessage>
void expect_action_rest(const char* state) {
  SendGoalResponse r{kGuid, kSeq, false, {1700000000, 5}};
  expect_same_bytes(r, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    c << false;
    time(c, 1700000000, 5);
  });
  GetResultRequest q{kGuid, kSeq, c_uuid()};
  expect_same_bytes(q, [](Cdr& c) {
    request_header(c, kGuid, kSeq);
    uuid(c, kUuid);
  });
  FeedbackMessage f{};
  f.goal_id = c_uuid();
  f.feedback.state = s(state);
  expect_same_bytes(f, [state](Cdr& c) {
    uuid(c, kUuid);
    c << std::string(state);
  });
}

TEST(Ros2Cdr, SituateActionsRepliesRequestsAndFeedback) {
  expect_action_rest<situate_msgs_action_dds__Perceive_SendGoal_Response_,
                     situate_msgs_action_dds__Perceive_GetResult_Request_,
                     situate_msgs_action_dds__Perceive_FeedbackMessage_>("looking");
  expect_action_rest<situate_msgs_action_dds__Manipulate_SendGoal_Response_,
                     situate_msgs_action_dds__Manipulate_GetResult_Request_,
                     situate_msgs_action_dds__Manipulate_FeedbackMessage_>("reaching");
  expect_action_rest<situate_msgs_action_dds__Skill_SendGoal_Response_,
                     situate_msgs_action_dds__Skill_GetResult_Request_,
                     situate_msgs_action_dds__Skill_FeedbackMessage_>("");
}

TEST(Ros2Cdr, PoseStamped) {
  geometry_msgs_msg_dds__PoseStamped_ p{};
  p.header.stamp = {-1, 1};
  p.header.frame_id = s("map");
  p.pose.position = {0.5, 0.25, -1.0};
  p.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  expect_same_bytes(p, [](Cdr& c) {
    header(c, -1, 1, "map");
    pose(c, 0.5, 0.25, -1.0, 0.0, 0.0, 0.0, 1.0);
  });
}

}  // namespace
}  // namespace situate::dds
