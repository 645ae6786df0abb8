#include "robot/dds/core/dds_log.hpp"

#include <dds/ddsrt/log.h>
#include <spdlog/spdlog.h>

#include <string_view>

namespace situate::dds {
namespace {

spdlog::level::level_enum level_of(std::uint32_t priority) {
  if ((priority & DDS_LC_FATAL) != 0) return spdlog::level::critical;
  if ((priority & DDS_LC_ERROR) != 0) return spdlog::level::err;
  if ((priority & DDS_LC_WARNING) != 0) return spdlog::level::warn;
  return spdlog::level::info;
}

// Called on Cyclone's threads; the default logger is thread-safe.
void write(void* /*userdata*/, const dds_log_data_t* data) {
  if (data == nullptr || data->message == nullptr) return;
  // The message without Cyclone's header (time, thread: hdrsize says how long it was).
  std::string_view text(data->message, data->size);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.remove_suffix(1);
  if (text.empty()) return;
  spdlog::log(level_of(data->priority), "DDS: {}", text);
}

}  // namespace

void route_cyclone_log() {
  dds_set_log_sink(&write, nullptr);
}

}  // namespace situate::dds
