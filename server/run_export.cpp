#include "server/run_export.hpp"

#include "server/version.hpp"
#include "storage/run_mcap.hpp"

namespace situate::server {

std::optional<ExportFormat> parse_export_format(std::string_view name) {
  if (name == "json") return ExportFormat::kJson;
  if (name == "mcap") return ExportFormat::kMcap;
  return std::nullopt;
}

ExportFile export_file(const nlohmann::json& exported, ExportFormat format, std::int64_t id) {
  const std::string stem = "situate-run-" + std::to_string(id);
  if (format == ExportFormat::kMcap)
    return {"application/octet-stream", stem + ".mcap",
            run_to_mcap(exported, "situate-server " + std::string(kVersion))};
  // What a robot heard need not be UTF-8: its invalid bytes become U+FFFD, never an exception.
  return {"application/json", stem + ".json",
          exported.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"};
}

}  // namespace situate::server
