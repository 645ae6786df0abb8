#pragma once
// Task-structure files (schemas/task.schema.json) to TaskStructure: schema validation, terms
// parsed, then check_task_structure (inference/task/task.hpp) for what a schema cannot say:
// unknown situations, arcs to nowhere, unreachable final situations, unbound variables.
// The first fault comes back with the file name and its JSON pointer.
#include <nlohmann/json.hpp>
#include <string>

#include "inference/result.hpp"
#include "inference/task/task.hpp"

namespace situate {

namespace schemas {
extern const char* const task_schema_json;
}  // namespace schemas

Result<TaskStructure> load_task_file(const std::string& path);
Result<TaskStructure> parse_task_structure(const nlohmann::json& j, const std::string& source);

}  // namespace situate
