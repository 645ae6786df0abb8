// The programs' one log: the levels it takes, the form of a line on a terminal and in the
// journal, and which of the environment and the configuration decides the level.
#include "logging/logging.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace situate::logging {
namespace {

// Runs `body` with stderr going to a file, and returns what was written there.
template <class Body>
std::string stderr_of(Body body, bool as_journal = false) {
  std::FILE* file = std::tmpfile();
  EXPECT_NE(file, nullptr);
  std::fflush(stderr);
  const int saved = dup(STDERR_FILENO);
  dup2(fileno(file), STDERR_FILENO);
  if (as_journal) {
    struct stat st {};
    fstat(STDERR_FILENO, &st);
    const std::string stream = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
    setenv("JOURNAL_STREAM", stream.c_str(), 1);
  }
  body();
  spdlog::default_logger()->flush();
  std::fflush(stderr);
  dup2(saved, STDERR_FILENO);
  close(saved);
  unsetenv("JOURNAL_STREAM");
  std::rewind(file);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, file)) > 0;) out.append(buf, n);
  std::fclose(file);
  return out;
}

class LoggingTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("SITUATE_LOG_LEVEL"); }
  void TearDown() override { unsetenv("SITUATE_LOG_LEVEL"); }
};

TEST_F(LoggingTest, LevelsByName) {
  EXPECT_EQ(parse_level("trace"), spdlog::level::trace);
  EXPECT_EQ(parse_level("debug"), spdlog::level::debug);
  EXPECT_EQ(parse_level("info"), spdlog::level::info);
  EXPECT_EQ(parse_level("warn"), spdlog::level::warn);
  EXPECT_EQ(parse_level("warning"), spdlog::level::warn);
  EXPECT_EQ(parse_level("error"), spdlog::level::err);
  EXPECT_EQ(parse_level("critical"), spdlog::level::critical);
  EXPECT_EQ(parse_level("off"), spdlog::level::off);
  EXPECT_FALSE(parse_level("verbose"));
  EXPECT_FALSE(parse_level(""));
  EXPECT_FALSE(parse_level("INFO"));
}

TEST_F(LoggingTest, ALineOnATerminalNamesTheProgramAndTheLevelBelowInfo) {
  const std::string out = stderr_of([] {
    init("situate-test");
    spdlog::info("listening on {}", 8080);
    spdlog::warn("no robot yet");
    spdlog::error("cannot bind");
    spdlog::debug("not shown at info");
  });
  EXPECT_EQ(out,
            "situate-test: listening on 8080\n"
            "situate-test: warning: no robot yet\n"
            "situate-test: error: cannot bind\n");
}

TEST_F(LoggingTest, TimestampsComeFirstWhenAsked) {
  const std::string out = stderr_of([] {
    init("situate-test", {.timestamps = true});
    spdlog::info("stopped");
  });
  // 2026-12-22T10:15:02.118 situate-test: stopped
  ASSERT_GE(out.size(), 24U) << out;
  EXPECT_EQ(out[4], '-');
  EXPECT_EQ(out[10], 'T');
  EXPECT_EQ(out[19], '.');
  EXPECT_EQ(out.substr(23), " situate-test: stopped\n");
}

TEST_F(LoggingTest, IntoTheJournalALineCarriesItsPriorityAndNothingElse) {
  const std::string out = stderr_of(
      [] {
        init("situate-test", {.timestamps = true});
        spdlog::info("listening");
        spdlog::warn("slow");
        spdlog::error("failed");
        spdlog::critical("broken");
      },
      /*as_journal=*/true);
  EXPECT_EQ(out, "<6>listening\n<4>slow\n<3>failed\n<2>broken\n");
}

TEST_F(LoggingTest, AJournalStreamThatIsNotStderrIsIgnored) {
  setenv("JOURNAL_STREAM", "1:1", 1);
  const std::string out = stderr_of([] {
    init("situate-test");
    spdlog::warn("slow");
  });
  unsetenv("JOURNAL_STREAM");
  EXPECT_EQ(out, "situate-test: warning: slow\n");
}

TEST_F(LoggingTest, TheConfigurationSetsTheLevel) {
  const std::string out = stderr_of([] {
    init("situate-test");
    EXPECT_TRUE(set_level("debug"));
    spdlog::debug("shown");
    EXPECT_TRUE(set_level("error"));
    spdlog::warn("hidden");
    EXPECT_FALSE(set_level("loud"));
    spdlog::error("still error");
  });
  EXPECT_EQ(out, "situate-test: debug: shown\nsituate-test: error: still error\n");
}

TEST_F(LoggingTest, TheEnvironmentWinsOverTheConfiguration) {
  setenv("SITUATE_LOG_LEVEL", "debug", 1);
  const std::string out = stderr_of([] {
    init("situate-test");
    EXPECT_TRUE(set_level("error"));  // accepted, but the environment decides
    spdlog::debug("shown");
  });
  EXPECT_EQ(out, "situate-test: debug: shown\n");
}

TEST_F(LoggingTest, ABadLevelInTheEnvironmentIsReportedAndInfoUsed) {
  setenv("SITUATE_LOG_LEVEL", "loud", 1);
  const std::string out = stderr_of([] {
    init("situate-test");
    spdlog::debug("hidden");
    EXPECT_TRUE(set_level("warn"));  // the bad value does not count as set
    spdlog::info("hidden too");
  });
  EXPECT_EQ(out,
            "situate-test: warning: SITUATE_LOG_LEVEL='loud' is not a level (trace, debug, info, "
            "warn, error, critical, off); logging at info\n");
}

}  // namespace
}  // namespace situate::logging
