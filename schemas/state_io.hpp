#pragma once
// State files (schemas/state.schema.json) to WorldState and back. A state is read against a
// domain: every id it mentions must be one the domain knows.
#include <nlohmann/json.hpp>
#include <string>

#include "inference/domain.hpp"
#include "inference/result.hpp"
#include "inference/state.hpp"

namespace situate {

Result<WorldState> load_state_file(const std::string& path, const Domain& domain);

// `source` names where `j` came from (a file name, "request body"), for the errors.
Result<WorldState> parse_state(const nlohmann::json& j, const Domain& domain,
                               const std::string& source);

// The state as a state file; parse_state(state_to_json(s), domain, ...) gives `s` back.
nlohmann::json state_to_json(const WorldState& state);

}  // namespace situate
