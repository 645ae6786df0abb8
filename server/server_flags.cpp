#include "server/server_flags.hpp"

#include "logging/logging.hpp"
#include "schemas/command_line.hpp"
#include "schemas/limits.hpp"

namespace situate::server {

namespace {

constexpr const char* kAbout =
    "The Situate server: REST and WebSocket endpoints, the dashboard and kiosk, the dialogue\n"
    "manager and the inference cycle, every cycle logged to SQLite, the robot over Cyclone DDS.";

constexpr const char* kEnvironment =
    R"(Environment: SITUATE_OPERATOR_TOKEN and SITUATE_KIOSK_TOKEN, when set, replace the
configured tokens of those roles. SITUATE_SIM names the situate-sim program (default: beside
this one). CYCLONEDDS_URI overrides the DDS configuration; on a secure one
(deploy/cyclonedds-loopback-secure.xml) SITUATE_DDS_SECURITY names this server's identity and
SITUATE_SIM_DDS_SECURITY its simulator child's. SITUATE_LOG_LEVEL overrides the log level.
Relative paths are looked up in the current directory, then in the source tree and beside the
executable.)";

// A level logging::parse_level knows: "--log-level: takes one of trace, debug, ...".
CLI::Validator a_log_level() {
  return CLI::Validator(
      [](const std::string& v) {
        return logging::parse_level(v) ? std::string()
                                       : "takes one of " + std::string(logging::level_names());
      },
      "LEVEL");
}

}  // namespace

int parse_server_flags(int argc, char** argv, ServerFlags& f) {
  CLI::App app{kAbout, "situate-server"};
  command_line_defaults(app);
  app.footer(kEnvironment);
  app.add_flag("--version", f.version, "the version, and exit");
  app.add_option("--config", f.config,
                 "the configuration (tokens and roles, limits, paths); see "
                 "deploy/situate.example.json")
      ->type_name("FILE");
  app.add_option("--port", f.port,
                 "port on 127.0.0.1 (0: pick a free port); prints \"listening on "
                 "http://127.0.0.1:PORT\" once it listens")
      ->check(whole_number_within(limits::kPort))
      ->type_name("N");
  app.add_option("--db", f.db, "the SQLite database (created when missing)")->type_name("FILE");
  app.add_option("--robot", f.robot,
                 "sim (the default): starts situate-sim --world FILE as this server's child "
                 "process and commands it over Cyclone DDS, exactly as the real robot; restarts "
                 "it when it dies. dds: whatever robot is on the DDS domain (Golem-III, or a "
                 "situate-sim you started). Both use deploy/cyclonedds-loopback.xml unless "
                 "CYCLONEDDS_URI is set")
      ->check(CLI::IsMember({"sim", "dds"}))
      ->type_name("sim|dds");
  app.add_option("--dds-domain", f.dds_domain, "the DDS domain id (default 0)")
      ->check(whole_number_within(limits::kDdsDomain))
      ->type_name("N");
  app.add_option("--dds-partition", f.dds_partition,
                 "the robot's partition (default: golem with dds; sim-<pid> with sim, so that "
                 "several servers on one machine never share a simulator)")
      ->check(not_empty())
      ->type_name("P");
  app.add_option("--dds-profile", f.dds_profile,
                 "how the robot's messages go on DDS: situate (the default: Situate's own "
                 "topics in the robot's partition) or ros2 (ROS 2's names and types in the ROS "
                 "namespace /<partition>, for a robot that speaks ROS 2; docs/ros2.md); it "
                 "overrides the configuration's dds_profile")
      ->check(CLI::IsMember({"situate", "ros2"}))
      ->type_name("situate|ros2");
  app.add_option("--robots", f.robots,
                 "the fleet, by name (a,b,c): one server drives them all, each order to the "
                 "robot that would finish it first (docs/fleet.md); it overrides the "
                 "configuration's robots")
      ->check([](const std::string& v) {
        auto r = parse_robot_list(v);
        return r ? std::string() : r.error().message;
      })
      ->type_name("NAMES");
  app.add_option("--sim-time-scale", f.sim_time_scale,
                 "with sim: a move of situate-sim takes the domain's travel time x X seconds "
                 "(default 0: at once; 1 shows believable motion)")
      ->check(number_from_zero_to(limits::kMaxTimeScale))
      ->type_name("X");
  app.add_option("--world", f.world,
                 "the world (default robot/sim/worlds/paper.json): with sim the true world and "
                 "the assistant's report, with dds the report only")
      ->type_name("FILE");
  app.add_option("--domain", f.domain,
                 "the domain (default inference/domains/supermarket/domain.json)")
      ->type_name("FILE");
  app.add_option("--task", f.task,
                 "the task structure (default inference/domains/supermarket/task.json)")
      ->type_name("FILE");
  auto* export_run = app.add_option("--export-run", f.export_run,
                                    "write run ID of the database (as --format says) on stdout, "
                                    "or to --out FILE, and exit")
                         ->check(whole_number_within({1, limits::kRetained.max}))
                         ->type_name("ID");
  app.add_option("--format", f.export_format,
                 "with --export-run: json (the default: the run, its cycles with their trees, "
                 "events, orders and help requests) or mcap (the same as an MCAP recording for "
                 "Foxglove, a channel per kind of record; binary, so not to a terminal)")
      ->check(CLI::IsMember({"json", "mcap"}))
      ->needs(export_run)
      ->type_name("json|mcap");
  app.add_option("--out", f.export_out, "with --export-run: write the run to FILE, not stdout")
      ->check(not_empty())
      ->needs(export_run)
      ->type_name("FILE");
  app.add_option("--log-level", f.log_level,
                 "trace, debug (adds the access log), info (default), warn, error, critical or "
                 "off; SITUATE_LOG_LEVEL overrides it, and it overrides the configuration's "
                 "log_level")
      ->check(a_log_level())
      ->type_name("LEVEL");
  app.add_option("--check-config", f.check_config,
                 "check the configuration file F (schema, tokens, paths) and exit: 0 and \"ok\" "
                 "when it is good, 2 and the fault with its JSON pointer")
      ->type_name("F");
  return parse_command_line(app, argc, argv);
}

ServerConfig with_flags(ServerConfig config, const ServerFlags& f) {
  if (f.port) config.port = static_cast<std::uint16_t>(*f.port);
  if (f.db) config.db = *f.db;
  if (f.robot) config.robot = *f.robot;
  if (f.dds_profile) config.dds_profile = *f.dds_profile;
  if (f.world) config.world = *f.world;
  if (f.domain) config.domain = *f.domain;
  if (f.task) config.task = *f.task;
  if (f.log_level) config.log_level = *f.log_level;
  if (f.robots)
    if (auto r = parse_robot_list(*f.robots)) config.robots = std::move(r).value();
  return config;
}

}  // namespace situate::server
