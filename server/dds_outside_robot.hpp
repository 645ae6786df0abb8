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
  // `truth_dir`: where a fleet's simulated robots keep the truth they share, one file per
  // world since the start or the last reset (truth-N.json); "" for a robot alone in its world,
  // whose truth comes over DDS.
  DdsOutsideRobot(dds::DdsRobot& robot, SimProcess* sim, std::string kind,
                  std::string truth_dir = "")
      : robot_(robot), sim_(sim), kind_(std::move(kind)), truth_dir_(std::move(truth_dir)) {}
  // The truth file of the world now ("" when there is none).
  std::string truth_file() const;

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
  // The fleet's shared truth as it is now in its file; nullopt when it cannot be read. Worker
  // thread, as the truth's readers are.
  const std::optional<nlohmann::json>& shared_truth();

  dds::DdsRobot& robot_;
  SimProcess* sim_;
  std::string kind_;
  std::string truth_dir_;
  int resets_ = 0;                        // worker thread
  std::optional<nlohmann::json> cached_;  // the file as last read, and which version it was
  std::string cached_key_;
};

}  // namespace situate::server
