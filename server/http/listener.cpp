// The listener: accepts connections (refusing those past limits.connections), and the
// graceful shutdown that stops accepting, closes idle sessions and waits for the rest to drain.
#include <spdlog/spdlog.h>

#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>

#include "server/api.hpp"
#include "server/http/http_session.hpp"
#include "server/http/shared_state.hpp"
#include "server/metrics.hpp"
#include "server/stream_hub.hpp"

namespace situate::server {

void HttpServer::Impl::do_accept() {
  acceptor.async_accept(
      net::make_strand(ioc), [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
        if (self->stopping) return;
        if (ec) {
          // Out of file descriptors (EMFILE, ENFILE) or memory: accepting again at once would
          // spin on the same error; the connections that are open get a moment to close.
          log_error("accept", ec);
          auto timer = std::make_shared<net::steady_timer>(self->acceptor.get_executor(),
                                                           std::chrono::milliseconds(50));
          timer->async_wait([self, timer](beast::error_code) {
            if (!self->stopping) self->do_accept();
          });
          return;
        }
        {
          // Small responses and events go out at once, not after the peer's delayed ACK.
          beast::error_code ignored;
          socket.set_option(tcp::no_delay(true), ignored);
          // `live` counts this one too once the session exists: past the limit it is refused.
          const bool over =
              static_cast<std::size_t>(self->live.load()) >= self->api.limits().connections;
          auto s = std::make_shared<HttpSession>(std::move(socket), *self);
          if (over) {
            if (self->api.metrics()) self->api.metrics()->connection_refused();
            s->refuse();
          } else {
            self->track(s);
            s->run();
          }
        }
        self->do_accept();
      });
}

void HttpServer::Impl::begin_shutdown() {
  if (stopping.exchange(true)) return;
  net::post(acceptor.get_executor(), [self = shared_from_this()] {
    beast::error_code ec;
    self->acceptor.close(ec);
  });
  hub.shutdown_all();
  std::vector<std::weak_ptr<Closable>> copy;
  {
    std::lock_guard lk(sessions_mutex);
    copy = sessions;
  }
  for (const auto& w : copy)
    if (auto s = w.lock()) s->close_for_shutdown();
  auto timer = std::make_shared<net::steady_timer>(ioc);
  wait_for_drain(timer, std::chrono::steady_clock::now() +
                            std::chrono::milliseconds(options.shutdown_grace_ms));
}

void HttpServer::Impl::wait_for_drain(const std::shared_ptr<net::steady_timer>& timer,
                                      std::chrono::steady_clock::time_point deadline) {
  if (live == 0) return;  // every connection is gone: run() returns as the work runs out
  if (std::chrono::steady_clock::now() >= deadline) {
    spdlog::warn("{} connection(s) still open after the grace period; cancelling", live.load());
    ioc.stop();
    return;
  }
  timer->expires_after(std::chrono::milliseconds(20));
  timer->async_wait([self = shared_from_this(), timer, deadline](beast::error_code) {
    self->wait_for_drain(timer, deadline);
  });
}

}  // namespace situate::server
