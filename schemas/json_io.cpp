#include "schemas/json_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace situate {

using nlohmann::json;

std::string pointer_join(const std::string& base, std::string_view token) {
  std::string out = base;
  out += '/';
  for (const char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string pointer_join(const std::string& base, std::size_t index) {
  return base + '/' + std::to_string(index);
}

std::string dump_text(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Result<Term> parse_term_at(std::string_view text, const std::string& source,
                           const std::string& pointer) {
  auto t = parse_term(text);
  if (!t) return Error{source, pointer, "cannot read the term: " + t.error().message};
  return t;
}

namespace {

// --- Reading ----------------------------------------------------------------------------

std::string describe_size(std::uintmax_t bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%ju bytes (%.1f MiB)", bytes,
                static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

// 1-based line and column of the byte at `index`; the column counts characters, not the
// continuation bytes of UTF-8 sequences, so it matches what an editor shows.
std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t index) {
  index = std::min(index, text.size());
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < index; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0u) != 0x80u) {
      ++column;
    }
  }
  return {line, column};
}

std::string at_line_column(std::string_view text, std::size_t index) {
  const auto [line, column] = line_and_column(text, index);
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Index of the first bracket nested deeper than kMaxJsonDepth, if any. Strings are skipped
// so brackets inside them do not count.
std::optional<std::size_t> too_deep_at(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at ...: "
// prefix, which we replace by our own position.
std::string parse_error_detail(const std::string& what) {
  std::string rest = what;
  if (const auto b = rest.find("] "); b != std::string::npos) rest = rest.substr(b + 2);
  if (const auto c = rest.find(": "); c != std::string::npos) rest = rest.substr(c + 2);
  return rest;
}

// A key given twice in one object: nlohmann keeps the last value without a word, so
// {"item":"soda","item":"beer"} would order a beer. The parser's callback sees each key as it
// is read; `at` is the JSON pointer of the second one.
struct DuplicateKey {
  std::string at, key;
};

class DuplicateKeys {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.push_back({false, {}, 0, ""});
        break;
      case json::parse_event_t::array_start:
        frames_.push_back({true, {}, 0, ""});
        break;
      case json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) throw DuplicateKey{pointer(), f.key};
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        element_done();
        break;
      case json::parse_event_t::value:
        element_done();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    std::set<std::string> keys;
    std::size_t index;
    std::string key;
  };
  void element_done() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string pointer() const {
    std::string p;
    for (const auto& f : frames_) p = f.array ? pointer_join(p, f.index) : pointer_join(p, f.key);
    return p;
  }
  std::vector<Frame> frames_;
};

}  // namespace

Result<json> parse_json_text(std::string_view text, const std::string& source) {
  if (std::all_of(text.begin(), text.end(),
                  [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; })) {
    return Error{source, "", "empty: there is no JSON value, only white space"};
  }
  if (const auto deep = too_deep_at(text)) {
    return Error{source, "",
                 "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep at " +
                     at_line_column(text, *deep)};
  }
  try {
    return json::parse(text, DuplicateKeys());
  } catch (const DuplicateKey& d) {
    return Error{source, d.at,
                 "the key '" + d.key + "' is given twice in one object: which one is meant?"};
  } catch (const json::parse_error& e) {
    // e.byte counts the bytes read, the offending one included: the position is the last
    // character of the token that broke the syntax.
    const std::size_t index = e.byte > 0 ? e.byte - 1 : 0;
    return Error{
        source, "",
        "malformed JSON at " + at_line_column(text, index) + ": " + parse_error_detail(e.what())};
  } catch (const json::exception& e) {
    // Not a syntax error but a value the parser cannot hold, such as 10e999 (found by the
    // fuzzers: nlohmann throws out_of_range 406 for it, which must not escape).
    return Error{source, "", std::string("malformed JSON: ") + parse_error_detail(e.what())};
  }
}

Result<json> read_json_file(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) return Error{path, "", "cannot open the file: it does not exist"};
  if (fs::is_directory(status)) return Error{path, "", "cannot open the file: it is a directory"};

  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Error{path, "", "cannot open the file: " + std::generic_category().message(errno)};
  }
  // Read at most one byte past the limit, whatever the file claims to be (it may be a pipe).
  std::string text;
  std::vector<char> buf(std::size_t{1} << 16);
  while (text.size() <= max_bytes) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) break;
    text.append(buf.data(), n);
  }
  if (in.bad()) return Error{path, "", "cannot read the file"};
  if (text.size() > max_bytes) {
    const auto size = fs::file_size(path, ec);
    return Error{path, "",
                 "the file is too large: " +
                     (ec ? "more than " + describe_size(max_bytes) : describe_size(size)) +
                     ", the limit is " + describe_size(max_bytes)};
  }
  if (text.empty()) return Error{path, "", "the file is empty"};
  return parse_json_text(text, path);
}

}  // namespace situate
