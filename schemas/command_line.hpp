#pragma once
// The programs' command lines, one way for all (CLI11, Debian's libcli11-dev): --help is
// generated from the options; a bad command line is one error in the log (logging/logging.hpp),
// "PROGRAM: error: what is wrong (try --help)", and exit code 2.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <string>

#include "schemas/limits.hpp"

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

// A whole number within `r` (schemas/limits.hpp), read as text so that a value beyond every
// integer type is refused too: "--port: takes 0..65535".
inline CLI::Validator whole_number_within(limits::Range r) {
  const std::string range = std::to_string(r.min) + ".." + std::to_string(r.max);
  return CLI::Validator(
      [r, range](const std::string& v) -> std::string {
        std::size_t digits = v.size();
        const bool negative = !v.empty() && v.front() == '-';
        if (negative) --digits;
        if (digits == 0 || digits > 18 ||
            v.find_first_not_of("0123456789", negative ? 1 : 0) != std::string::npos)
          return "takes " + range;
        const long long n = std::stoll(v);
        return n < r.min || n > r.max ? "takes " + range : std::string();
      },
      range);
}

// A number from 0 to `max` (no NaN, no infinity): "--sim-time-scale: takes 0..1000000".
inline CLI::Validator number_from_zero_to(double max) {
  const std::string range = "0.." + std::to_string(static_cast<long long>(max));
  return CLI::Validator(
      [max, range](const std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        return v.empty() || *end != '\0' || !(x >= 0.0) || x > max ? "takes " + range
                                                                   : std::string();
      },
      range);
}

// Text that is not empty.
inline CLI::Validator not_empty() {
  return CLI::Validator(
      [](const std::string& v) {
        return v.empty() ? std::string("must not be empty") : std::string();
      },
      "");
}

}  // namespace situate
