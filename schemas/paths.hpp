#pragma once
// Where the shipped files are (domains, task structures, worlds, web/): a relative path is
// tried against the current directory, the source tree this program was built from, and the
// executable's directory and its parents (build/bin/../..), in that order.
#include <string>

namespace situate {

// The first candidate that exists, or `path` unchanged when none does (the caller's error
// then names the path as given).
std::string resolve_path(const std::string& path);

}  // namespace situate
