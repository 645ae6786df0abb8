#include "server/setup.hpp"

#include "inference/task/command_registry.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/json_io.hpp"
#include "schemas/task_io.hpp"

namespace situate::server {

Result<Setup> load_setup(const std::string& domain_path, const std::string& task_path,
                         const std::string& world_path) {
  Setup s;
  auto domain = load_domain_file(domain_path);
  if (!domain) return domain.error();
  s.domain = std::move(domain).value();
  auto task = load_task_file(task_path);
  if (!task) return task.error();
  s.task = std::move(task).value();
  if (auto e = check_task_against_domain(s.task, s.domain, task_path)) {
    e->message += " (domain " + domain_path + ")";
    return *e;
  }
  auto task_json = read_json_file(task_path);
  if (!task_json) return task_json.error();
  s.task_json = std::move(task_json).value();
  auto world = sim::load_world_file(world_path, s.domain);
  if (!world) {
    Error e = world.error();
    e.message += " (domain " + domain_path + ")";
    return e;
  }
  s.world = std::move(world).value();
  return s;
}

}  // namespace situate::server
