#pragma once
// A DDS program's clean stop on SIGINT and SIGTERM (situate-sim, the tests' ROS 2 peer): the
// signal only sets a flag, which the program's loop polls (SimNode::run takes it), so that it
// ends by deleting its participant and its peers see it gone at once.
#include <atomic>

namespace situate::dds {

// Installs the handlers of SIGINT and SIGTERM; returns the flag they set (one for the process).
const std::atomic<bool>& stop_on_signals();

}  // namespace situate::dds
