#pragma once
// The help request waiting for an answer, as one robot's worker keeps it: written to the store
// the moment it is raised (an operator answers it by that id, so the stream's event carries it,
// as an order is written before its 202), and since when it waits, for its expiry. The worker's
// thread only.
#include <chrono>
#include <cstdint>
#include <optional>

#include "inference/task/event_fan_out.hpp"
#include "storage/store.hpp"

namespace situate::server {

class HelpLedger final : public EventObserver {
 public:
  explicit HelpLedger(Store& store) : store_(store) {}

  void on_help(const HelpEvent& e) override;

  // The store's id of the request last told, if it was written.
  std::optional<std::int64_t> stored() const { return stored_; }
  // The store's id of the request that waits (0: not written).
  std::int64_t waiting_id() const { return waiting_id_; }
  // When the request waiting now expires (none: no request waits, or `timeout_s` <= 0).
  std::optional<std::chrono::steady_clock::time_point> deadline(int timeout_s) const;
  // No request waits any more (it expired, or a new robot starts).
  void forget() { since_.reset(); }

 private:
  Store& store_;
  std::optional<std::int64_t> stored_;
  std::optional<std::chrono::steady_clock::time_point> since_;  // none: no request waits
  std::int64_t waiting_id_ = 0;
};

}  // namespace situate::server
