#pragma once
// Domain -> domain file (schemas/domain.schema.json): the inverse of parse_domain, so that a
// generated store can be written once and run by every program unchanged.
// parse_domain(domain_to_json(d), ...) gives `d` back: every field is written, including the
// ones parse_domain would default (labels, budgets, the carry cost), and travel costs once per
// pair (they hold both ways).
#include <nlohmann/json.hpp>
#include <string>

#include "inference/domain.hpp"
#include "inference/result.hpp"

namespace situate {

nlohmann::json domain_to_json(const Domain& domain);

// Writes `j` to `path`, indented; an error names the file when it cannot be written.
Result<bool> write_json_file(const nlohmann::json& j, const std::string& path);

}  // namespace situate
