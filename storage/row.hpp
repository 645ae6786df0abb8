#pragma once
// What every table's row shares: an id (AUTOINCREMENT, never reused, so a client may hold it
// across retention), a time stamp in wall-clock milliseconds, and JSON held as text.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "storage/sqlite.hpp"

namespace situate {

// Wall-clock milliseconds since 1970: the time stamp of every stored and streamed event.
std::int64_t now_ms();

// A row's id as text (the API's path segments, an order id as InputEvent and OrderEvent carry
// it): decimal digits, above 0; nullopt otherwise.
std::optional<std::int64_t> parse_id(std::string_view s);

namespace storage {

// A JSON column of the current row: parsed, or null when the column is NULL.
nlohmann::json json_column(const sqlite::Statement& s, int col);

}  // namespace storage
}  // namespace situate
