// The server's face: listen and run. The connections live in server/http/ (the listener, the
// HTTP session, the WebSocket session and its batching layer), after Beast's chat-multi
// example; those files and this one are the only ones that include Boost.Beast.
#include "server/http_server.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <boost/asio/signal_set.hpp>
#include <csignal>
#include <thread>
#include <vector>

#include "server/api.hpp"
#include "server/http/shared_state.hpp"

namespace situate::server {

HttpServer::HttpServer(const Api& api, StreamHub& hub, ServerOptions options)
    : impl_(std::make_shared<Impl>(api, hub, std::move(options))) {}

HttpServer::~HttpServer() = default;

Result<std::uint16_t> HttpServer::listen() {
  // Room for limits.connections sockets plus the database, DDS and the files served: the soft
  // open-file limit (often 1024) is raised toward the hard one when it is too small.
  if (rlimit lim{}; getrlimit(RLIMIT_NOFILE, &lim) == 0) {
    const rlim_t want = static_cast<rlim_t>(impl_->api.limits().connections) + 256;
    if (lim.rlim_cur != RLIM_INFINITY && lim.rlim_cur < want) {
      lim.rlim_cur = lim.rlim_max == RLIM_INFINITY ? want : std::min(want, lim.rlim_max);
      if (setrlimit(RLIMIT_NOFILE, &lim) != 0 || lim.rlim_cur < want)
        spdlog::warn(
            "the open-file limit ({}) is below limits.connections + 256 ({}); connections past "
            "it fail to be accepted",
            lim.rlim_cur, want);
    }
  }
  beast::error_code ec;
  const auto address = net::ip::make_address(impl_->options.address, ec);
  if (ec)
    return Error{"", "", "bad listen address '" + impl_->options.address + "': " + ec.message()};
  const tcp::endpoint endpoint{address, impl_->options.port};
  auto& a = impl_->acceptor;
  if (a.open(endpoint.protocol(), ec); ec)
    return Error{"", "", "cannot open a socket: " + ec.message()};
  if (a.set_option(net::socket_base::reuse_address(true), ec); ec)
    return Error{"", "", "cannot set SO_REUSEADDR: " + ec.message()};
  if (a.bind(endpoint, ec); ec)
    return Error{"", "",
                 "cannot bind " + impl_->options.address + ":" +
                     std::to_string(impl_->options.port) + ": " + ec.message()};
  if (a.listen(net::socket_base::max_listen_connections, ec); ec)
    return Error{"", "", "cannot listen: " + ec.message()};
  return a.local_endpoint().port();
}

void HttpServer::run() {
  net::signal_set signals(impl_->ioc, SIGINT, SIGTERM);
  signals.async_wait([impl = impl_](beast::error_code ec, int) {
    if (!ec) impl->begin_shutdown();
  });
  impl_->do_accept();
  std::vector<std::thread> threads;
  for (int i = 1; i < impl_->options.threads; ++i)
    threads.emplace_back([this] { impl_->ioc.run(); });
  impl_->ioc.run();
  for (auto& t : threads) t.join();
}

}  // namespace situate::server
