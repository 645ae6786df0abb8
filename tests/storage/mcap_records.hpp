#pragma once
// MCAP records read back by hand for the tests (https://mcap.dev/spec, "Serialization"): a
// sequence of <opcode><uint64 length><content>, little-endian integers, uint32-prefixed strings.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace situate::mcap::testing {

inline std::uint64_t le(std::string_view b, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b.at(at + i))) << (8 * i);
  return v;
}

struct Record {
  std::uint8_t op;
  std::size_t offset;        // of the opcode, from the start of `bytes`
  std::string_view content;  // without opcode and length
};

// Splits a sequence of <opcode><uint64 length><content> records.
inline std::vector<Record> records(std::string_view bytes, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  std::size_t at = from;
  while (at < to) {
    const auto op = static_cast<std::uint8_t>(bytes.at(at));
    const std::uint64_t len = le(bytes, at + 1, 8);
    EXPECT_LE(at + 9 + len, to) << "record at " << at << " runs past its section";
    out.push_back({op, at, bytes.substr(at + 9, len)});
    at += 9 + len;
  }
  return out;
}

inline std::vector<int> opcodes(const std::vector<Record>& rs) {
  std::vector<int> out;
  out.reserve(rs.size());
  for (const auto& r : rs) out.push_back(r.op);
  return out;
}

inline std::string string_at(std::string_view b, std::size_t& at) {
  const auto n = le(b, at, 4);
  std::string s(b.substr(at + 4, n));
  at += 4 + n;
  return s;
}

}  // namespace situate::mcap::testing
