#include "server/http/ws_session.hpp"

#include <boost/asio/post.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <mutex>
#include <utility>
#include <vector>

#include "server/api.hpp"
#include "server/http/batching_stream.hpp"
#include "server/metrics.hpp"
#include "server/stream_hub.hpp"

namespace situate::server::http_detail {

namespace websocket = beast::websocket;

namespace {

class WsSession final : public StreamSubscriber, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(beast::tcp_stream&& stream, Impl& impl)
      : ws_(std::move(stream)), impl_(impl), live_(impl), timer_(ws_.get_executor()) {}

  ~WsSession() override {
    impl_.hub.leave(this);
    if (joined_ && impl_.api.metrics()) impl_.api.metrics()->ws_disconnected();
  }

  void run(const BeastRequest& req) {
    ws_.next_layer().set_owner(weak_from_this());
    ws_.next_layer().on_flushed([this](beast::error_code ec) { on_flushed(ec); });
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "situate"); }));
    ws_.read_message_max(std::size_t{64} * 1024);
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
    return std::max<std::size_t>(4096, n > 0 ? n : std::size_t{64} * 1024);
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

  void close(const websocket::close_reason& reason) {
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

}  // namespace

void start_websocket(beast::tcp_stream&& stream, Impl& impl, const BeastRequest& request) {
  std::make_shared<WsSession>(std::move(stream), impl)->run(request);
}

}  // namespace situate::server::http_detail
