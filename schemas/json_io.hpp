#pragma once
// Reading JSON from outside (files, request bodies). Every fault comes back as an Error naming
// the source and either the JSON pointer of the offending value or the line and column of the
// syntax error. Checking it against a JSON Schema: schemas/json_schema.hpp.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "inference/result.hpp"
#include "inference/term.hpp"

namespace situate {

// A domain or state file is a few kilobytes; the limit keeps a wrong path (a log, a dump)
// from being read whole into memory.
inline constexpr std::size_t kDefaultMaxJsonBytes = std::size_t{16} << 20;

// Deeper nesting than this is refused before parsing, so that validation (which recurses)
// cannot run out of stack on hostile input.
inline constexpr int kMaxJsonDepth = 128;

// Reads and parses one JSON file. Errors: the file cannot be opened, is empty, is larger than
// `max_bytes`, is nested too deeply, or is malformed (with line and column).
Result<nlohmann::json> read_json_file(const std::string& path,
                                      std::size_t max_bytes = kDefaultMaxJsonBytes);

// Parses JSON text that came from `source` (a file name, or e.g. "request body").
Result<nlohmann::json> parse_json_text(std::string_view text, const std::string& source);

// Parses a term found at `pointer` of `source`; the error carries both and the parser's message.
Result<Term> parse_term_at(std::string_view text, const std::string& source,
                           const std::string& pointer);

// "/a/b" + "c/d" -> "/a/b/c~1d" (RFC 6901 escaping of one reference token).
std::string pointer_join(const std::string& base, std::string_view token);
std::string pointer_join(const std::string& base, std::size_t index);

// Compact JSON text for the wire. Strings that came from outside (a Host header, what a robot
// heard) need not be UTF-8: their invalid bytes become U+FFFD instead of an exception.
std::string dump_text(const nlohmann::json& j);

}  // namespace situate
