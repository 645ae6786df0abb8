#pragma once
// Checking JSON against a JSON Schema (draft-07, with valijson): the schemas compiled into the
// programs (schemas/*.schema.json) and any other, such as a request body's in the OpenAPI
// document. A fault comes back as an Error with the JSON pointer of the value at fault (for a
// missing property, of the object that lacks it) and a message in plain words.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "inference/result.hpp"

namespace situate {

namespace schemas {
// The texts of schemas/domain.schema.json, state.schema.json, config.schema.json (the server's
// configuration) and world.schema.json (the simulator's worlds), embedded by CMake so every
// program validates the same way wherever it runs.
extern const char* const domain_schema_json;
extern const char* const state_schema_json;
extern const char* const config_schema_json;
extern const char* const world_schema_json;
}  // namespace schemas

// A schema compiled once and checked against any number of documents, from any thread.
class JsonSchema {
 public:
  // Throws std::logic_error when valijson cannot load `schema`: a schema is part of the build,
  // so a broken one is a bug, not bad input.
  explicit JsonSchema(nlohmann::json schema);
  ~JsonSchema();
  JsonSchema(JsonSchema&&) noexcept;
  JsonSchema& operator=(JsonSchema&&) noexcept;

  // The most specific fault (the deepest JSON pointer) of `doc`, or nothing when it conforms.
  // `source` names the document in the error (a file, "request body").
  std::optional<Error> check(const nlohmann::json& doc, const std::string& source) const;

 private:
  struct Compiled;
  std::unique_ptr<Compiled> c_;
};

// Validates `doc` against one of the schemas:: texts (static storage: it is compiled once and
// cached under its address).
std::optional<Error> validate(const nlohmann::json& doc, const char* schema_text,
                              const std::string& source);

}  // namespace situate
