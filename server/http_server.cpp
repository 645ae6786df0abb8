// The only translation unit that includes Boost.Beast (slow to compile; see docs/architecture.md).
#include "server/http_server.hpp"

#include <sys/resource.h>

#include <array>
#include <atomic>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <csignal>
#include <deque>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "server/api.hpp"
#include "server/metrics.hpp"
#include "server/stream_hub.hpp"

namespace situate::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

using BeastRequest = http::request<http::string_body>;
using BeastResponse = http::response<http::string_body>;

HttpRequest to_request(const BeastRequest& req) {
  HttpRequest r;
  r.method = std::string(req.method_string());
  r.target = std::string(req.target());
  for (const auto& f : req)
    r.headers.emplace_back(std::string(f.name_string()), std::string(f.value()));
  r.body = req.body();
  return r;
}

BeastResponse to_response(HttpResponse r, unsigned version, bool keep_alive, bool head) {
  BeastResponse res{static_cast<http::status>(r.status), version};
  res.set(http::field::server, "situate");
  res.set(http::field::content_type, r.content_type);
  for (auto& [k, v] : r.headers) res.set(k, v);
  res.keep_alive(keep_alive);
  const std::size_t size = r.body.size();
  if (!head) res.body() = std::move(r.body);
  res.prepare_payload();
  if (head) res.content_length(size);
  return res;
}

void log_error(const char* what, const beast::error_code& ec) {
  if (ec == net::error::operation_aborted || ec == websocket::error::closed ||
      ec == beast::error::timeout || ec == net::error::eof || ec == net::error::connection_reset ||
      ec == net::error::broken_pipe)
    return;
  std::cerr << "situate-server: " << what << ": " << ec.message() << "\n";
}

}  // namespace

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
  void wait_for_drain(std::shared_ptr<net::steady_timer> timer,
                      std::chrono::steady_clock::time_point deadline);
};

namespace {

using Impl = HttpServer::Impl;

// Counts a connection for the shutdown's drain.
struct Live {
  explicit Live(Impl& i) : impl(i) { ++impl.live; }
  ~Live() { --impl.live; }
  Live(const Live&) = delete;
  Live& operator=(const Live&) = delete;
  Impl& impl;
};

// ---- WebSocket ----------------------------------------------------------------------------

// The layer under each subscriber's WebSocket stream that turns a burst of events into few
// system calls. Every frame the WebSocket writes (the session's events, written synchronously
// on its strand, and Beast's own pongs and close) is copied here at once, in one piece; a flush
// posted to the strand takes everything copied by then to the socket in one write, and while
// it is on the wire later frames gather for the next. So the events a session takes in one
// turn leave in one system call instead of one each (per-event writes were most of the
// server's CPU in the 500-subscriber fan-out). Only the flush writes to the socket, so frames
// never interleave. The session keeps the backpressure: it hands over more only while little
// is waiting here (WsSession::do_write).
class BatchingStream {
 public:
  using executor_type = beast::tcp_stream::executor_type;

  explicit BatchingStream(beast::tcp_stream&& next)
      : next_(std::move(next)), coalesce_(next_.get_executor()), drained_(next_.get_executor()) {}

  executor_type get_executor() noexcept { return next_.get_executor(); }
  beast::tcp_stream& next_layer() noexcept { return next_; }

  // Keeps the owning session alive while a flush is on the wire.
  void set_owner(std::weak_ptr<void> owner) { owner_ = std::move(owner); }
  // Called after every flush (with its error, if any), on the stream's strand.
  void on_flushed(std::function<void(beast::error_code)> f) { on_flushed_ = std::move(f); }

  std::size_t waiting_bytes() const { return pending_.size() + sending_.size(); }
  std::uint64_t accepted_total() const { return accepted_; }  // bytes taken so far
  std::uint64_t flushed_total() const { return flushed_; }    // bytes the kernel took so far

