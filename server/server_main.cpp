// situate-server: the service (CONTRACT.md). Flags, configuration, the store, the application
// and the HTTP/WebSocket server; everything else lives in situate_service.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "robot/dds/dds_robot.hpp"
#include "server/api.hpp"
#include "server/application.hpp"
#include "server/config.hpp"
#include "server/http_server.hpp"
#include "server/metrics.hpp"
#include "server/paths.hpp"
#include "server/stream_hub.hpp"
#include "storage/store.hpp"

namespace {

using namespace situate;
using namespace situate::server;

constexpr const char* kUsage = R"(usage: situate-server [options]

  --config FILE     the configuration (tokens and roles, limits, paths); see
                    deploy/situate.example.json
  --port N          port on 127.0.0.1 (0: pick a free port); prints
                    "listening on http://127.0.0.1:PORT" once it listens
  --db FILE         the SQLite database (created when missing)
  --robot sim|dds   sim (the default): the simulated Golem-III of robot/sim/world.hpp, for
                    now in this process behind the RobotPort (CONTRACT.md's child process
                    situate-sim over DDS comes with issue 4). dds: whatever robot is on the
                    DDS domain (Golem-III, or a situate-sim you started), over Cyclone DDS
                    with deploy/cyclonedds-loopback.xml unless CYCLONEDDS_URI is set.
  --dds-domain N    with --robot dds: the DDS domain id (default 0)
  --dds-partition P with --robot dds: the robot's partition (default golem)
  --world FILE      the world (default robot/sim/worlds/paper.json): with sim the true
                    world and the assistant's report, with dds the report only
  --domain FILE     the domain (default inference/domains/supermarket/domain.json)
  --task FILE       the task structure (default inference/domains/supermarket/task.json)
  --export-run ID   write run ID of the database as JSON on stdout and exit
  --help            this text

Environment: SITUATE_OPERATOR_TOKEN and SITUATE_KIOSK_TOKEN, when set, replace the
configured tokens of those roles. Relative paths are looked up in the current directory,
then in the source tree and beside the executable.
)";

int usage_error(const std::string& message) {
  std::cerr << "situate-server: " << message << "\n(see situate-server --help)\n";
  return 2;
}

