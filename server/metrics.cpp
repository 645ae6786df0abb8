#include "server/metrics.hpp"

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include <map>
#include <mutex>
#include <sstream>

namespace situate::server {

namespace p = prometheus;

namespace {
const p::Histogram::BucketBoundaries& delivery_buckets() {
  static const p::Histogram::BucketBoundaries b{0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01,
                                                0.025,  0.05,    0.1,    0.25,  0.5,    1.0};
  return b;
}
}  // namespace

struct Metrics::Impl {
  std::shared_ptr<p::Registry> registry = std::make_shared<p::Registry>();
  p::Family<p::Counter>& requests = p::BuildCounter()
                                        .Name("situate_http_requests_total")
                                        .Help("HTTP requests by route, method and status")
                                        .Register(*registry);
  p::Family<p::Histogram>& latency = p::BuildHistogram()
                                         .Name("situate_http_request_duration_seconds")
                                         .Help("Time to handle a request, by route")
                                         .Register(*registry);
  p::Family<p::Counter>& cycles = p::BuildCounter()
                                      .Name("situate_cycles_total")
                                      .Help("Daily-life inference cycles by outcome")
                                      .Register(*registry);
  p::Family<p::Histogram>& cycle_time =
      p::BuildHistogram()
          .Name("situate_cycle_duration_seconds")
          .Help("Time of one inference cycle (diagnosis, decision, planning)")
          .Register(*registry);
  p::Family<p::Counter>& emotions = p::BuildCounter()
                                        .Name("situate_emotions_total")
                                        .Help("Emotion changes by emotion")
                                        .Register(*registry);
  p::Family<p::Counter>& events = p::BuildCounter()
                                      .Name("situate_events_total")
                                      .Help("Events published by type")
                                      .Register(*registry);
  p::Family<p::Counter>& orders = p::BuildCounter()
                                      .Name("situate_order_updates_total")
                                      .Help("Order status changes by status")
                                      .Register(*registry);
  p::Family<p::Gauge>& ws = p::BuildGauge()
                                .Name("situate_websocket_clients")
                                .Help("WebSocket stream clients connected now")
                                .Register(*registry);
  p::Family<p::Counter>& ws_drops =
      p::BuildCounter()
          .Name("situate_websocket_drops_total")
          .Help("WebSocket clients dropped because they could not keep up, by reason")
          .Register(*registry);
  p::Family<p::Histogram>& ws_delivery =
      p::BuildHistogram()
          .Name("situate_websocket_delivery_seconds")
          .Help("From an event's publication to its frame written to one subscriber's socket")
          .Register(*registry);
  p::Family<p::Counter>& refused =
      p::BuildCounter()
          .Name("situate_connections_refused_total")
          .Help("Connections answered 503 because limits.connections were open")
          .Register(*registry);
  p::Counter& refused_total = refused.Add({});
  p::Histogram& ws_delivered = ws_delivery.Add({}, delivery_buckets());
  p::Family<p::Gauge>& store =
      p::BuildGauge()
          .Name("situate_store_queue")
          .Help("Storage writer queue: events waiting now, events dropped so far")
          .Register(*registry);
  p::Gauge& ws_clients = ws.Add({});
  p::Gauge& store_queued = store.Add({{"kind", "queued"}});
  p::Gauge& store_dropped = store.Add({{"kind", "dropped"}});

  // Histograms are looked up per route; Family::Add locks internally, but the bucket vector
  // is built once per route here.
  std::mutex mutex;
  std::map<std::string, p::Histogram*, std::less<>> route_latency;
};

namespace {
const p::Histogram::BucketBoundaries& request_buckets() {
  static const p::Histogram::BucketBoundaries b{0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005,
                                                0.01,   0.025,   0.05,   0.1,   0.25,   1.0};
  return b;
}
const p::Histogram::BucketBoundaries& cycle_buckets() {
  static const p::Histogram::BucketBoundaries b{0.0001, 0.001, 0.01, 0.05, 0.1, 0.5, 1, 5, 30};
  return b;
}
}  // namespace

Metrics::Metrics() : impl_(std::make_unique<Impl>()) {}
Metrics::~Metrics() = default;

namespace {

// Every label value comes from a fixed set, so that no client can make new series: a method
// other than HTTP's own is "other" (prometheus-cpp never frees a series once made).
std::string_view method_label(std::string_view method) {
  for (std::string_view m :
       {"GET", "HEAD", "POST", "PUT", "DELETE", "PATCH", "OPTIONS", "CONNECT", "TRACE"})
    if (method == m) return m;
  return "other";
}

std::string status_label(int status) {
  return status >= 100 && status <= 599 ? std::to_string(status) : "other";
}

}  // namespace

void Metrics::observe_request(std::string_view route, std::string_view method, int status,
                              double seconds) {
  impl_->requests
      .Add({{"route", std::string(route)},
            {"method", std::string(method_label(method))},
            {"status", status_label(status)}})
      .Increment();
  p::Histogram* h = nullptr;
  {
    std::lock_guard lk(impl_->mutex);
    auto it = impl_->route_latency.find(route);
    if (it == impl_->route_latency.end())
      it = impl_->route_latency
               .emplace(std::string(route),
                        &impl_->latency.Add({{"route", std::string(route)}}, request_buckets()))
               .first;
    h = it->second;
  }
  h->Observe(seconds);
}

void Metrics::on_cycle(bool ok, double seconds) {
  impl_->cycles.Add({{"outcome", ok ? "ok" : "no_hypothesis"}}).Increment();
  impl_->cycle_time.Add({}, cycle_buckets()).Observe(seconds);
}
void Metrics::on_emotion(std::string_view emotion) {
  impl_->emotions.Add({{"emotion", std::string(emotion)}}).Increment();
}
void Metrics::on_event(std::string_view type) {
  impl_->events.Add({{"type", std::string(type)}}).Increment();
}
void Metrics::on_order(std::string_view status) {
  impl_->orders.Add({{"status", std::string(status)}}).Increment();
}
void Metrics::ws_connected() {
  impl_->ws_clients.Increment();
}
void Metrics::ws_disconnected() {
  impl_->ws_clients.Decrement();
}
void Metrics::ws_dropped(std::string_view why) {
  impl_->ws_drops.Add({{"reason", std::string(why)}}).Increment();
}
void Metrics::ws_delivered(double seconds) {
  impl_->ws_delivered.Observe(seconds);
}
void Metrics::connection_refused() {
  impl_->refused_total.Increment();
}
void Metrics::set_store_queue(std::uint64_t queued, std::uint64_t dropped) {
  impl_->store_queued.Set(static_cast<double>(queued));
  impl_->store_dropped.Set(static_cast<double>(dropped));
}

std::string Metrics::text() const {
  std::ostringstream out;
  p::TextSerializer{}.Serialize(out, impl_->registry->Collect());
  return out.str();
}

}  // namespace situate::server