  // Calls `handler()` once everything taken so far is on the socket (or failed to get there):
  // the close frame must reach the peer before the TCP stream is torn down.
  template <class Handler>
  void async_drain(Handler&& handler) {
    if (waiting_bytes() == 0 || error_)
      return net::post(next_.get_executor(), std::forward<Handler>(handler));
    flush();  // no need to wait for the coalescing moment
    drained_.expires_at(net::steady_timer::time_point::max());
    drained_.async_wait(
        [h = std::forward<Handler>(handler)](beast::error_code) mutable { std::move(h)(); });
  }

  // Reads go straight to the socket.
  template <class Buffers, class Handler>
  auto async_read_some(const Buffers& buffers, Handler&& handler) {
    return next_.async_read_some(buffers, std::forward<Handler>(handler));
  }
  template <class Buffers>
  std::size_t read_some(const Buffers& buffers, beast::error_code& ec) {
    return next_.socket().read_some(buffers, ec);
  }
  template <class Buffers>
  std::size_t read_some(const Buffers& buffers) {
    return next_.socket().read_some(buffers);
  }

  // Writes never block: the bytes are copied (or the flush's error is returned).
  template <class Buffers>
  std::size_t write_some(const Buffers& buffers, beast::error_code& ec) {
    ec = error_;
    return ec ? 0 : take(buffers);
  }
  template <class Buffers>
  std::size_t write_some(const Buffers& buffers) {
    if (error_) throw beast::system_error(error_);
    return take(buffers);
  }
  // Beast's composed operations (pong, close) pass their handlers here.
  template <class Buffers, class Handler>
  void async_write_some(const Buffers& buffers, Handler&& handler) {
    const std::size_t n = error_ ? 0 : take(buffers);
    net::post(next_.get_executor(),
              beast::bind_front_handler(std::forward<Handler>(handler), error_, n));
  }

 private:
  template <class Buffers>
  std::size_t take(const Buffers& buffers) {
    const std::size_t n = net::buffer_size(buffers);
    const std::size_t at = pending_.size();
    pending_.resize(at + n);
    net::buffer_copy(net::buffer(pending_.data() + at, n), buffers);
    accepted_ += n;
    if (!flushing_ && !flush_posted_) {
      // A moment later, with whatever else comes meanwhile: the events of one step of the
      // dialogue manager come within a millisecond or two of each other.
      if (auto keep = owner_.lock()) {
        flush_posted_ = true;
        coalesce_.expires_after(kCoalesce);
        coalesce_.async_wait([this, keep](beast::error_code) {
          flush_posted_ = false;
          flush();
        });
      }
    }
    return n;
  }

  void flush() {
    auto keep = owner_.lock();
    if (!keep || flushing_ || pending_.empty() || error_) return;
    flushing_ = true;
    sending_.swap(pending_);
    net::async_write(next_, net::buffer(sending_),
                     [this, keep](beast::error_code ec, std::size_t n) {
                       flushing_ = false;
                       flushed_ += n;
                       sending_.clear();
                       if (ec) {
                         error_ = ec;
                         pending_.clear();
                       }
                       flush();  // what gathered while this one was on the wire
                       if (waiting_bytes() == 0 || error_) drained_.cancel();
                       if (on_flushed_) on_flushed_(ec);
                     });
  }

  beast::tcp_stream next_;
  std::weak_ptr<void> owner_;
  std::function<void(beast::error_code)> on_flushed_;
  std::string pending_, sending_;
  std::uint64_t accepted_ = 0, flushed_ = 0;
  bool flushing_ = false, flush_posted_ = false;
  static constexpr std::chrono::milliseconds kCoalesce{2};
  net::steady_timer coalesce_;
  net::steady_timer drained_;  // async_drain waits on it; cancelled when nothing is waiting
  beast::error_code error_;
};

// Closing the WebSocket closes the TCP stream underneath (found by argument-dependent lookup;
// Beast's synchronous close would use the first, the server only closes asynchronously).
[[maybe_unused]] void teardown(beast::role_type role, BatchingStream& s, beast::error_code& ec) {
  using beast::websocket::teardown;
  teardown(role, s.next_layer(), ec);
}
template <class Handler>
void async_teardown(beast::role_type role, BatchingStream& s, Handler&& handler) {
  s.async_drain([role, &s, h = std::forward<Handler>(handler)]() mutable {
    using beast::websocket::async_teardown;
    async_teardown(role, s.next_layer(), std::move(h));
  });
}

class WsSession final : public StreamSubscriber, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(beast::tcp_stream&& stream, Impl& impl)
      : ws_(std::move(stream)), impl_(impl), live_(impl), timer_(ws_.get_executor()) {}

