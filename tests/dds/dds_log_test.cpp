// Cyclone DDS's own log comes into the process's log (robot/dds/core/dds_log.hpp): a configuration
// Cyclone cannot read is an error line of ours, with "DDS: " before Cyclone's words.
#include "robot/dds/core/dds_log.hpp"

#include <dds/dds.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>

namespace situate::dds {
namespace {

using ::testing::HasSubstr;

TEST(DdsLog, CyclonesErrorsAreLinesOfTheProcesssLog) {
  std::ostringstream out;
  const auto before = spdlog::default_logger();
  auto logger = std::make_shared<spdlog::logger>(
      "test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  logger->set_pattern("%l|%v");
  spdlog::set_default_logger(logger);
  route_cyclone_log();
  // A domain of its own whose configuration names an element Cyclone does not know.
  const dds_entity_t domain =
      dds_create_domain(201, "<CycloneDDS><Domain><NoSuchElement/></Domain></CycloneDDS>");
  if (domain > 0) dds_delete(domain);
  dds_set_log_sink(nullptr, nullptr);  // Cyclone's own stderr again
  spdlog::set_default_logger(before);
  EXPECT_THAT(out.str(), HasSubstr("error|DDS: ")) << out.str();
  EXPECT_THAT(out.str(), HasSubstr("NoSuchElement")) << out.str();
}

}  // namespace
}  // namespace situate::dds
