#pragma once
// The offline programs' command lines (CLI11, Debian's libcli11-dev): --help is generated from
// the options; a bad command line is one line on stderr, "PROGRAM: what is wrong (try
// --help)", and exit code 2.
#include <CLI/CLI.hpp>

#include <iostream>

namespace situate::offline {

// Parses argv into `app`. -1: go on; otherwise the program's exit code (0 after --help).
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << " (try --help)\n";
    return 2;
  }
}

}  // namespace situate::offline
