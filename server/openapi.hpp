#pragma once
// The OpenAPI 3 document of every endpoint (GET /api/v1/openapi.json): server/openapi.json,
// compiled in by CMake, with the project's version set. Its request bodies' schemas are what
// the API checks bodies against.
#include <memory>
#include <nlohmann/json.hpp>
#include <string_view>

#include "schemas/json_schema.hpp"

namespace situate::server {

const nlohmann::json& openapi_document();

// The request body an operation of the document takes.
struct RequestBody {
  bool required = false;
  JsonSchema schema;  // its schema, with the document's components to resolve $refs in
};

// The body of `method` (GET, POST) on `path` (a template: /api/v1/help/{id}/answer), compiled
// once; null when the operation takes none or the document does not list it.
const RequestBody* request_body(std::string_view method, std::string_view path);

}  // namespace situate::server
