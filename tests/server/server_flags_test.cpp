// situate-server's command line (server/server_flags.*): every number is checked against its
// range in schemas/limits.hpp at both ends as it is read, and a flag wins over the file.
#include "server/server_flags.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "schemas/limits.hpp"

namespace situate::server {
namespace {

using ::testing::HasSubstr;

// Parses `args` (after the program's name); the exit code, -1 when the program would go on.
int parse(const std::vector<std::string>& args, ServerFlags& flags) {
  std::string program = "situate-server";
  std::vector<std::string> given = args;
  std::vector<char*> argv{program.data()};
  for (auto& a : given) argv.push_back(a.data());
  return parse_server_flags(static_cast<int>(argv.size()), argv.data(), flags);
}

bool accepted(const std::string& flag, const std::string& value) {
  ServerFlags f;
  return parse({flag, value}, f) == -1;
}

TEST(ServerFlags, EveryNumberIsTakenAtBothEndsOfItsRangeAndRefusedJustBeyond) {
  struct Case {
    std::string flag;
    limits::Range range;
  };
  const std::vector<Case> cases{{"--port", limits::kPort},
                                {"--dds-domain", limits::kDdsDomain},
                                {"--export-run", {1, limits::kRetained.max}}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.flag);
    EXPECT_TRUE(accepted(c.flag, std::to_string(c.range.min)));
    EXPECT_TRUE(accepted(c.flag, std::to_string(c.range.max)));
    EXPECT_FALSE(accepted(c.flag, std::to_string(c.range.min - 1)));
    EXPECT_FALSE(accepted(c.flag, std::to_string(c.range.max + 1)));
    EXPECT_FALSE(accepted(c.flag, "99999999999999999999999"));  // beyond every integer type
    EXPECT_FALSE(accepted(c.flag, "12abc"));
    EXPECT_FALSE(accepted(c.flag, ""));
  }
  EXPECT_TRUE(accepted("--sim-time-scale", "0"));
  EXPECT_TRUE(accepted("--sim-time-scale", "0.25"));
  EXPECT_TRUE(accepted("--sim-time-scale", std::to_string(limits::kMaxTimeScale)));
  EXPECT_FALSE(accepted("--sim-time-scale", "-0.5"));
  EXPECT_FALSE(accepted("--sim-time-scale", "1000001"));
  EXPECT_FALSE(accepted("--sim-time-scale", "nan"));
  EXPECT_FALSE(accepted("--sim-time-scale", "2x"));
}

TEST(ServerFlags, NamesAreCheckedAsTheyAreRead) {
  EXPECT_TRUE(accepted("--robot", "sim"));
  EXPECT_TRUE(accepted("--robot", "dds"));
  EXPECT_FALSE(accepted("--robot", "golem"));
  EXPECT_TRUE(accepted("--log-level", "debug"));
  EXPECT_FALSE(accepted("--log-level", "loud"));
  EXPECT_FALSE(accepted("--dds-partition", ""));
  EXPECT_TRUE(accepted("--dds-partition", "golem-2"));
}

TEST(ServerFlags, AnExportTakesAFormatAndAFileOnlyWithTheRun) {
  ServerFlags f;
  EXPECT_EQ(f.export_format, "json");
  ASSERT_EQ(parse({"--export-run", "3", "--format", "mcap", "--out", "run.mcap"}, f), -1);
  EXPECT_EQ(f.export_run, 3);
  EXPECT_EQ(f.export_format, "mcap");
  EXPECT_EQ(f.export_out, "run.mcap");
  ServerFlags g;
  EXPECT_EQ(parse({"--export-run", "3", "--format", "json"}, g), -1);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--export-run", "3", "--format", "xml"},
        {"--export-run", "3", "--format", "MCAP"},
        {"--export-run", "3", "--out", ""},
        {"--format", "mcap"},
        {"--out", "run.mcap"}}) {
    ServerFlags h;
    EXPECT_EQ(parse(bad, h), 2) << ::testing::PrintToString(bad);
  }
}

// The DDS profile (robot/dds/core/profile.hpp): situate or ros2, and the flag wins over the file's.
TEST(ServerFlags, TheDdsProfileIsSituateOrRos2AndWinsOverTheFile) {
  EXPECT_TRUE(accepted("--dds-profile", "situate"));
  EXPECT_TRUE(accepted("--dds-profile", "ros2"));
  EXPECT_FALSE(accepted("--dds-profile", "ros"));
  ServerConfig file;
  EXPECT_EQ(file.dds_profile, "situate") << "the default";
  ServerFlags none;
  EXPECT_EQ(with_flags(file, none).dds_profile, "situate");
  ServerFlags f;
  ASSERT_EQ(parse({"--dds-profile", "ros2"}, f), -1);
  EXPECT_EQ(with_flags(file, f).dds_profile, "ros2");
}

TEST(ServerFlags, TheValuesReadAreTheOnesGivenAndTheLastOfARepeatedFlagWins) {
  ServerFlags f;
  ASSERT_EQ(parse({"--port", "9000", "--port", "9001", "--dds-domain", "7", "--sim-time-scale",
                   "1.5", "--robot", "dds"},
                  f),
            -1);
  EXPECT_EQ(f.port, 9001);
  EXPECT_EQ(f.dds_domain, 7);
  EXPECT_DOUBLE_EQ(f.sim_time_scale.value_or(-1), 1.5);
  EXPECT_EQ(f.robot, "dds");
  EXPECT_FALSE(f.db.has_value());
}

TEST(ServerFlags, AFlagWinsOverTheFileAndWhatIsNotGivenStaysAsTheFileHasIt) {
  ServerConfig file;
  file.port = 8081;
  file.db = "file.db";
  file.robot = "dds";
  file.log_level = "warn";
  ServerFlags f;
  ASSERT_EQ(parse({"--port", "0", "--log-level", "debug"}, f), -1);
  const ServerConfig c = with_flags(file, f);
  EXPECT_EQ(c.port, 0);
  EXPECT_EQ(c.log_level, "debug");
  EXPECT_EQ(c.db, "file.db");
  EXPECT_EQ(c.robot, "dds");
}

TEST(ServerFlags, HelpIsGeneratedAndABadFlagIsExitCodeTwo) {
  ServerFlags f;
  testing::internal::CaptureStdout();
  EXPECT_EQ(parse({"--help"}, f), 0);
  const std::string help = testing::internal::GetCapturedStdout();
  EXPECT_THAT(help, HasSubstr("--dds-domain"));
  EXPECT_THAT(help, HasSubstr("SITUATE_OPERATOR_TOKEN"));
  EXPECT_EQ(parse({"--no-such-flag"}, f), 2);
}

}  // namespace
}  // namespace situate::server