  ~WsSession() override {
    impl_.hub.leave(this);
    if (joined_ && impl_.api.metrics()) impl_.api.metrics()->ws_disconnected();
  }

  void run(BeastRequest req) {
    ws_.next_layer().set_owner(weak_from_this());
    ws_.next_layer().on_flushed([this](beast::error_code ec) { on_flushed(ec); });
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "situate"); }));
    ws_.read_message_max(64 * 1024);
    // The kernel's send buffer is part of what a slow subscriber holds: bound it too, so that
    // the event queue (ws_queue) notices a client that stopped reading.
    if (const std::size_t n = impl_.api.limits().ws_send_buffer_bytes; n > 0) {
      beast::error_code ignored;
      beast::get_lowest_layer(ws_).socket().set_option(
          net::socket_base::send_buffer_size(static_cast<int>(n)), ignored);
    }
    ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
  }

  // The time is taken here, as the hub hands the event over: the delivery histogram measures
  // from publication to the kernel taking the frame, queueing on this session included.
  // Events of a burst share one trip to the strand: the first posts, the rest join its inbox.
  void deliver(std::shared_ptr<const std::string> message) override {
    {
      std::lock_guard lk(inbox_mutex_);
      inbox_.push_back(Queued{std::move(message), std::chrono::steady_clock::now()});
      if (inbox_posted_) return;
      inbox_posted_ = true;
    }
    net::post(ws_.get_executor(), [self = shared_from_this()] { self->take_inbox(); });
  }

  void shutdown() override {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      self->close(
          websocket::close_reason(websocket::close_code::going_away, "server shutting down"));
    });
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return log_error("websocket accept", ec);
    if (impl_.stopping)
      return close(
          websocket::close_reason(websocket::close_code::going_away, "server shutting down"));
    joined_ = true;
    if (impl_.api.metrics()) impl_.api.metrics()->ws_connected();
    impl_.hub.join(shared_from_this());
    do_read();
  }

  // Clients send nothing we need, but reading keeps control frames (ping, close) flowing.
  void do_read() {
    ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      impl_.hub.leave(this);
      return log_error("websocket read", ec);
    }
    buffer_.consume(buffer_.size());
    do_read();
  }

  struct Queued {
    std::shared_ptr<const std::string> message;
    std::chrono::steady_clock::time_point published;
  };

  void take_inbox() {
    std::vector<Queued> batch;
    {
      std::lock_guard lk(inbox_mutex_);
      batch.swap(inbox_);
      inbox_posted_ = false;
    }
    for (auto& m : batch) on_deliver(std::move(m));
  }

  // A burst arrives here all at once (take_inbox) and moves to the batching layer one event per
  // trip through the strand, so a queue longer than ws_queue alone is no sign of a slow client:
  // the client is too slow when the socket is backed up too (batch_bytes() waiting there). Four
  // times ws_queue is the hard bound either way.
  void on_deliver(Queued m) {
    if (closing_) return;
    const std::size_t limit = impl_.api.limits().ws_queue;
    const bool backed_up = ws_.next_layer().waiting_bytes() >= batch_bytes();
    if (queue_.size() >= limit && (backed_up || queue_.size() >= 4 * limit)) {
      // Too slow to keep up: drop the client rather than grow memory.
      if (impl_.api.metrics()) impl_.api.metrics()->ws_dropped("queue_full");
      queue_.clear();  // what the batching layer holds was copied there
      return close(websocket::close_reason(websocket::close_code::policy_error,
                                           "too slow: event queue full"));
    }
    queue_.push_back(std::move(m));
    do_write();
  }

  // The next event goes to the batching layer while less than batch_bytes() wait there; past
  // that the events stay in queue_, where ws_queue bounds them, until the socket takes the
  // batch. The layer holds at most about what the kernel's send buffer does (64 KiB when that
  // is the kernel's own), so a slow subscriber holds ws_queue events and two buffers' worth.
  std::size_t batch_bytes() const {
    const std::size_t n = impl_.api.limits().ws_send_buffer_bytes;
    return std::max<std::size_t>(4096, n > 0 ? n : 64 * 1024);
  }
  void do_write() {
    BatchingStream& out = ws_.next_layer();
    ws_.text(true);
    while (!closing_ && !queue_.empty() && out.waiting_bytes() < batch_bytes()) {
      beast::error_code ec;
      ws_.write(net::buffer(*queue_.front().message), ec);  // copied into `out`, never blocks
      if (ec) {
        impl_.hub.leave(this);
        return log_error("websocket write", ec);
      }
      unflushed_.emplace_back(queue_.front().published, out.accepted_total());
      queue_.pop_front();
    }
  }

  // A batch reached the socket: its events are delivered (the histogram's end), and more may go.
  void on_flushed(beast::error_code ec) {
    if (ec) {
      impl_.hub.leave(this);
      return log_error("websocket write", ec);
    }
    const auto now = std::chrono::steady_clock::now();
    const std::uint64_t flushed = ws_.next_layer().flushed_total();
    while (!unflushed_.empty() && unflushed_.front().second <= flushed) {
      if (impl_.api.metrics())
        impl_.api.metrics()->ws_delivered(
            std::chrono::duration<double>(now - unflushed_.front().first).count());
      unflushed_.pop_front();
    }
    do_write();
  }

  void close(websocket::close_reason reason) {
    if (closing_) return;
    closing_ = true;
    impl_.hub.leave(this);
    // A close waits for a write in flight; a client that takes nothing gets cut off.
    timer_.expires_after(std::chrono::seconds(2));
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (!ec) {
        beast::error_code ignored;
        beast::get_lowest_layer(self->ws_).socket().close(ignored);
      }
    });
    ws_.async_close(reason,
                    [self = shared_from_this()](beast::error_code) { self->timer_.cancel(); });
  }

  websocket::stream<BatchingStream> ws_;
  Impl& impl_;
  Live live_;
  net::steady_timer timer_;
  beast::flat_buffer buffer_;
  std::deque<Queued> queue_;
  std::mutex inbox_mutex_;  // guards inbox_ and inbox_posted_ (deliver runs on any thread)
  std::vector<Queued> inbox_;
  bool inbox_posted_ = false;
  // Events handed to the batching layer and not yet on the socket: (published, the layer's
  // accepted_total once it took the event).
  std::deque<std::pair<std::chrono::steady_clock::time_point, std::uint64_t>> unflushed_;
  bool closing_ = false;
  bool joined_ = false;
};

