// situate-server: the service (docs/contract.md). Flags, configuration, the store, the application
// and the HTTP/WebSocket server; the robot adapter is server/dds_outside_robot, the rest lives in
// situate_service.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>

#include "logging/logging.hpp"
#include "robot/dds/core/dds_log.hpp"
#include "robot/dds/core/dds_robot.hpp"
#include "robot/dds/core/loopback.hpp"
#include "robot/sim/world.hpp"
#include "schemas/paths.hpp"
#include "schemas/task_io.hpp"
#include "server/api.hpp"
#include "server/application.hpp"
#include "server/config.hpp"
#include "server/dds_outside_robot.hpp"
#include "server/http_server.hpp"
#include "server/metrics.hpp"
#include "server/run_export.hpp"
#include "server/server_flags.hpp"
#include "server/setup.hpp"
#include "server/sim_process.hpp"
#include "server/stream_hub.hpp"
#include "server/version.hpp"
#include "storage/store.hpp"

namespace {

using namespace situate;
using namespace situate::server;

int usage_error(const std::string& message) {
  spdlog::error("{} (see situate-server --help)", message);
  return 2;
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

// --export-run: one logged run as JSON or MCAP, on stdout or into --out FILE.
int export_run(const StoreSettings& settings, const ServerFlags& flags) {
  const auto format = parse_export_format(flags.export_format);
  if (!format) return usage_error("--format must be json or mcap");  // the validator saw to it
  const bool to_stdout = !flags.export_out;
  if (*format == ExportFormat::kMcap && to_stdout && ::isatty(STDOUT_FILENO))
    return usage_error(
        "--format mcap is binary: redirect stdout to a file (> run.mcap) or give --out FILE");
  if (!std::filesystem::exists(settings.path)) {
    spdlog::error("no database at {}", settings.path);
    return 2;
  }
  auto store = Store::open(settings);
  if (!store) {
    spdlog::error("{}", store.error().str());
    return 1;
  }
  const std::int64_t id = *flags.export_run;
  auto j = (*store)->runs().export_run(id);
  if (!j) {
    spdlog::error("{}", j.error().str());
    return 1;
  }
  ExportFile file;
  try {
    file = export_file(*j, *format, id);
  } catch (const std::exception& e) {  // a record the export cannot write (a bug, or memory)
    spdlog::error("cannot export run {}: {}", id, e.what());
    return 1;
  }
  if (to_stdout) {
    std::cout.write(file.body.data(), static_cast<std::streamsize>(file.body.size()));
    std::cout.flush();
    if (!std::cout) {
      spdlog::error("cannot write run {} to stdout", id);
      return 1;
    }
    return 0;
  }
  // Written beside the target and renamed over it: never half a file under its name.
  const std::string path = *flags.export_out, partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out.write(file.body.data(), static_cast<std::streamsize>(file.body.size()));
    out.close();
    std::error_code ec;
    if (!out) {
      spdlog::error("cannot write {}: {}", partial, std::strerror(errno));
      std::filesystem::remove(partial, ec);
      return 1;
    }
    if (std::filesystem::rename(partial, path, ec); ec) {
      spdlog::error("cannot write {}: {}", path, ec.message());
      std::filesystem::remove(partial, ec);
      return 1;
    }
  }
  spdlog::info("run {} written to {} ({} bytes, {})", id, path, file.body.size(),
               flags.export_format);
  return 0;
}

// The robot: over DDS in both cases; with sim, situate-sim is this server's child. The
// application learns of the child's exits and restarts through notice() once it exists.
class RobotLink {
 public:
  // Opens DDS and, with sim, starts the simulator; "" or why it cannot.
  // `robot`: the fleet's robot this link is for; `shared_truth`: with sim, the file its
  // simulator shares the world through with the fleet's others ("": a robot alone).
  std::string open(const ServerConfig& config, const RobotConfig& robot,
                   dds::DdsRobotOptions options, double time_scale, const std::string& domain_path,
                   const std::string& world_path, const std::string& shared_truth) {
    options_ = std::move(options);
    if (dds::ensure_loopback_config().empty())
      return "no DDS configuration: set CYCLONEDDS_URI or install deploy/cyclonedds-loopback.xml";
    try {
      robot_ = std::make_unique<dds::DdsRobot>(options_);
    } catch (const std::exception& e) {
      return std::string("cannot open DDS: ") + e.what();
    }
    if (config.robot == "sim") {
      SimProcessOptions so;
      so.program = SimProcess::find_program();
      so.world = world_path;
      so.shared_truth = shared_truth;
      std::ostringstream scale;
      scale << time_scale;
      so.args = {"--domain",      domain_path,
                 "--partition",   options_.partition,
                 "--dds-domain",  std::to_string(options_.domain),
                 "--dds-profile", dds::to_string(options_.profile),
                 "--ros2-distro", dds::to_string(options_.ros2_distro),
                 "--time-scale",  scale.str(),
                 "--log-level",   config.log_level,
                 "--name",        robot.name};
      if (!robot.at.empty()) {
        so.args.emplace_back("--at");
        so.args.push_back(robot.at);
      }
      if (!options_.ros2_names.ns.empty())
        so.args.insert(so.args.end(), {"--ros2-namespace", options_.ros2_names.ns});
      for (const std::string& rule : options_.ros2_names.remap)
        so.args.insert(so.args.end(), {"--ros2-remap", rule});
      // On a secure link the child needs the robot's identity, not the server's.
      if (const char* identity = std::getenv("SITUATE_SIM_DDS_SECURITY"))
        so.environment.emplace_back("SITUATE_DDS_SECURITY", identity);
      sim_ = std::make_unique<SimProcess>(so, [this](const SimProcessEvent& e) {
        spdlog::info("{}{}", e.detail, e.pid ? " (pid " + std::to_string(e.pid) + ")" : "");
        std::lock_guard lk(mu_);
        if (notice_) notice_(e);
      });
      if (auto started = sim_->start(); !started)
        return started.error().str() + " (set SITUATE_SIM to its path)";
    }
    // Not fatal: a robot that comes later is found then; until then commands fail as lost.
    if (!robot_->wait_for_robot(std::chrono::seconds(config.robot == "sim" ? 15 : 5)))
      spdlog::warn("no robot on DDS domain {} {} '{}' yet", options_.domain,
                   options_.profile == dds::DdsProfile::kRos2 ? "namespace" : "partition",
                   options_.profile == dds::DdsProfile::kRos2
                       ? dds::Ros2Resolver(options_.partition, options_.ros2_names).resolve("")
                       : options_.partition);
    return {};
  }

