#pragma once
// What every connection of the server shares, after Beast's chat-multi example: the request
// handler, the event hub, the options, the I/O context and acceptor, whether the server is
// stopping, and the count of live connections that the shutdown waits to drain.
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <memory>
#include <mutex>
#include <vector>

#include "server/http/beast.hpp"
#include "server/http_server.hpp"

namespace situate::server {

class Api;
class StreamHub;

using namespace http_detail;  // NOLINT(google-build-using-namespace): the aliases of beast.hpp

struct HttpServer::Impl : std::enable_shared_from_this<HttpServer::Impl> {
  Impl(const Api& a, StreamHub& h, ServerOptions o)
      : api(a),
        hub(h),
        options(std::move(o)),
        ioc(std::max(1, options.threads)),
        acceptor(net::make_strand(ioc)) {}

  const Api& api;
  StreamHub& hub;
  ServerOptions options;
  net::io_context ioc;
  tcp::acceptor acceptor;
  std::atomic<bool> stopping{false};
  std::atomic<int> live{0};  // connections alive (HTTP and WebSocket)

  // HTTP sessions, to close the idle ones at shutdown.
  struct Closable {
    virtual ~Closable() = default;
    virtual void close_for_shutdown() = 0;
  };
  std::mutex sessions_mutex;
  std::vector<std::weak_ptr<Closable>> sessions;

  void track(const std::shared_ptr<Closable>& s) {
    std::lock_guard lk(sessions_mutex);
    if (sessions.size() > 64) std::erase_if(sessions, [](const auto& w) { return w.expired(); });
    sessions.push_back(s);
  }

  void do_accept();
  void begin_shutdown();
  void wait_for_drain(const std::shared_ptr<net::steady_timer>& timer,
                      std::chrono::steady_clock::time_point deadline);
};

namespace http_detail {

using Impl = HttpServer::Impl;

// Counts a connection for the shutdown's drain.
struct Live {
  explicit Live(Impl& i) : impl(i) { ++impl.live; }
  ~Live() { --impl.live; }
  Live(const Live&) = delete;
  Live& operator=(const Live&) = delete;
  Impl& impl;
};

}  // namespace http_detail
}  // namespace situate::server
