#pragma once
// CRC-32 as zlib, PNG and the MCAP format compute it (IEEE 802.3, reflected polynomial
// 0xEDB88320, initial value and final xor 0xFFFFFFFF): crc32("123456789") == 0xCBF43926.
#include <cstdint>
#include <string_view>

namespace situate {

class Crc32 {
 public:
  // Adds `bytes` to the checksum; the result is the same however the input is split.
  void update(std::string_view bytes);
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

inline std::uint32_t crc32(std::string_view bytes) {
  Crc32 c;
  c.update(bytes);
  return c.value();
}

}  // namespace situate