  // Who hears of the simulator's exits and restarts (nullptr: nobody).
  void notice(std::function<void(const SimProcessEvent&)> f) {
    std::lock_guard lk(mu_);
    notice_ = std::move(f);
  }
  void stop() {
    notice(nullptr);
    if (sim_) sim_->stop();
  }

  dds::DdsRobot& robot() { return *robot_; }
  SimProcess* sim() { return sim_.get(); }

 private:
  dds::DdsRobotOptions options_;
  std::unique_ptr<dds::DdsRobot> robot_;
  std::unique_ptr<SimProcess> sim_;
  std::mutex mu_;
  std::function<void(const SimProcessEvent&)> notice_;
};

// Serves until SIGINT or SIGTERM.
// Where a simulated fleet keeps the truth its robots share: a directory of the server's own,
// removed when it stops.
class TruthDir {
 public:
  TruthDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "situate-fleet-XXXXXX").string();
    if (::mkdtemp(tmpl.data())) path_ = tmpl;
  }
  ~TruthDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TruthDir(const TruthDir&) = delete;
  TruthDir& operator=(const TruthDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

int serve(ServerConfig config, const ServerFlags& flags, const StoreSettings& store_settings) {
  dds::DdsRobotOptions dds_options;
  if (flags.dds_domain) dds_options.domain = static_cast<std::uint32_t>(*flags.dds_domain);
  dds_options.profile =
      dds::parse_dds_profile(config.dds_profile).value_or(dds::DdsProfile::kSituate);
  dds_options.ros2_distro =
      dds::parse_ros2_distro(config.ros2_distro).value_or(dds::Ros2Distro::kJazzy);
  dds_options.ros2_names = {config.ros2_namespace, config.ros2_remap};
  if (config.tokens.empty())
    return usage_error(
        "no tokens: give a --config with tokens (deploy/situate.example.json) or set "
        "SITUATE_OPERATOR_TOKEN and SITUATE_KIOSK_TOKEN");
  const bool fleet = config.robots.size() > 1;
  if (fleet && flags.dds_partition)
    return usage_error(
        "--dds-partition names one robot's partition: give each robot of the "
        "fleet its partition in the configuration's robots");
  const std::string domain_path = resolve_path(config.domain);
  const std::string world_path = resolve_path(config.world);
  auto setup = load_setup(domain_path, resolve_path(config.task), world_path);
  if (!setup) {
    spdlog::error("{}", setup.error().str());
    return 2;
  }
  for (std::size_t i = 0; i < config.robots.size(); ++i)
    if (const std::string& at = config.robots[i].at; !at.empty() && !setup->domain.location(at))
      return usage_error("robots/" + std::to_string(i) + "/at: robot '" + config.robots[i].name +
                         "' starts at '" + at + "', which the domain does not know");
  const Domain robot_domain = setup->domain;  // outlives the DDS bridges that read it
  dds_options.places = place_poses(robot_domain);
  dds_options.vocabulary = &robot_domain;

  logging::set_style({.timestamps = true});
  dds::route_cyclone_log();
  std::optional<TruthDir> truth_dir;
  if (fleet && config.robot == "sim") {
    truth_dir.emplace();
    if (truth_dir->path().empty()) {
      spdlog::error("cannot make a directory for the fleet's shared world: {}",
                    std::strerror(errno));
      return 1;
    }
  }
  // One link per robot: its DDS bridge in its partition and, with sim, its own situate-sim.
  std::vector<std::unique_ptr<RobotLink>> links;
  std::vector<std::unique_ptr<DdsOutsideRobot>> outside;
  for (const RobotConfig& robot : config.robots) {
    dds::DdsRobotOptions o = dds_options;
    if (!robot.partition.empty())
      o.partition = robot.partition;
    else if (config.robot == "sim")  // never a simulator of another server on this machine
      o.partition = "sim-" + std::to_string(::getpid()) + (fleet ? "-" + robot.name : "");
    else if (fleet)
      o.partition = robot.name;
    if (!fleet && flags.dds_partition) o.partition = *flags.dds_partition;
    auto link = std::make_unique<RobotLink>();
    const std::string truth_file = truth_dir ? truth_dir->path() + "/truth-0.json" : std::string();
    if (std::string err = link->open(config, robot, o, flags.sim_time_scale.value_or(0.0),
                                     domain_path, world_path, truth_file);
        !err.empty()) {
      spdlog::error("robot '{}': {}", robot.name, err);
      return 1;
    }
    outside.push_back(std::make_unique<DdsOutsideRobot>(link->robot(), link->sim(), config.robot,
                                                        truth_dir ? truth_dir->path() : ""));
    links.push_back(std::move(link));
  }

  AppSettings app_settings;
  for (std::size_t i = 0; i < config.robots.size(); ++i)
    app_settings.robots.push_back(
        {config.robots[i].name, &links[i]->robot(), outside[i].get(), config.robots[i].at});
  app_settings.robot_kind = config.robot;
  app_settings.domain_path = domain_path;
  app_settings.setup = std::move(setup).value();
  app_settings.task_path = resolve_path(config.task);
  app_settings.world_path = world_path;
  app_settings.worlds_dir = std::filesystem::path(app_settings.world_path).parent_path().string();
  app_settings.step_delay_ms = config.step_delay_ms;
  app_settings.cycle_deadline_ms = config.cycle_deadline_ms;
  app_settings.planning_algorithm = situate::parse_algorithm(config.planning_algorithm)
                                        .value_or(situate::SearchAlgorithm::kAnytime);
  app_settings.help_timeout_s = config.help_timeout_s;
  nlohmann::json fleet_names = nlohmann::json::array();
  for (const RobotConfig& r : config.robots) fleet_names.push_back(r.name);
  app_settings.run_config = {{"robot", config.robot},
                             {"robots", std::move(fleet_names)},
                             {"world", app_settings.world_path},
                             {"task", app_settings.task_path},
                             {"planning_algorithm", config.planning_algorithm}};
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
  for (std::size_t i = 0; i < links.size(); ++i)
    links[i]->notice([a = app->get(), name = config.robots[i].name](const SimProcessEvent& e) {
      a->robot_notice(name, "sim_process",
                      e.detail + (e.pid ? " (pid " + std::to_string(e.pid) + ")" : ""),
                      e.what == "exited");
    });
  Api api(**app, config, &metrics);
  HttpServer server(
      api, hub,
      ServerOptions{.address = config.address, .port = config.port, .threads = config.io_threads});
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
  for (auto& link : links) link->stop();
  (*store)->stop();
  spdlog::info("stopped");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  logging::init("situate-server");
  ServerFlags flags;
  if (const int rc = parse_server_flags(argc, argv, flags); rc >= 0) return rc;
  if (flags.version) {
    std::cout << "situate-server " << kVersion << "\n";
    return 0;
  }
  if (flags.check_config) return check_config(*flags.check_config);

  ServerConfig file;
  if (flags.config) {
    auto c = load_config_file(resolve_path(*flags.config));
    if (!c) {
      spdlog::error("{}", c.error().str());
      return 2;
    }
    file = std::move(c).value();
  }
  ServerConfig config = with_flags(std::move(file), flags);
  apply_env_tokens(config, [](const char* name) -> const char* { return std::getenv(name); });
  // Both were checked as they were read: the flag by its validator, the file by its schema.
  if (!logging::set_level(config.log_level))
    return usage_error("--log-level must be one of " + std::string(logging::level_names()));

  const StoreSettings store_settings{.path = config.db,
                                     .max_runs = config.max_runs,
                                     .max_cycles = config.max_cycles,
                                     .max_events = config.max_events};
  if (flags.export_run) return export_run(store_settings, flags);
  return serve(std::move(config), flags, store_settings);
}
