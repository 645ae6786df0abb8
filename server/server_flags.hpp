#pragma once
// situate-server's command line: the flags (CLI11, --help generated from them), each checked
// against its range in schemas/limits.hpp as it is read, and laid over the configuration file.
#include <cstdint>
#include <optional>
#include <string>

#include "server/config.hpp"

namespace situate::server {

struct ServerFlags {
  bool version = false;
  std::optional<std::string> config, check_config, db, robot, world, domain, task, log_level,
      dds_partition, dds_profile, robots;
  std::string export_format = "json";     // with --export-run: json or mcap
  std::optional<std::string> export_out;  // with --export-run: the file to write (default stdout)
  std::optional<long long> port, dds_domain, export_run;
  std::optional<double> sim_time_scale;
};

// Parses argv. -1: go on; otherwise the program's exit code (0 after --help, 2 for a bad
// command line, with one error in the log).
int parse_server_flags(int argc, char** argv, ServerFlags& flags);

// The configuration with the flags laid over it (a flag wins over the file).
ServerConfig with_flags(ServerConfig config, const ServerFlags& flags);

}  // namespace situate::server
