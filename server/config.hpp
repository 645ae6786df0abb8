#pragma once
// The server's configuration file (deploy/situate.example.json) and the environment that
// overrides it. Tokens and their roles live here; nothing else in the server knows where a
// token came from.
#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "inference/result.hpp"

namespace situate::server {

// Kiosks may place orders and read kiosk orders; operators may do everything.
enum class Role { kKiosk, kOperator };
std::string to_string(Role r);
std::optional<Role> parse_role(std::string_view s);

struct TokenEntry {
  std::string token;
  Role role = Role::kKiosk;
  std::string name;  // who holds it, for logs ("kiosk-1"); never the token itself
};

struct Limits {
  std::size_t body_bytes = std::size_t{64} * 1024;   // larger bodies: 413
  std::size_t header_bytes = std::size_t{8} * 1024;  // larger headers: 431 (Beast's header limit)
  // A request must arrive whole, and a response be taken whole, within this; a keep-alive
  // connection idle this long is closed.
  int request_timeout_ms = 30000;
  std::size_t ws_queue = 256;  // messages queued per WebSocket session; past it: dropped
  std::size_t ws_send_buffer_bytes =
      262144;  // the kernel's send buffer per WebSocket (0: the kernel's own)
  // A client address that sends this many unknown tokens within a minute gets 429 until the
  // minute is over (0: no limit).
  int bad_tokens_per_minute = 10;
  // Connections open at once (HTTP and WebSocket); one more is answered 503 and closed. The
  // server raises its open-file limit to fit (RLIMIT_NOFILE, up to the hard limit).
  std::size_t connections = 1024;
};

// One robot of the fleet the server drives (docs/fleet.md).
struct RobotConfig {
  std::string name;       // [a-z0-9_-], 1..32 characters, unique in the fleet
  std::string at;         // where it starts ("": where the world file says, else home)
  std::string partition;  // its DDS partition, or ROS 2 namespace ("": its name; with sim, unique)
  bool operator==(const RobotConfig&) const = default;
};
// Checks a robot's name; "" when it is good, else why not.
std::string robot_name_fault(const std::string& name);
// "a,b,c" (--robots) -> robots of those names; an error names the bad one.
Result<std::vector<RobotConfig>> parse_robot_list(const std::string& list);

struct ServerConfig {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8080;
  int io_threads = 2;
  std::vector<TokenEntry> tokens;
  // Origins allowed to open the stream or call the API from a browser. A request without an
  // Origin header (curl, scripts), or whose Origin is the server's own (http://<Host>), is allowed.
  std::vector<std::string> allowed_origins;
  // Host names the server answers to (the Host header, port aside), against DNS rebinding: a
  // page whose name was made to resolve to this robot still names itself in Host. IP literals
  // and localhost are always allowed; a robot reached by name needs that name here ("*": any).
  std::vector<std::string> allowed_hosts;
  Limits limits;
  std::string db = "situate.db";
  std::string robot = "sim";  // sim | dds
  // The fleet (at most limits::kRobots): one robot, golem, unless the configuration or
  // --robots says more.
  std::vector<RobotConfig> robots = {{"golem", "", ""}};
  // How the robot's messages go on DDS (robot/dds/core/profile.hpp): situate | ros2 (docs/ros2.md).
  std::string dds_profile = "situate";
  // With ros2: the ROS 2 distribution of the robot's Nav2, humble | iron | jazzy (its
  // NavigateToPose result differs between them; robot/dds/core/profile.hpp).
  std::string ros2_distro = "jazzy";
  // With ros2: the robot's ROS namespace ("" /<robot>, "/" the root, or "/site/floor2/golem") and
  // remappings of the profile's names, "from:=to" ("diagnostics:=/diagnostics"); docs/ros2.md.
  std::string ros2_namespace;
  std::vector<std::string> ros2_remap;
  std::string world = "robot/sim/worlds/paper.json";
  std::string domain = "inference/domains/supermarket/domain.json";
  std::string task = "inference/domains/supermarket/task.json";
  std::string web_root = "web/dist";  // the built pages (make web), served at / and /kiosk
  int step_delay_ms = 0;              // pause between dialogue-manager steps (to watch a run live)
  int cycle_deadline_ms =
      10000;  // an inference cycle's time budget; past it the robot asks for help (0: none)
  // The planner's search in each cycle: anytime (its best plan by the deadline, with a proven
  // bound; A*'s optimum when it has time to finish) or astar (exact, nothing if cut short).
  std::string planning_algorithm = "anytime";
  // How long a help request waits for an answer; past it the order that needed it fails and
  // the robot serves the next one (0: for ever).
  int help_timeout_s = 300;
  // trace | debug (adds the access log) | info | warn | error | critical | off
  // (logging/logging.hpp); --log-level and SITUATE_LOG_LEVEL override it.
  std::string log_level = "info";
  // Retention (storage/retention.hpp).
  std::size_t max_runs = 100;
  std::size_t max_cycles = 20000;
  std::size_t max_events = 500000;
};

// Checked against schemas/config.schema.json first (types, ranges, enums, unknown keys: a typo
// must not silently fall back to a default), then what the schema does not say (a token's
// length in bytes). Faults carry the file and the JSON pointer.
Result<ServerConfig> parse_config(const nlohmann::json& j, const std::string& source);

// The keys parse_config reads in each object, by the object's JSON pointer ("" the top level,
// "/tokens/-" every token). tests/server/config_test.cpp holds the schema to them.
const std::map<std::string, std::set<std::string>>& config_keys();
Result<ServerConfig> load_config_file(const std::string& path);

// SITUATE_OPERATOR_TOKEN / SITUATE_KIOSK_TOKEN, when set and not empty, replace every
// configured token of that role. `getenv` is injectable for tests.
void apply_env_tokens(ServerConfig& c, const char* (*getenv_fn)(const char*));

}  // namespace situate::server