// ---- HTTP ---------------------------------------------------------------------------------

class HttpSession final : public Impl::Closable, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Impl& impl)
      : stream_(std::move(socket)), impl_(impl), live_(impl) {}

  void run() {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
  }

  // Over limits.connections: a 503 at once, without reading the request, then closed (what
  // the client still sends is read and dropped for a moment, so the close does not reset the
  // connection before the client has the answer).
  void refuse() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      auto r = error_response(503, "unavailable",
                              "too many connections open (limits.connections = " +
                                  std::to_string(self->impl_.api.limits().connections) +
                                  "); try again later");
      r.headers.emplace_back("Retry-After", "1");
      self->drain_for_ = std::chrono::milliseconds(200);
      self->send(std::move(r), 11, false, false, true);
    });
  }

  void close_for_shutdown() override {
    net::post(stream_.get_executor(), [self = shared_from_this()] {
      // Waiting for a request: nothing is in flight, close now. Otherwise the response being
      // made or written is finished first and the connection closes after it.
      if (self->reading_) {
        beast::error_code ec;
        self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
        self->stream_.cancel();
      }
    });
  }

 private:
  std::chrono::milliseconds timeout() const {
    return std::chrono::milliseconds(impl_.api.limits().request_timeout_ms);
  }

  void do_read() {
    if (impl_.stopping) return do_close();
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(impl_.api.limits().header_bytes));
    parser_->body_limit(impl_.api.limits().body_bytes);
    stream_.expires_after(timeout());
    reading_ = true;
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    reading_ = false;
    if (ec == http::error::end_of_stream || ec == net::error::operation_aborted ||
        ec == beast::error::timeout)
      return do_close();
    if (ec == http::error::body_limit)
      return send(error_response(413, "payload_too_large",
                                 "request body exceeds the limit of " +
                                     std::to_string(impl_.api.limits().body_bytes) + " bytes"),
                  11, false, false, true);
    if (ec == http::error::header_limit)
      return send(error_response(431, "headers_too_large",
                                 "request headers exceed the limit of " +
                                     std::to_string(impl_.api.limits().header_bytes) + " bytes"),
                  11, false, false, true);
    if (ec && ec.category() == http::make_error_code(http::error::bad_target).category())
      return send(error_response(400, "bad_request", "malformed HTTP request: " + ec.message()), 11,
                  false, false, true);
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
    if (websocket::is_upgrade(req) && target_path(plain.target) == "/api/v1/stream") {
      std::optional<HttpResponse> denied;
      try {
        denied = impl_.api.authorize_stream(plain);
      } catch (
          const std::exception& e) {  // a bug: a JSON 500, never an exception out of the handler
        denied = error_response(500, "internal", std::string("internal error: ") + e.what());
      }
      if (denied) return send(std::move(*denied), req.version(), false, false, false);
      stream_.expires_never();  // the WebSocket has its own timeouts
      std::make_shared<WsSession>(std::move(stream_), impl_)->run(std::move(req));
      return;
    }
    const bool keep_alive = req.keep_alive() && !impl_.stopping;
    send(impl_.api.handle(plain), req.version(), keep_alive, req.method() == http::verb::head,
         false);
  }

  // `linger`: the request was refused before its body was read (413, 431, 400); the rest of
  // it is read and dropped after the response, so closing does not reset the connection
  // under a client still sending (it would lose the response).
  void send(HttpResponse r, unsigned version, bool keep_alive, bool head, bool linger) {
    response_ =
        std::make_shared<BeastResponse>(to_response(std::move(r), version, keep_alive, head));
    stream_.expires_after(timeout());
    http::async_write(
        stream_, *response_,
        beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), !keep_alive, linger));
  }

  void on_write(bool close, bool linger, beast::error_code ec, std::size_t) {
    if (ec) return log_error("write", ec);
    response_.reset();
    if (linger) {
      do_close();
      return drain();
    }
    if (close || impl_.stopping) return do_close();
    do_read();  // the next request, perhaps already in the buffer (pipelining)
  }

  void drain() {
    stream_.expires_after(drain_for_);
    stream_.async_read_some(net::buffer(scratch_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->drained_ += n;
                              if (!ec && self->drained_ < (std::size_t{16} << 20)) self->drain();
                            });
  }

  void do_close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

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

}  // namespace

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

void HttpServer::Impl::wait_for_drain(std::shared_ptr<net::steady_timer> timer,
                                      std::chrono::steady_clock::time_point deadline) {
  if (live == 0) return;  // every connection is gone: run() returns as the work runs out
  if (std::chrono::steady_clock::now() >= deadline) {
    std::cerr << "situate-server: " << live
              << " connection(s) still open after the grace period; cancelling\n";
    ioc.stop();
    return;
  }
  timer->expires_after(std::chrono::milliseconds(20));
  timer->async_wait([self = shared_from_this(), timer, deadline](beast::error_code) {
    self->wait_for_drain(timer, deadline);
  });
}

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
        std::cerr << "situate-server: warning: the open-file limit (" << lim.rlim_cur
                  << ") is below limits.connections + 256 (" << want
                  << "); connections past it fail to be accepted\n";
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
