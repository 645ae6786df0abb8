#pragma once
// The robot outside the process as the application sees it (OutsideRobot): the DDS bridge, and
// for `--robot sim` the child process that runs situate-sim. situate-server's own; the service
// library knows only the interface.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "robot/dds/core/dds_robot.hpp"
#include "server/application.hpp"
#include "server/sim_process.hpp"

namespace situate::server {

class DdsOutsideRobot final : public OutsideRobot {
 public:
  // `robot` and `sim` (null with --robot dds) must outlive it; `kind` is "sim" or "dds".
  DdsOutsideRobot(dds::DdsRobot& robot, SimProcess* sim, std::string kind)
      : robot_(robot), sim_(sim), kind_(std::move(kind)) {}

  std::string link() const override;
  std::optional<std::int64_t> silence_ms() const override;
  std::optional<nlohmann::json> truth() override;
  std::optional<nlohmann::json> truth_handed_over() override;
  std::optional<std::vector<Term>> truth_facts() override;
  nlohmann::json info() const override;
  void reset_world(const std::string& path) override;
  void emergency_stop(bool engage) override;
  std::string reactive() const override;

 private:
  dds::DdsRobot& robot_;
  SimProcess* sim_;
  std::string kind_;
};

}  // namespace situate::server
