#pragma once
// The one log of a Situate process, through spdlog's default logger: `spdlog::info(...)`,
// `spdlog::warn(...)` and so on anywhere, after `logging::init` at the top of main.
//
// Lines go to stderr. On a terminal or into a file they read "PROGRAM: message", with
// "warning: ", "error: " or "debug: " before the message when it is not at info level, and the
// local time first for the long-running programs. Under systemd (stderr is the journal, as
// JOURNAL_STREAM says) a line is "<N>message": the journal takes the priority N from the
// prefix and adds the time and the program's name itself.
//
// The level: SITUATE_LOG_LEVEL in the environment when set, else what the program's
// configuration or command line says (set_level), else info. Levels: trace, debug (the access
// log of the server), info, warn, error, critical, off.
#include <spdlog/spdlog.h>

#include <optional>
#include <string>
#include <string_view>

namespace situate::logging {

struct Style {
  bool timestamps = false;  // on a terminal or in a file; never into the journal
};

// Makes the default logger, named `program`, writing to stderr at the level of
// SITUATE_LOG_LEVEL (info when unset or not a level: a bad value is reported once).
void init(const std::string& program, Style style = {});
// Changes the lines' form from now on (a server turns timestamps on once it serves).
void set_style(Style style);

// "trace", "debug", "info", "warn" (or "warning"), "error", "critical", "off".
std::optional<spdlog::level::level_enum> parse_level(std::string_view name);
// The names parse_level takes, for messages and --help.
std::string_view level_names();

// Sets the level from the configuration or the command line, unless SITUATE_LOG_LEVEL is set
// (the environment wins, so a deployment can turn on debug without editing its files).
// False when `name` is not a level.
bool set_level(std::string_view name);

// Whether stderr is the systemd journal.
bool stderr_is_journal();

}  // namespace situate::logging
