#pragma once
// A logged run as a file for offline study, one way for the command line (--export-run ID
// --format F) and the API (GET /api/v1/runs/{id}/export?format=F): the same bytes from both.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace situate::server {

enum class ExportFormat { kJson, kMcap };

// "json" or "mcap"; nullopt otherwise.
std::optional<ExportFormat> parse_export_format(std::string_view name);

struct ExportFile {
  std::string content_type;  // application/json or application/octet-stream
  std::string filename;      // situate-run-ID.json or .mcap
  std::string body;
};

// `exported` is RunRepository::export_run's JSON of run `id`: as indented JSON text, or as MCAP
// (storage/run_mcap.hpp) written by this server's version.
ExportFile export_file(const nlohmann::json& exported, ExportFormat format, std::int64_t id);

}  // namespace situate::server