std::optional<long long> parse_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<std::string> config_path, port, db, robot, world, domain, task, export_run, dds_domain,
      dds_partition;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    std::optional<std::string>* slot = a == "--config"       ? &config_path
                                       : a == "--port"       ? &port
                                       : a == "--db"         ? &db
                                       : a == "--robot"      ? &robot
                                       : a == "--world"      ? &world
                                       : a == "--domain"     ? &domain
                                       : a == "--task"       ? &task
                                       : a == "--export-run" ? &export_run
                                       : a == "--dds-domain" ? &dds_domain
                                       : a == "--dds-partition" ? &dds_partition
                                                             : nullptr;
    if (!slot) return usage_error("unknown option '" + a + "'");
    if (i + 1 >= argc) return usage_error(a + " needs a value");
    *slot = argv[++i];
  }

  ServerConfig config;
  if (config_path) {
    auto c = load_config_file(resolve_path(*config_path));
    if (!c) {
      std::cerr << "situate-server: " << c.error().str() << "\n";
      return 2;
    }
    config = std::move(c).value();
  }
  apply_env_tokens(config, [](const char* name) -> const char* { return std::getenv(name); });
  if (port) {
    const auto p = parse_number(*port);
    if (!p || *p < 0 || *p > 65535) return usage_error("--port must be 0..65535");
    config.port = static_cast<std::uint16_t>(*p);
  }
  if (db) config.db = *db;
  if (robot) config.robot = *robot;
  if (world) config.world = *world;
  if (domain) config.domain = *domain;
  if (task) config.task = *task;

  StoreSettings store_settings;
  store_settings.path = config.db;
  store_settings.max_runs = config.max_runs;
  store_settings.max_cycles = config.max_cycles;
  store_settings.max_events = config.max_events;

  if (export_run) {
    const auto id = parse_number(*export_run);
    if (!id || *id <= 0) return usage_error("--export-run needs a run id (a positive integer)");
    if (!std::filesystem::exists(config.db)) {
      std::cerr << "situate-server: no database at " << config.db << "\n";
      return 2;
    }
    auto store = Store::open(store_settings);
    if (!store) {
      std::cerr << "situate-server: " << store.error().str() << "\n";
      return 1;
    }
    auto j = (*store)->export_run(*id);
    if (!j) {
      std::cerr << "situate-server: " << j.error().str() << "\n";
      return 1;
    }
    std::cout << j->dump(2) << "\n";
    return 0;
  }

  if (config.robot != "sim" && config.robot != "dds") return usage_error("--robot must be sim or dds");
  dds::DdsRobotOptions dds_options;
  if (dds_domain) {
    const auto d = parse_number(*dds_domain);
    if (!d || *d < 0 || *d > 232) return usage_error("--dds-domain must be 0..232");
    dds_options.domain = static_cast<std::uint32_t>(*d);
  }
  if (dds_partition) {
    if (dds_partition->empty()) return usage_error("--dds-partition must not be empty");
    dds_options.partition = *dds_partition;
  }
  if (config.tokens.empty())
    return usage_error(
        "no tokens: give a --config with tokens (deploy/situate.example.json) or set SITUATE_OPERATOR_TOKEN and "
        "SITUATE_KIOSK_TOKEN");

  std::unique_ptr<dds::DdsRobot> dds_robot;
  if (config.robot == "dds") {
    try {
      dds_robot = std::make_unique<dds::DdsRobot>(dds_options);
    } catch (const std::exception& e) {
      std::cerr << "situate-server: cannot open DDS: " << e.what() << "\n";
      return 1;
    }
    // Not fatal: a robot that comes later is found then; until then commands fail as lost.
    if (!dds_robot->wait_for_robot(std::chrono::seconds(5)))
      std::cerr << "situate-server: no robot on DDS domain " << dds_options.domain << " partition '"
                << dds_options.partition << "' yet\n";
  }

  AppSettings app_settings;
  app_settings.outside_robot = dds_robot.get();
  app_settings.robot_kind = config.robot;
  app_settings.domain_path = resolve_path(config.domain);
  app_settings.task_path = resolve_path(config.task);
  app_settings.world_path = resolve_path(config.world);
  app_settings.worlds_dir = std::filesystem::path(app_settings.world_path).parent_path().string();
  app_settings.step_delay_ms = config.step_delay_ms;
  app_settings.run_config = {{"robot", config.robot}, {"world", app_settings.world_path}, {"task", app_settings.task_path}};
  config.web_root = resolve_path(config.web_root);

  auto store = Store::open(store_settings);
  if (!store) {
    std::cerr << "situate-server: " << store.error().str() << "\n";
    return 1;
  }
  Metrics metrics;
  StreamHub hub;
  auto app = Application::create(app_settings, **store, hub, &metrics);
  if (!app) {
    std::cerr << "situate-server: " << app.error().str() << "\n";
    return 2;
  }
  Api api(**app, config, &metrics);
  ServerOptions options;
  options.address = config.address;
  options.port = config.port;
  options.threads = config.io_threads;
  options.limits = config.limits;
  HttpServer server(api, hub, options);
  auto bound = server.listen();
  if (!bound) {
    std::cerr << "situate-server: " << bound.error().str() << "\n";
    return 1;
  }
  (*app)->start();
  std::cout << "listening on http://" << config.address << ":" << *bound << std::endl;
  server.run();  // until SIGINT / SIGTERM

  // The I/O is done: let the worker finish its step, then write what is queued.
  (*app)->stop();
  (*store)->stop();
  std::cerr << "situate-server: stopped\n";
  return 0;
}
