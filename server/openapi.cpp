#include "server/openapi.hpp"

#include <cctype>
#include <map>
#include <string>
#include <utility>

#include "schemas/json_io.hpp"
#include "server/version.hpp"

namespace situate::server {

// server/openapi.json, embedded by CMake (cmake/EmbedText.cmake).
extern const char* const openapi_json;

using nlohmann::json;

const json& openapi_document() {
  static const json doc = [] {
    json d = json::parse(openapi_json);
    d["info"]["version"] = std::string(kVersion);  // the CMake project's, not a copy
    return d;
  }();
  return doc;
}

namespace {

using Key = std::pair<std::string, std::string>;  // method in lower case, path

// Every request body of the document. Each schema is the whole document with a "$ref" to the
// body's schema at its root: draft-07 ignores the siblings of a $ref, and the references
// inside (#/components/schemas/...) resolve against the same document.
std::map<Key, std::unique_ptr<RequestBody>> compile_request_bodies() {
  const json& doc = openapi_document();
  std::map<Key, std::unique_ptr<RequestBody>> out;
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      if (!op.is_object() || !op.contains("requestBody")) continue;
      const std::string at =
          pointer_join(pointer_join(pointer_join("/paths", path), method), "requestBody");
      json root = doc;
      root["$ref"] =
          "#" +
          pointer_join(pointer_join(pointer_join(at, "content"), "application/json"), "schema");
      auto body = std::make_unique<RequestBody>(
          RequestBody{op["requestBody"].value("required", false), JsonSchema(std::move(root))});
      out.emplace(Key{method, path}, std::move(body));
    }
  }
  return out;
}

}  // namespace

const RequestBody* request_body(std::string_view method, std::string_view path) {
  static const auto bodies = compile_request_bodies();
  std::string m(method);
  for (char& c : m) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto it = bodies.find(Key{m, std::string(path)});
  return it == bodies.end() ? nullptr : it->second.get();
}

}  // namespace situate::server
