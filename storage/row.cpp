// Ids, time stamps and JSON columns, as every table stores them.
#include "storage/row.hpp"

#include <charconv>
#include <chrono>

namespace situate {

std::int64_t now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

std::optional<std::int64_t> parse_id(std::string_view s) {
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

namespace storage {

nlohmann::json json_column(const sqlite::Statement& s, int col) {
  if (s.is_null(col)) return nullptr;
  return nlohmann::json::parse(s.text(col));
}

}  // namespace storage
}  // namespace situate
