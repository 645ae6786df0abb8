#pragma once
// The programs' command lines, one way for all (CLI11, Debian's libcli11-dev): --help is
// generated from the options; a bad command line is one error in the log (logging/logging.hpp),
// "PROGRAM: error: what is wrong (try --help)", and exit code 2.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

namespace situate {

// Call first, before the options: an option given twice takes its last value, as a script that
// appends to a command line expects (an option of several values collects them all).
inline void command_line_defaults(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

// Parses argv into `app`. -1: go on; otherwise the program's exit code (0 after --help).
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    spdlog::error("{} (try --help)", e.what());
    return 2;
  }
}

}  // namespace situate
