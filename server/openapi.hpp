#pragma once
// The OpenAPI 3 document of every endpoint (GET /api/v1/openapi.json).
#include <nlohmann/json.hpp>

namespace situate::server {

const nlohmann::json& openapi_document();

}  // namespace situate::server
