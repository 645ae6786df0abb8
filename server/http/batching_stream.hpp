#pragma once
// The batching layer under each subscriber's WebSocket stream (server/http/ws_session.cpp).
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/websocket/teardown.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "server/http/beast.hpp"

namespace situate::server::http_detail {

// The layer under each subscriber's WebSocket stream that turns a burst of events into few
// system calls. Every frame the WebSocket writes (the session's events, written synchronously
// on its strand, and Beast's own pongs and close) is copied here at once, in one piece; a flush
// posted to the strand takes everything copied by then to the socket in one write, and while
// it is on the wire later frames gather for the next. So the events a session takes in one
// turn leave in one system call instead of one each (one write per event costs most of the
// server's CPU in a 500-subscriber fan-out: BENCHMARKS.md). Only the flush writes to the socket, so
// frames never interleave. The session keeps the backpressure: it hands over more only while little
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

}  // namespace situate::server::http_detail
