#pragma once
// Where the tests find the shipped domains and the built programs.
#include <string>

#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"

namespace situate::testing {

inline std::string source_path(const std::string& rel) {
  return std::string(SITUATE_SOURCE_DIR) + "/" + rel;
}
inline std::string bin_path(const std::string& name) {
  return std::string(SITUATE_BIN_DIR) + "/" + name;
}

// Loads a shipped domain; fails the calling test (by exception) if it does not load.
inline Domain shipped_domain(const std::string& name) {
  auto d = load_domain_file(source_path("inference/domains/" + name + "/domain.json"));
  if (!d) throw std::runtime_error(d.error().str());
  return std::move(d).value();
}

inline WorldState shipped_state(const std::string& domain, const std::string& file,
                                const Domain& d) {
  auto s = load_state_file(source_path("inference/domains/" + domain + "/" + file), d);
  if (!s) throw std::runtime_error(s.error().str());
  return std::move(s).value();
}

}  // namespace situate::testing
