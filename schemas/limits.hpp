#pragma once
// Every bound the programs check, in one place: the configuration's reader and its schema
// (schemas/config.schema.json; tests/server/config_test.cpp holds the schema to this table and
// tries both ends of every range), the command lines of situate-server and situate-sim, and what
// the server passes to its simulator, so that no value one program accepts another refuses.
#include <array>
#include <string_view>

namespace situate::limits {

struct Range {
  long long min, max;
};

inline constexpr Range kPort{0, 65535};
inline constexpr Range kIoThreads{1, 64};
inline constexpr Range kRobots{1, 16};  // robots in one server's fleet
inline constexpr Range kBodyBytes{1, 1LL << 30};
inline constexpr Range kHeaderBytes{256, 1LL << 20};
inline constexpr Range kRequestTimeoutMs{1, 3600000};
inline constexpr Range kWsQueue{1, 1LL << 20};
inline constexpr Range kWsSendBufferBytes{0, 1LL << 26};
inline constexpr Range kBadTokensPerMinute{0, 1000000};
inline constexpr Range kConnections{1, 1LL << 20};
inline constexpr Range kStepDelayMs{0, 60000};
inline constexpr Range kCycleDeadlineMs{0, 3600000};
inline constexpr Range kHelpTimeoutS{0, 7LL * 24 * 3600};
inline constexpr Range kRetained{0, 1LL << 40};
// The DDS domain id of the robot link (Cyclone's own limit is 232; 231 and 232 are refused so
// that the server and its simulator child take the same ids).
inline constexpr Range kDdsDomain{0, 230};
// situate-sim --time-scale and situate-server --sim-time-scale: seconds per unit of travel time.
inline constexpr double kMaxTimeScale = 1e6;

// The configuration's numbers by their JSON pointer.
struct Limit {
  std::string_view pointer;
  Range range;
};
inline constexpr std::array<Limit, 15> kConfig{{
    {"/listen/port", kPort},
    {"/io_threads", kIoThreads},
    {"/limits/body_bytes", kBodyBytes},
    {"/limits/header_bytes", kHeaderBytes},
    {"/limits/request_timeout_ms", kRequestTimeoutMs},
    {"/limits/ws_queue", kWsQueue},
    {"/limits/ws_send_buffer_bytes", kWsSendBufferBytes},
    {"/limits/bad_tokens_per_minute", kBadTokensPerMinute},
    {"/limits/connections", kConnections},
    {"/step_delay_ms", kStepDelayMs},
    {"/cycle_deadline_ms", kCycleDeadlineMs},
    {"/help_timeout_s", kHelpTimeoutS},
    {"/retention/max_runs", kRetained},
    {"/retention/max_cycles", kRetained},
    {"/retention/max_events", kRetained},
}};

}  // namespace situate::limits
