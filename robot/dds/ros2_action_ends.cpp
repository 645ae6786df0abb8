// An action's endpoints (ros2_action_ends.hpp): the goal id's bytes.
#include "robot/dds/ros2_action_ends.hpp"

namespace situate::dds::ros2 {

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

}  // namespace situate::dds::ros2
