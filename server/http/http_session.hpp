#pragma once
// One HTTP connection, after Beast's advanced server: requests read with the header and body
// limits and the request timeout, answered in order by the request handler (pipelining), a
// WebSocket upgrade of /api/v1/stream handed to its session, and a refusal (503) when the
// server holds limits.connections already.
#include <array>
#include <boost/beast/http/parser.hpp>
#include <chrono>
#include <memory>
#include <optional>

#include "server/http/shared_state.hpp"

namespace situate::server::http_detail {

// What becomes of the connection once a response is on the wire.
enum class AfterWrite {
  next_request,  // keep-alive: read the next request, perhaps already in the buffer
  close,         // close the sending side; the peer closes the rest
  // The request was refused before its body was read (413, 431, 400, 503): close the sending
  // side, then read and drop what the client still sends for a while, so that closing does
  // not reset the connection under a client still sending (it would lose the response).
  linger_then_close,
};

// How one response goes out.
struct Reply {
  Framing framing;
  AfterWrite after = AfterWrite::close;
};

class HttpSession final : public Impl::Closable, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Impl& impl);

  // Reads and answers requests until the connection closes.
  void run();
  // Over limits.connections: a 503 at once, without reading the request, then closed.
  void refuse();
  // Closes now when waiting for a request; otherwise after the response being made or written.
  void close_for_shutdown() override;

 private:
  std::chrono::milliseconds timeout() const;
  void do_read();
  void on_read(beast::error_code ec, std::size_t bytes);
  // A refusal before the request's body was read (see AfterWrite::linger_then_close).
  void refuse_with(HttpResponse r);
  void send(HttpResponse r, const Reply& reply);
  void on_write(AfterWrite after, beast::error_code ec, std::size_t bytes);
  void drain();
  void do_close();

  beast::tcp_stream stream_;
  Impl& impl_;
  Live live_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<BeastResponse> response_;
  std::array<char, 8192> scratch_{};
  std::size_t drained_ = 0;
  std::chrono::milliseconds drain_for_{2000};
  bool reading_ = false;
};

}  // namespace situate::server::http_detail
