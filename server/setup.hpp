#pragma once
// What a run is made of: the domain, the task structure and the world, read and checked
// against each other before anything starts (situate-server at start-up, before it spawns
// the simulator, and --check-config): the task's commands must be ones the domain can perform
// (check_task_against_domain) and the world must speak of the domain's places, items and
// facts. Errors name the file and the JSON pointer of the fault.
#include <nlohmann/json.hpp>
#include <string>

#include "inference/domain.hpp"
#include "inference/result.hpp"
#include "inference/task/task.hpp"
#include "robot/sim/world.hpp"

namespace situate::server {

struct Setup {
  Domain domain;
  TaskStructure task;
  nlohmann::json task_json;
  sim::WorldSpec world;
};

Result<Setup> load_setup(const std::string& domain_path, const std::string& task_path,
                         const std::string& world_path);

}  // namespace situate::server
