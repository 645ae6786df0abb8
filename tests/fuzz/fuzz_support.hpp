#pragma once
// What every fuzz target shares: the shipped domain (state and world files are read against
// it), and the rule that a parser's answer is either a value or an Error, never a crash.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "inference/domain.hpp"
#include "schemas/domain_io.hpp"

namespace situate::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The paper's supermarket domain, loaded once; the fuzz run cannot start without it.
inline const Domain& shipped_domain() {
  static const Domain domain = [] {
    auto d = load_domain_file(SITUATE_SOURCE_DIR "/inference/domains/supermarket/domain.json");
    if (!d) {
      std::fprintf(stderr, "fuzz: cannot load the shipped domain: %s\n", d.error().str().c_str());
      std::abort();
    }
    return std::move(d).value();
  }();
  return domain;
}

// An error must say what is wrong: an empty message is a bug in the parser.
inline void check_error(const Error& e) {
  if (e.message.empty()) {
    std::fprintf(stderr, "fuzz: error without a message (source '%s', pointer '%s')\n",
                 e.source.c_str(), e.pointer.c_str());
    std::abort();
  }
}

}  // namespace situate::fuzz
