#include "server/http/http_session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <string>
#include <utility>

#include "server/api.hpp"
#include "server/http/ws_session.hpp"

namespace situate::server::http_detail {

HttpSession::HttpSession(tcp::socket&& socket, Impl& impl)
    : stream_(std::move(socket)), impl_(impl), live_(impl) {}

void HttpSession::run() {
  net::dispatch(stream_.get_executor(),
                beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
}

void HttpSession::refuse() {
  net::dispatch(stream_.get_executor(), [self = shared_from_this()] {
    auto r = error_response(503, "unavailable",
                            "too many connections open (limits.connections = " +
                                std::to_string(self->impl_.api.limits().connections) +
                                "); try again later");
    r.headers.emplace_back("Retry-After", "1");
    self->drain_for_ = std::chrono::milliseconds(200);
    self->refuse_with(std::move(r));
  });
}

void HttpSession::close_for_shutdown() {
  net::post(stream_.get_executor(), [self = shared_from_this()] {
    if (self->reading_) {
      beast::error_code ec;
      self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
      self->stream_.cancel();
    }
  });
}

std::chrono::milliseconds HttpSession::timeout() const {
  return std::chrono::milliseconds(impl_.api.limits().request_timeout_ms);
}

void HttpSession::do_read() {
  if (impl_.stopping) return do_close();
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(impl_.api.limits().header_bytes));
  parser_->body_limit(impl_.api.limits().body_bytes);
  stream_.expires_after(timeout());
  reading_ = true;
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code ec, std::size_t /*bytes*/) {
  reading_ = false;
  if (ec == http::error::end_of_stream || ec == net::error::operation_aborted ||
      ec == beast::error::timeout)
    return do_close();
  if (ec == http::error::body_limit)
    return refuse_with(error_response(413, "payload_too_large",
                                      "request body exceeds the limit of " +
                                          std::to_string(impl_.api.limits().body_bytes) +
                                          " bytes"));
  if (ec == http::error::header_limit)
    return refuse_with(error_response(431, "headers_too_large",
                                      "request headers exceed the limit of " +
                                          std::to_string(impl_.api.limits().header_bytes) +
                                          " bytes"));
  if (ec && ec.category() == http::make_error_code(http::error::bad_target).category())
    return refuse_with(
        error_response(400, "bad_request", "malformed HTTP request: " + ec.message()));
  if (ec) {
    log_error("read", ec);
    return do_close();
  }
  BeastRequest req = parser_->release();
  HttpRequest plain = to_request(req);
  {
    beast::error_code addr_ec;
    const auto peer = stream_.socket().remote_endpoint(addr_ec);
    if (!addr_ec) plain.remote = peer.address().to_string();
  }
  if (beast::websocket::is_upgrade(req) && target_path(plain.target) == "/api/v1/stream") {
    std::optional<HttpResponse> denied;
    try {
      denied = impl_.api.authorize_stream(plain);
    } catch (const std::exception& e) {  // a bug: a JSON 500, never an exception out of here
      denied = error_response(500, "internal", std::string("internal error: ") + e.what());
    }
    if (denied)
      return send(std::move(*denied),
                  Reply{.framing = {.version = req.version()}, .after = AfterWrite::close});
    stream_.expires_never();  // the WebSocket has its own timeouts
    start_websocket(std::move(stream_), impl_, req);
    return;
  }
  const bool keep_alive = req.keep_alive() && !impl_.stopping;
  send(impl_.api.handle(plain),
       Reply{.framing = {.version = req.version(),
                         .keep_alive = keep_alive,
                         .head = req.method() == http::verb::head},
             .after = keep_alive ? AfterWrite::next_request : AfterWrite::close});
}

void HttpSession::refuse_with(HttpResponse r) {
  send(std::move(r), Reply{.framing = {}, .after = AfterWrite::linger_then_close});
}

void HttpSession::send(HttpResponse r, const Reply& reply) {
  response_ = std::make_shared<BeastResponse>(to_response(std::move(r), reply.framing));
  stream_.expires_after(timeout());
  http::async_write(
      stream_, *response_,
      beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), reply.after));
}

void HttpSession::on_write(AfterWrite after, beast::error_code ec, std::size_t /*bytes*/) {
  if (ec) return log_error("write", ec);
  response_.reset();
  switch (after) {
    case AfterWrite::linger_then_close:
      do_close();
      return drain();
    case AfterWrite::next_request:
      if (!impl_.stopping) return do_read();
      [[fallthrough]];
    case AfterWrite::close:
      return do_close();
  }
}

void HttpSession::drain() {
  stream_.expires_after(drain_for_);
  stream_.async_read_some(net::buffer(scratch_),
                          [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                            self->drained_ += n;
                            if (!ec && self->drained_ < (std::size_t{16} << 20)) self->drain();
                          });
}

void HttpSession::do_close() {
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
}

}  // namespace situate::server::http_detail
