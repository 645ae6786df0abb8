#include "server/config.hpp"

#include <cstdlib>
#include <set>

#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"
#include "schemas/limits.hpp"

namespace situate::server {

using nlohmann::json;

std::string to_string(Role r) {
  return r == Role::kOperator ? "operator" : "kiosk";
}

std::optional<Role> parse_role(std::string_view s) {
  if (s == "operator") return Role::kOperator;
  if (s == "kiosk") return Role::kKiosk;
  return std::nullopt;
}

std::string robot_name_fault(const std::string& name) {
  if (name.empty() || name.size() > 32) return "a robot's name has 1 to 32 characters";
  for (const char ch : name)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-'))
      return "a robot's name is of a-z, 0-9, _ and -: '" + name + "'";
  return "";
}

Result<std::vector<RobotConfig>> parse_robot_list(const std::string& list) {
  std::vector<RobotConfig> out;
  std::size_t from = 0;
  while (true) {
    const auto comma = list.find(',', from);
    const std::string name = list.substr(from, comma == std::string::npos ? comma : comma - from);
    if (const std::string why = robot_name_fault(name); !why.empty())
      return Error{"--robots", "", why};
    for (const auto& other : out)
      if (other.name == name) return Error{"--robots", "", "a second robot named '" + name + "'"};
    out.push_back({name, "", ""});
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  if (out.size() > static_cast<std::size_t>(limits::kRobots.max))
    return Error{"--robots", "", "at most " + std::to_string(limits::kRobots.max) + " robots"};
  return out;
}

namespace {

struct Reader {
  const std::string& source;
  std::optional<Error> error;

  void fail(const std::string& pointer, const std::string& message) {
    if (!error) error = Error{source, pointer, message};
  }
  bool object(const json& j, const std::string& pointer, const std::set<std::string>& keys) {
    if (!j.is_object()) {
      fail(pointer, "must be an object");
      return false;
    }
    for (const auto& [k, v] : j.items())
      if (!keys.count(k)) fail(pointer_join(pointer, k), "unknown key '" + k + "'");
    return !error;
  }
  void str(const json& j, const char* key, const std::string& pointer, std::string& out) {
    if (!j.contains(key)) return;
    if (!j[key].is_string()) return fail(pointer_join(pointer, key), "must be a string");
    out = j[key].get<std::string>();
  }
  // An integer within `range` (schemas/limits.hpp).
  template <class N>
  void num(const json& j, const char* key, const std::string& pointer, N& out,
           limits::Range range) {
    const long long lo = range.min, hi = range.max;
    if (!j.contains(key)) return;
    const json& v = j[key];
    if (!v.is_number_integer()) return fail(pointer_join(pointer, key), "must be an integer");
    const auto n = v.get<long long>();
    if (n < lo || n > hi)
      return fail(pointer_join(pointer, key),
                  "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    out = static_cast<N>(n);
  }
  // An array of strings at the top level, appended to `out`.
  void strings(const json& j, const char* key, std::vector<std::string>& out) {
    if (!j.contains(key)) return;
    const std::string pointer = pointer_join("", key);
    if (!j[key].is_array()) return fail(pointer, "must be an array");
    for (std::size_t i = 0; i < j[key].size(); ++i) {
      if (!j[key][i].is_string()) return fail(pointer_join(pointer, i), "must be a string");
      out.push_back(j[key][i].get<std::string>());
    }
  }
};

}  // namespace

const std::map<std::string, std::set<std::string>>& config_keys() {
  static const std::map<std::string, std::set<std::string>> keys = {
      {"",
       {"$comment",
        "listen",
        "io_threads",
        "tokens",
        "allowed_origins",
        "allowed_hosts",
        "limits",
        "db",
        "robot",
        "robots",
        "dds_profile",
        "ros2_distro",
        "ros2_namespace",
        "ros2_remap",
        "world",
        "domain",
        "task",
        "web_root",
        "step_delay_ms",
        "cycle_deadline_ms",
        "planning_algorithm",
        "help_timeout_s",
        "retention",
        "log_level"}},
      {"/listen", {"address", "port"}},
      {"/robots/-", {"name", "at", "partition"}},
      {"/tokens/-", {"token", "role", "name"}},
      {"/limits",
       {"body_bytes", "header_bytes", "request_timeout_ms", "ws_queue", "ws_send_buffer_bytes",
        "bad_tokens_per_minute", "connections"}},
      {"/retention", {"max_runs", "max_cycles", "max_events"}},
  };
  return keys;
}

Result<ServerConfig> parse_config(const json& j, const std::string& source) {
  // The schema first: its faults name the pointer and what was expected there. The reader
  // below keeps its own checks, so a value the schema lets through is still read safely.
  if (auto e = validate(j, schemas::config_schema_json, source)) return *e;
  ServerConfig c;
  Reader r{source, std::nullopt};
  const auto& keys = config_keys();
  if (!r.object(j, "", keys.at(""))) return *r.error;
  if (j.contains("listen") && r.object(j["listen"], "/listen", keys.at("/listen"))) {
    r.str(j["listen"], "address", "/listen", c.address);
    r.num(j["listen"], "port", "/listen", c.port, limits::kPort);
  }
  r.num(j, "io_threads", "", c.io_threads, limits::kIoThreads);
  if (j.contains("tokens")) {
    if (!j["tokens"].is_array())
      r.fail("/tokens", "must be an array");
    else
      for (std::size_t i = 0; i < j["tokens"].size(); ++i) {
        const auto p = pointer_join("/tokens", i);
        const json& t = j["tokens"][i];
        if (!r.object(t, p, keys.at("/tokens/-"))) break;
        TokenEntry e;
        std::string role;
        r.str(t, "token", p, e.token);
        r.str(t, "role", p, role);
        r.str(t, "name", p, e.name);
        if (e.token.size() < 8)
          r.fail(pointer_join(p, "token"), "a token must have at least 8 characters");
        const auto parsed = parse_role(role);
        if (!parsed)
          r.fail(pointer_join(p, "role"), "must be 'kiosk' or 'operator'");
        else
          e.role = *parsed;
        if (e.name.empty()) e.name = role;
        c.tokens.push_back(std::move(e));
      }
  }
  r.strings(j, "allowed_origins", c.allowed_origins);
  r.strings(j, "allowed_hosts", c.allowed_hosts);
  if (j.contains("limits") && r.object(j["limits"], "/limits", keys.at("/limits"))) {
    const json& l = j["limits"];
    r.num(l, "body_bytes", "/limits", c.limits.body_bytes, limits::kBodyBytes);
    r.num(l, "header_bytes", "/limits", c.limits.header_bytes, limits::kHeaderBytes);
    r.num(l, "request_timeout_ms", "/limits", c.limits.request_timeout_ms,
          limits::kRequestTimeoutMs);
    r.num(l, "ws_queue", "/limits", c.limits.ws_queue, limits::kWsQueue);
    r.num(l, "ws_send_buffer_bytes", "/limits", c.limits.ws_send_buffer_bytes,
          limits::kWsSendBufferBytes);
    r.num(l, "bad_tokens_per_minute", "/limits", c.limits.bad_tokens_per_minute,
          limits::kBadTokensPerMinute);
    r.num(l, "connections", "/limits", c.limits.connections, limits::kConnections);
  }
  r.str(j, "db", "", c.db);
  r.str(j, "robot", "", c.robot);
  if (c.robot != "sim" && c.robot != "dds") r.fail("/robot", "must be 'sim' or 'dds'");
  if (j.contains("robots")) {
    const json& rs = j["robots"];
    if (!rs.is_array() || rs.empty() || rs.size() > static_cast<std::size_t>(limits::kRobots.max)) {
      r.fail("/robots", "must be a list of 1.." + std::to_string(limits::kRobots.max) +
                            " robots, each {name, at?, partition?}");
    } else {
      c.robots.clear();
      for (std::size_t i = 0; i < rs.size(); ++i) {
        const auto p = pointer_join("/robots", i);
        if (!r.object(rs[i], p, keys.at("/robots/-"))) break;
        RobotConfig robot;
        r.str(rs[i], "name", p, robot.name);
        r.str(rs[i], "at", p, robot.at);
        r.str(rs[i], "partition", p, robot.partition);
        if (const std::string why = robot_name_fault(robot.name); !why.empty())
          r.fail(pointer_join(p, "name"), why);
        for (const auto& other : c.robots)
          if (other.name == robot.name)
            r.fail(pointer_join(p, "name"), "a second robot named '" + robot.name + "'");
        c.robots.push_back(std::move(robot));
      }
    }
  }
  r.str(j, "dds_profile", "", c.dds_profile);
  if (c.dds_profile != "situate" && c.dds_profile != "ros2")
    r.fail("/dds_profile", "must be 'situate' or 'ros2'");
  r.str(j, "ros2_distro", "", c.ros2_distro);
  if (c.ros2_distro != "humble" && c.ros2_distro != "iron" && c.ros2_distro != "jazzy")
    r.fail("/ros2_distro", "must be 'humble', 'iron' or 'jazzy'");
  // Their form is the schema's (a ROS namespace; from:=to of the profile's names).
  r.str(j, "ros2_namespace", "", c.ros2_namespace);
  r.strings(j, "ros2_remap", c.ros2_remap);
  r.str(j, "world", "", c.world);
  r.str(j, "domain", "", c.domain);
  r.str(j, "task", "", c.task);
  r.str(j, "web_root", "", c.web_root);
  r.str(j, "log_level", "", c.log_level);
  r.num(j, "step_delay_ms", "", c.step_delay_ms, limits::kStepDelayMs);
  r.num(j, "cycle_deadline_ms", "", c.cycle_deadline_ms, limits::kCycleDeadlineMs);
  r.str(j, "planning_algorithm", "", c.planning_algorithm);
  if (c.planning_algorithm != "anytime" && c.planning_algorithm != "astar")
    r.fail("/planning_algorithm", "must be 'anytime' or 'astar'");
  r.num(j, "help_timeout_s", "", c.help_timeout_s, limits::kHelpTimeoutS);
  if (j.contains("retention") && r.object(j["retention"], "/retention", keys.at("/retention"))) {
    r.num(j["retention"], "max_runs", "/retention", c.max_runs, limits::kRetained);
    r.num(j["retention"], "max_cycles", "/retention", c.max_cycles, limits::kRetained);
    r.num(j["retention"], "max_events", "/retention", c.max_events, limits::kRetained);
  }
  if (r.error) return *r.error;
  return c;
}

Result<ServerConfig> load_config_file(const std::string& path) {
  auto j = read_json_file(path, std::size_t{1} << 20);
  if (!j) return j.error();
  return parse_config(*j, path);
}

void apply_env_tokens(ServerConfig& c, const char* (*getenv_fn)(const char*)) {
  const auto replace = [&](const char* var, Role role) {
    const char* v = getenv_fn(var);
    if (v == nullptr || *v == '\0') return;
    std::erase_if(c.tokens, [&](const TokenEntry& t) { return t.role == role; });
    c.tokens.push_back({v, role, to_string(role) + " (from " + var + ")"});
  };
  replace("SITUATE_OPERATOR_TOKEN", Role::kOperator);
  replace("SITUATE_KIOSK_TOKEN", Role::kKiosk);
}

}  // namespace situate::server
