#include "server/route_table.hpp"

#include <array>
#include <vector>

namespace situate::server {

std::span<const std::string_view> roles_of(Access access) {
  static constexpr std::array<std::string_view, 2> kAny{"kiosk", "operator"};
  static constexpr std::array<std::string_view, 1> kOperatorOnly{"operator"};
  switch (access) {
    case Access::kPublic:
      return {};
    case Access::kAnyRole:
      return kAny;
    case Access::kOperator:
      return kOperatorOnly;
  }
  return {};
}

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> out;
  while (!path.empty()) {
    if (path.front() == '/') {
      path.remove_prefix(1);
      continue;
    }
    const auto slash = path.find('/');
    out.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path = path.substr(slash);
  }
  return out;
}

namespace {

// Whether `segments` fit `pattern`; the {..} segment's text goes to `param`.
bool fits(const std::vector<std::string_view>& pattern,
          const std::vector<std::string_view>& segments, std::string_view& param) {
  if (pattern.size() != segments.size()) return false;
  std::string_view found;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i].starts_with('{') && pattern[i].ends_with('}')) {
      found = segments[i];
    } else if (pattern[i] != segments[i]) {
      return false;
    }
  }
  param = found;
  return true;
}

}  // namespace

RouteMatch match_route(std::span<const Route> table, std::string_view method,
                       std::string_view path) {
  const auto segments = split_path(path);
  RouteMatch m;
  for (const Route& r : table) {
    std::string_view param;
    // A literal segment wins over a {..} one: /cycles/cancel is not /cycles/{id}. Rows with
    // the literal come first in a table; a path that fits a later template is skipped once
    // one has fitted.
    if (!m.path.empty() && r.path != m.path) continue;
    if (!fits(split_path(r.path), segments, param)) continue;
    m.path = r.path;
    m.param = param;
    m.allow += (m.allow.empty() ? "" : ", ") + std::string(r.method);
    if (r.method == method) m.route = &r;
  }
  return m;
}

}  // namespace situate::server
