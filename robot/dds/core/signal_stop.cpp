// A DDS program's clean stop (signal_stop.hpp).
#include "robot/dds/core/signal_stop.hpp"

#include <csignal>

namespace situate::dds {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>& stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return g_stop;
}

}  // namespace situate::dds
