#pragma once
// Domain files (schemas/domain.schema.json) to Domain: schema validation, conversion, then
// the checks a schema cannot express (terms parse, ids are unique, references resolve,
// variables are bound, immediately_after has no cycle). The first fault is returned with the
// file name and the JSON pointer of the offending value.
#include <nlohmann/json.hpp>
#include <string>

#include "inference/domain.hpp"
#include "inference/result.hpp"

namespace situate {

Result<Domain> load_domain_file(const std::string& path);

// `source` names where `j` came from (a file name), for the errors.
Result<Domain> parse_domain(const nlohmann::json& j, const std::string& source);

}  // namespace situate
