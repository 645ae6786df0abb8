// situate-server: the service (docs/contract.md). Flags, configuration, the store, the application
// and the HTTP/WebSocket server; the robot adapter is server/dds_outside_robot, the rest lives in
// situate_service.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>

#include "logging/logging.hpp"
#include "robot/dds/dds_log.hpp"
#include "robot/dds/dds_robot.hpp"
#include "robot/dds/loopback.hpp"
#include "robot/sim/world.hpp"
#include "schemas/command_line.hpp"
#include "schemas/limits.hpp"
#include "schemas/paths.hpp"
#include "schemas/task_io.hpp"
#include "server/api.hpp"
#include "server/application.hpp"
#include "server/config.hpp"
#include "server/dds_outside_robot.hpp"
#include "server/http_server.hpp"
#include "server/metrics.hpp"
#include "server/setup.hpp"
#include "server/sim_process.hpp"
#include "server/stream_hub.hpp"
#include "server/version.hpp"
#include "storage/store.hpp"

namespace {

using namespace situate;
using namespace situate::server;

constexpr const char* kEnvironment =
    R"(Environment: SITUATE_OPERATOR_TOKEN and SITUATE_KIOSK_TOKEN, when set, replace the
configured tokens of those roles. SITUATE_SIM names the situate-sim program (default: beside
this one). CYCLONEDDS_URI overrides the DDS configuration. SITUATE_LOG_LEVEL overrides the log
level. Relative paths are looked up in the current directory, then in the source tree and
beside the executable.)";

