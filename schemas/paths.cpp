#include "schemas/paths.hpp"

#include <filesystem>
#include <system_error>
#include <vector>

namespace situate {

namespace fs = std::filesystem;

std::string resolve_path(const std::string& path) {
  if (path.empty()) return path;
  const fs::path p(path);
  std::error_code ec;
  if (p.is_absolute() || fs::exists(p, ec)) return path;
  std::vector<fs::path> bases;
#ifdef SITUATE_SOURCE_DIR
  bases.emplace_back(SITUATE_SOURCE_DIR);
#endif
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path())
      bases.push_back(d);
  for (const auto& b : bases)
    if (fs::exists(b / p, ec)) return (b / p).string();
  return path;
}

}  // namespace situate
