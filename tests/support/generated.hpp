#pragma once
// Generated supermarkets for tests: fails the calling test (by exception) on a bad spec.
#include <stdexcept>

#include "inference/generator.hpp"

namespace situate::testing {

inline GeneratedProblem generated(const Domain& templ, const GeneratorSpec& spec) {
  auto g = generate_supermarket(templ, spec);
  if (!g) throw std::runtime_error(g.error().str());
  return std::move(g).value();
}

}  // namespace situate::testing
