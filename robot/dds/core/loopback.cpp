#include "robot/dds/core/loopback.hpp"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <vector>

namespace situate::dds {

namespace fs = std::filesystem;

std::string find_shipped_file(const std::string& rel) {
  std::error_code ec;
  std::vector<fs::path> candidates;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path dir = exe.parent_path();
    candidates.push_back(dir / ".." / ".." / rel);                 // <repo>/build/bin
    candidates.push_back(dir / ".." / "share" / "situate" / rel);  // <prefix>/bin
  }
  candidates.push_back(fs::path(SITUATE_SOURCE_DIR) / rel);  // the source tree
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec).string();
  return "";
}

std::string find_loopback_config() {
  return find_shipped_file("deploy/cyclonedds-loopback.xml");
}

std::string ensure_loopback_config() {
  static std::mutex mu;  // setenv is not thread-safe; serialise our own calls at least
  std::lock_guard lock(mu);
  const char* now = std::getenv("CYCLONEDDS_URI");
  if (now && *now) return now;
  const std::string file = find_loopback_config();
  if (file.empty()) return "";
  std::string uri = "file://" + file;
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  return uri;
}

}  // namespace situate::dds
