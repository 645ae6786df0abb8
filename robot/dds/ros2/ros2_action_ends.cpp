// An action's endpoints (ros2_action_ends.hpp): the goal id's bytes, and the ids of a client or
// a service in USER_DATA.
#include "robot/dds/ros2/ros2_action_ends.hpp"

#include <array>
#include <atomic>
#include <cstring>
#include <iomanip>
#include <sstream>

namespace situate::dds::ros2 {

namespace {

// rmw_cyclonedds_cpp's id of a service or a client (get_unique_csid, csid_to_string): the
// participant's GUID prefix and a counter (big endian), in hex, "a1.2.f3...".
std::string service_id(const Participant& p) {
  static std::atomic<std::uint32_t> counter{0};
  dds_guid_t guid{};
  dds_get_guid(p.get(), &guid);
  std::array<std::uint8_t, 16> id{};
  std::memcpy(id.data(), guid.v, 12);
  const std::uint32_t x = ++counter;
  for (int i = 0; i < 4; ++i) id[12 + i] = static_cast<std::uint8_t>(x >> (24 - 8 * i));
  std::ostringstream os;
  os << std::hex << std::setw(2) << static_cast<int>(id[0]);
  for (std::size_t i = 1; i < id.size(); ++i) os << "." << static_cast<int>(id[i]);
  return os.str();
}

}  // namespace

Uuid uuid_of(std::uint64_t command_id, std::uint64_t salt) {
  Uuid u{};
  for (int i = 0; i < 8; ++i) {
    u.uuid[i] = static_cast<std::uint8_t>(command_id >> (8 * i));
    u.uuid[8 + i] = static_cast<std::uint8_t>(salt >> (8 * i));
  }
  return u;
}
std::uint64_t command_id_of(const Uuid& u) {
  std::uint64_t id = 0;
  for (int i = 0; i < 8; ++i) id |= static_cast<std::uint64_t>(u.uuid[i]) << (8 * i);
  return id;
}

Qos service_qos(End end, const Participant& p) {
  const char* key = end == End::kClient ? "clientid=" : "serviceid=";
  return default_qos().user_data(key + service_id(p) + ";");
}

}  // namespace situate::dds::ros2
