#pragma once
// The service's Prometheus metrics (prometheus-cpp's core, serialized by text(); no pull
// server of its own: GET /metrics serves text()). Thread-safe.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace situate::server {

class Metrics {
 public:
  Metrics();
  ~Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  // `route` is the route's template (/api/v1/orders/{id}), never the raw path, so the label
  // set stays bounded.
  // Methods other than HTTP's own are counted as "other".
  void observe_request(std::string_view route, std::string_view method, int status, double seconds);
  void on_cycle(bool ok, double seconds);
  void on_emotion(std::string_view emotion);
  void on_event(std::string_view type);
  void on_order(std::string_view status);
  void ws_connected();
  void ws_disconnected();
  void ws_dropped(std::string_view why);
  // One event written to one subscriber: seconds from its publication to the kernel taking it.
  void ws_delivered(double seconds);  // a message or a client dropped: queue_full, ...
  void connection_refused();          // over limits.connections: answered 503 and closed
  void set_store_queue(std::uint64_t queued, std::uint64_t dropped);

  // The Prometheus text exposition format.
  std::string text() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace situate::server