int usage_error(const std::string& message) {
  spdlog::error("{} (see situate-server --help)", message);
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

// --check-config: the file itself, then everything it points at.
int check_config(const std::string& path) {
  auto c = load_config_file(resolve_path(path));
  if (!c) {
    spdlog::error("{}", c.error().str());
    return 2;
  }
  const ServerConfig& config = *c;
  int faults = 0;
  auto fault = [&](const std::string& what) {
    spdlog::error("{}: {}", path, what);
    ++faults;
  };
  if (config.tokens.empty())
    spdlog::warn("{}: no tokens (set SITUATE_OPERATOR_TOKEN and SITUATE_KIOSK_TOKEN when it runs)",
                 path);
  if (auto setup = load_setup(resolve_path(config.domain), resolve_path(config.task),
                              resolve_path(config.world));
      !setup)
    fault(setup.error().str());
  if (!std::filesystem::is_directory(resolve_path(config.web_root)))
    spdlog::warn(
        "{}: /web_root: no directory {} (build the dashboard with make web); the API "
        "works without it",
        path, resolve_path(config.web_root));
  if (faults) return 2;
  std::cout << "ok: " << path << " (" << config.tokens.size() << " tokens, robot " << config.robot
            << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  logging::init("situate-server");
  std::optional<std::string> config_path, port, db, robot, world, domain, task, export_run,
      dds_domain, check, dds_partition, sim_time_scale, log_level;
  // The values are read as text and checked below, where the configuration file's are too.
  CLI::App command_line{
      "The Situate server: REST and WebSocket endpoints, the dashboard and kiosk, the dialogue\n"
      "manager and the inference cycle, every cycle logged to SQLite, the robot over Cyclone DDS.",
      "situate-server"};
  command_line_defaults(command_line);
  command_line.footer(kEnvironment);
  bool version = false;
  command_line.add_flag("--version", version, "the version, and exit");
  command_line
      .add_option(
          "--config", config_path,
          "the configuration (tokens and roles, limits, paths); see deploy/situate.example.json")
      ->type_name("FILE");
  command_line
      .add_option("--port", port,
                  "port on 127.0.0.1 (0: pick a free port); prints \"listening on "
                  "http://127.0.0.1:PORT\" once it listens")
      ->type_name("N");
  command_line.add_option("--db", db, "the SQLite database (created when missing)")
      ->type_name("FILE");
  command_line
      .add_option("--robot", robot,
                  "sim (the default): starts situate-sim --world FILE as this server's child "
                  "process and commands it "
                  "over Cyclone DDS, exactly as the real robot; restarts it when it dies. dds: "
                  "whatever robot is on "
                  "the DDS domain (Golem-III, or a situate-sim you started). Both use "
                  "deploy/cyclonedds-loopback.xml "
                  "unless CYCLONEDDS_URI is set")
      ->type_name("sim|dds");
  command_line
      .add_option("--dds-domain", dds_domain,
                  "the DDS domain id, 0.." + std::to_string(dds::kMaxDomainId) + " (default 0)")
      ->type_name("N");
  command_line
      .add_option("--dds-partition", dds_partition,
                  "the robot's partition (default: golem with dds; sim-<pid> with sim, so that "
                  "several servers on one "
                  "machine never share a simulator)")
      ->type_name("P");
  command_line
      .add_option("--sim-time-scale", sim_time_scale,
                  "with sim: a move of situate-sim takes the domain's travel time x X seconds "
                  "(default 0: at once; 1 "
                  "shows believable motion)")
      ->type_name("X");
  command_line
      .add_option(
          "--world", world,
          "the world (default robot/sim/worlds/paper.json): with sim the true world and the "
          "assistant's report, with dds the report only")
      ->type_name("FILE");
  command_line
      .add_option("--domain", domain,
                  "the domain (default inference/domains/supermarket/domain.json)")
      ->type_name("FILE");
  command_line
      .add_option("--task", task,
                  "the task structure (default inference/domains/supermarket/task.json)")
      ->type_name("FILE");
  command_line
      .add_option("--export-run", export_run,
                  "write run ID of the database as JSON on stdout and exit")
      ->type_name("ID");
  command_line
      .add_option("--log-level", log_level,
                  "trace, debug (adds the access log), info (default), warn, error, critical or "
                  "off; SITUATE_LOG_LEVEL overrides it, and it overrides the configuration's "
                  "log_level")
      ->type_name("LEVEL");
  command_line
      .add_option("--check-config", check,
                  "check the configuration file F (schema, tokens, paths) and exit: 0 and \"ok\" "
                  "when it is good, 2 "
                  "and the fault with its JSON pointer")
      ->type_name("F");
  if (const int rc = parse_command_line(command_line, argc, argv); rc >= 0) return rc;
  if (version) {
    std::cout << "situate-server " << kVersion << "\n";
    return 0;
  }

  if (check) return check_config(*check);

  ServerConfig config;
  if (config_path) {
    auto c = load_config_file(resolve_path(*config_path));
    if (!c) {
      spdlog::error("{}", c.error().str());
      return 2;
    }
    config = std::move(c).value();
  }
  apply_env_tokens(config, [](const char* name) -> const char* { return std::getenv(name); });
  if (port) {
    const auto p = parse_number(*port);
    if (!p || *p < limits::kPort.min || *p > limits::kPort.max)
      return usage_error("--port must be " + std::to_string(limits::kPort.min) + ".." +
                         std::to_string(limits::kPort.max));
    config.port = static_cast<std::uint16_t>(*p);
  }
  if (db) config.db = *db;
  if (robot) config.robot = *robot;
  if (world) config.world = *world;
  if (domain) config.domain = *domain;
  if (task) config.task = *task;
  if (log_level) config.log_level = *log_level;
  if (!logging::set_level(config.log_level))
    return usage_error("--log-level must be one of " + std::string(logging::level_names()));

  StoreSettings store_settings;
  store_settings.path = config.db;
  store_settings.max_runs = config.max_runs;
  store_settings.max_cycles = config.max_cycles;
  store_settings.max_events = config.max_events;

  if (export_run) {
    const auto id = parse_number(*export_run);
    if (!id || *id <= 0) return usage_error("--export-run needs a run id (a positive integer)");
    if (!std::filesystem::exists(config.db)) {
      spdlog::error("no database at {}", config.db);
      return 2;
    }
    auto store = Store::open(store_settings);
    if (!store) {
      spdlog::error("{}", store.error().str());
      return 1;
    }
    auto j = (*store)->export_run(*id);
    if (!j) {
      spdlog::error("{}", j.error().str());
      return 1;
    }
    std::cout << j->dump(2) << "\n";
    return 0;
  }

  if (config.robot != "sim" && config.robot != "dds")
    return usage_error("--robot must be sim or dds");
  dds::DdsRobotOptions dds_options;
  if (config.robot == "sim") dds_options.partition = "sim-" + std::to_string(::getpid());
  if (dds_domain) {
    const auto d = parse_number(*dds_domain);
    if (!d || *d < 0 || *d > static_cast<long long>(dds::kMaxDomainId))
      return usage_error("--dds-domain must be 0.." + std::to_string(dds::kMaxDomainId));
    dds_options.domain = static_cast<std::uint32_t>(*d);
  }
  if (dds_partition) {
    if (dds_partition->empty()) return usage_error("--dds-partition must not be empty");
    dds_options.partition = *dds_partition;
  }
  double time_scale = 0.0;
  if (sim_time_scale) {
    char* end = nullptr;
    time_scale = std::strtod(sim_time_scale->c_str(), &end);
    if (sim_time_scale->empty() || *end != '\0' || !(time_scale >= 0.0) ||
        time_scale > limits::kMaxTimeScale)
      return usage_error("--sim-time-scale must be a number 0.." +
                         std::to_string(static_cast<long long>(limits::kMaxTimeScale)));
  }
  if (config.tokens.empty())
    return usage_error(
        "no tokens: give a --config with tokens (deploy/situate.example.json) or set "
        "SITUATE_OPERATOR_TOKEN and "
        "SITUATE_KIOSK_TOKEN");
  const std::string domain_path = resolve_path(config.domain);
  const std::string world_path = resolve_path(config.world);
  // The domain, task and world must fit each other before anything starts (the simulator too).
  // Read once: the application takes it over below.
  auto setup = load_setup(domain_path, resolve_path(config.task), world_path);
  if (!setup) {
    spdlog::error("{}", setup.error().str());
    return 2;
  }
  // Specification: the places' poses go with every navigation goal.
  // Interpretation: transcriptions the robot heard but did not understand, in the domain's words.
  const Domain robot_domain = setup->domain;  // outlives the DDS bridge that reads it
  dds_options.places = place_poses(robot_domain);
  dds_options.vocabulary = &robot_domain;

  // The robot: over DDS in both cases; with sim, situate-sim is our child. The application
  // learns of the child's exits and restarts through robot_notice (set once it exists).
  // From here on the server serves: its lines carry the time (the journal adds its own).
  logging::set_style({.timestamps = true});
  dds::route_cyclone_log();
  if (dds::ensure_loopback_config().empty()) {
    spdlog::error(
        "no DDS configuration: set CYCLONEDDS_URI or install deploy/cyclonedds-loopback.xml");
    return 1;
  }
  std::unique_ptr<dds::DdsRobot> dds_robot;
  try {
    dds_robot = std::make_unique<dds::DdsRobot>(dds_options);
  } catch (const std::exception& e) {
    spdlog::error("cannot open DDS: {}", e.what());
    return 1;
  }
  std::function<void(const SimProcessEvent&)> on_sim_event;
  std::mutex sim_event_mu;
  std::unique_ptr<SimProcess> sim;
  if (config.robot == "sim") {
    SimProcessOptions so;
    so.program = SimProcess::find_program();
    so.world = world_path;
    std::ostringstream scale;
    scale << time_scale;
    so.args = {"--domain",     domain_path,
               "--partition",  dds_options.partition,
               "--dds-domain", std::to_string(dds_options.domain),
               "--time-scale", scale.str(),
               "--log-level",  config.log_level};
    sim = std::make_unique<SimProcess>(so, [&](const SimProcessEvent& e) {
      spdlog::info("{}{}", e.detail, e.pid ? " (pid " + std::to_string(e.pid) + ")" : "");
      std::lock_guard lk(sim_event_mu);
      if (on_sim_event) on_sim_event(e);
    });
    if (auto started = sim->start(); !started) {
      spdlog::error("{} (set SITUATE_SIM to its path)", started.error().str());
      return 1;
    }
  }
  // Not fatal: a robot that comes later is found then; until then commands fail as lost.
  if (!dds_robot->wait_for_robot(std::chrono::seconds(config.robot == "sim" ? 15 : 5)))
    spdlog::warn("no robot on DDS domain {} partition '{}' yet", dds_options.domain,
                 dds_options.partition);
  DdsOutsideRobot outside(*dds_robot, sim.get(), config.robot);

  AppSettings app_settings;
  app_settings.outside_robot = dds_robot.get();
  app_settings.outside_control = &outside;
  app_settings.robot_kind = config.robot;
  app_settings.domain_path = domain_path;
  app_settings.setup = std::move(setup).value();
  app_settings.task_path = resolve_path(config.task);
  app_settings.world_path = world_path;
  app_settings.worlds_dir = std::filesystem::path(app_settings.world_path).parent_path().string();
  app_settings.step_delay_ms = config.step_delay_ms;
  app_settings.cycle_deadline_ms = config.cycle_deadline_ms;
  app_settings.help_timeout_s = config.help_timeout_s;
  app_settings.run_config = {{"robot", config.robot},
                             {"world", app_settings.world_path},
                             {"task", app_settings.task_path}};
  config.web_root = resolve_path(config.web_root);

  auto store = Store::open(store_settings);
  if (!store) {
    spdlog::error("{}", store.error().str());
    return 1;
  }
  Metrics metrics;
  StreamHub hub;
  auto app = Application::create(app_settings, **store, hub, &metrics);
  if (!app) {
    spdlog::error("{}", app.error().str());
    return 2;
  }
  {
    std::lock_guard lk(sim_event_mu);
    on_sim_event = [a = app->get()](const SimProcessEvent& e) {
      a->robot_notice("sim_process",
                      e.detail + (e.pid ? " (pid " + std::to_string(e.pid) + ")" : ""),
                      e.what == "exited");
    };
  }
  Api api(**app, config, &metrics);
  ServerOptions options;
  options.address = config.address;
  options.port = config.port;
  options.threads = config.io_threads;
  HttpServer server(api, hub, options);
  auto bound = server.listen();
  if (!bound) {
    spdlog::error("{}", bound.error().str());
    return 1;
  }
  (*app)->start();
  std::cout << "listening on http://" << config.address << ":" << *bound << std::endl;
  server.run();  // until SIGINT / SIGTERM

  // The I/O is done: let the worker finish its step, then write what is queued; the
  // simulator goes last (the worker may be waiting on a command to it).
  (*app)->stop();
  {
    std::lock_guard lk(sim_event_mu);
    on_sim_event = nullptr;
  }
  if (sim) sim->stop();
  (*store)->stop();
  spdlog::info("stopped");
  return 0;
}
