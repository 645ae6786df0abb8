// situate-bench-fanout: the WebSocket fan-out measured with a receiver that costs little.
//
// The same protocol as ws_fanout.mjs (SUBSCRIBERS clients on /api/v1/stream?token=, then
// ROUNDS of the paper's run: reset to the paper's world, the assistant's report, a kiosk order
// for soda, to delivered), but the 500 subscribers are Boost.Beast clients on one thread of
// one io_context, so the figure is mostly the server's: one node process spends ~12 us of its
// own CPU on each message it takes, which on these 2 cores is most of the latency it reports.
// Latency per delivery = receipt (system clock) - the event's time_ms (the server's system
// clock in whole milliseconds when it published, same machine: up to 1 ms high).
//
// usage: situate-bench-fanout PORT OPERATOR_TOKEN KIOSK_TOKEN [SUBSCRIBERS=500] [ROUNDS=5]
// (tests/load/run_load.sh fanout starts the server and calls it). Prints p50/p90/p99/max over
// every (subscriber, event), per event type, events per subscriber and closes by the server.
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

double wall_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(system_clock::now().time_since_epoch()).count();
}

// What every subscriber saw; touched only on the receiving thread until the end.
struct Tally {
  bool measuring = false;
  std::vector<double> latencies;
  std::map<std::string, std::vector<double>> by_type;
  std::vector<std::size_t> counts;
  std::map<std::string, int> closes;
};

// The last `"key":` of the message, as a number or a string (the top-level keys come sorted:
// payload, run_id, time_ms, type, so the last time_ms and type are the event's own).
std::string last_value(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto at = text.rfind(k);
  if (at == std::string::npos) return "";
  std::size_t b = at + k.size();
  if (b < text.size() && text[b] == '"') {
    const auto e = text.find('"', b + 1);
    return text.substr(b + 1, e == std::string::npos ? std::string::npos : e - b - 1);
  }
  std::size_t e = b;
  while (e < text.size() && (std::isdigit(static_cast<unsigned char>(text[e])) || text[e] == '.'))
    ++e;
  return text.substr(b, e - b);
}

// Subscriber 0 tells the driver when the order it waits for has ended.
struct Watch {
  std::mutex mutex;
  std::condition_variable cv;
  std::string order_id;  // "" : nothing awaited
  bool done = false;
};

class Subscriber : public std::enable_shared_from_this<Subscriber> {
 public:
  Subscriber(net::io_context& ioc, std::size_t index, Tally& tally, Watch& watch)
      : ws_(ioc), index_(index), tally_(tally), watch_(watch) {}

  void open(const tcp::endpoint& at, const std::string& target, std::function<void(bool)> opened) {
    opened_ = std::move(opened);
    beast::get_lowest_layer(ws_).async_connect(at, [self = shared_from_this(),
                                                    target](beast::error_code ec) {
      if (ec) return self->opened_(false);
      self->ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
      self->ws_.async_handshake("127.0.0.1", target, [self](beast::error_code hec) {
        self->opened_(!hec);
        if (!hec) self->read();
      });
    });
  }

  void close() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(beast::error_code ec) {
    const double t = wall_ms();
    if (ec) {
      if (ec != net::error::operation_aborted && ec != net::error::bad_descriptor) {
        const auto r = ws_.reason();
        ++tally_.closes[std::to_string(r.code) + " " + std::string(r.reason.c_str()) + " (" +
                        ec.message() + ")"];
      }
      return;
    }
    if (tally_.measuring) {
      const std::string text = beast::buffers_to_string(buffer_.data());
      const double sent = std::atof(last_value(text, "time_ms").c_str());
      const double latency = t - sent;
      tally_.latencies.push_back(latency);
      tally_.by_type[last_value(text, "type")].push_back(latency);
      ++tally_.counts[index_];
      if (index_ == 0) notice(text);
    }
    buffer_.consume(buffer_.size());
    read();
  }

  void notice(const std::string& text) {
    std::lock_guard lk(watch_.mutex);
    if (watch_.order_id.empty() || text.find("\"type\":\"order\"") == std::string::npos) return;
    if (text.find("\"order_id\":\"" + watch_.order_id + "\"") == std::string::npos) return;
    if (text.find("\"status\":\"delivered\"") == std::string::npos &&
        text.find("\"status\":\"failed\"") == std::string::npos)
      return;
    watch_.done = true;
    watch_.cv.notify_all();
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::size_t index_;
  Tally& tally_;
  Watch& watch_;
  std::function<void(bool)> opened_;
};

// One HTTP/1.1 request on its own connection; returns (status, body).
std::pair<int, std::string> request(const tcp::endpoint& at, const std::string& method,
                                    const std::string& target, const std::string& token,
                                    const std::string& body) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(at);
  http::request<http::string_body> req{http::string_to_verb(method), target, 11};
  req.set(http::field::host, "127.0.0.1");
  req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return {res.result_int(), res.body()};
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  return sorted[std::min(sorted.size() - 1,
                         static_cast<std::size_t>(q * static_cast<double>(sorted.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: situate-bench-fanout PORT OPERATOR_TOKEN KIOSK_TOKEN [SUBSCRIBERS=500] "
                 "[ROUNDS=5]\n";
    return 2;
  }
  const auto port = static_cast<unsigned short>(std::atoi(argv[1]));
  const std::string operator_token = argv[2], kiosk_token = argv[3];
  const std::size_t subscribers = argc > 4 ? static_cast<std::size_t>(std::atol(argv[4])) : 500;
  const int rounds = argc > 5 ? std::atoi(argv[5]) : 5;
  if (rlimit lim{}; getrlimit(RLIMIT_NOFILE, &lim) == 0 && lim.rlim_cur < subscribers + 64) {
    lim.rlim_cur = std::min<rlim_t>(lim.rlim_max, subscribers + 64);
    setrlimit(RLIMIT_NOFILE, &lim);
  }
  const tcp::endpoint at{net::ip::make_address("127.0.0.1"), port};

  Tally tally;
  tally.counts.assign(subscribers, 0);
  Watch watch;
  net::io_context ioc;
  auto guard = net::make_work_guard(ioc);
  std::vector<std::shared_ptr<Subscriber>> subs;
  std::atomic<std::size_t> open_ok{0}, open_done{0};
  const double t0 = wall_ms();
  for (std::size_t i = 0; i < subscribers; ++i) {
    subs.push_back(std::make_shared<Subscriber>(ioc, i, tally, watch));
    subs.back()->open(at, "/api/v1/stream?token=" + operator_token, [&](bool ok) {
      if (ok) ++open_ok;
      ++open_done;
    });
  }
  std::thread receiver([&] { ioc.run(); });
  while (open_done < subscribers) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::printf("%zu of %zu subscribers open in %.0f ms\n", open_ok.load(), subscribers,
              wall_ms() - t0);
  if (open_ok < subscribers) {
    guard.reset();
    ioc.stop();
    receiver.join();
    return 1;
  }

  net::post(ioc, [&] { tally.measuring = true; });
  const double run_start = wall_ms();
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  // A failure ends the run as a clean exit would: the receiving thread stopped and joined.
  auto give_up = [&](const std::string& why) {
    std::cerr << why << "\n";
    guard.reset();
    ioc.stop();
    receiver.join();
    return 1;
  };
  int delivered = 0;
  for (int r = 0; r < rounds; ++r) {
    if (request(at, "POST", "/api/v1/reset", operator_token, R"({"world":"paper"})").first != 202)
      return give_up("reset refused");
    // The reset is acted on by the robot's worker, the simulator started again on the world: until
    // it has, the robot still believes the last round's soda sold (409 out_of_stock). Order again
    // until it is taken, for at most 30 s.
    std::pair<int, std::string> placed;
    const double asked = wall_ms();
    for (;;) {
      request(
          at, "POST", "/api/v1/reports", operator_token,
          R"({"placed":[{"item":"soda","location":"shelf1"},{"item":"beer","location":"shelf1"},)"
          R"({"item":"soup","location":"shelf2"},{"item":"biscuits","location":"shelf3"}]})");
      {
        std::lock_guard lk(watch.mutex);
        watch.done = false;
        watch.order_id.clear();
      }
      placed = request(at, "POST", "/api/v1/orders", kiosk_token, R"({"item":"soda"})");
      if (placed.first != 409 || wall_ms() - asked > 30000) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    const auto& [status, body] = placed;
    if (status != 202) return give_up("order refused: " + std::to_string(status) + " " + body);
    const std::string id = last_value(body, "id");
    std::unique_lock lk(watch.mutex);
    watch.order_id = id;
    if (watch.cv.wait_for(lk, std::chrono::seconds(60), [&] { return watch.done; })) ++delivered;
    watch.order_id.clear();
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the last events reach every subscriber
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  const double seconds = (wall_ms() - run_start) / 1000;
  // Stop measuring on the receiving thread, then read the tally there too.
  std::promise<std::map<std::string, int>> stopped;
  net::post(ioc, [&] {
    tally.measuring = false;
    stopped.set_value(tally.closes);
  });
  const std::map<std::string, int> closes = stopped.get_future().get();
  auto cpu = [](const timeval& u, const timeval& s) {
    return static_cast<double>(u.tv_sec + s.tv_sec) +
           static_cast<double>(u.tv_usec + s.tv_usec) / 1e6;
  };

  std::sort(tally.latencies.begin(), tally.latencies.end());
  std::vector<std::size_t> per = tally.counts;
  std::sort(per.begin(), per.end());
  std::printf("rounds: %d, orders delivered: %d, %.1f s\n", rounds, delivered, seconds);
  std::printf("this client's CPU: %.2f s\n",
              cpu(after.ru_utime, after.ru_stime) - cpu(before.ru_utime, before.ru_stime));
  std::printf("events per subscriber: min %zu, max %zu\n", per.front(), per.back());
  std::printf("deliveries measured: %zu\n", tally.latencies.size());
  if (!tally.latencies.empty())
    std::printf("latency ms: p50 %.2f, p90 %.2f, p99 %.2f, max %.2f\n",
                quantile(tally.latencies, 0.5), quantile(tally.latencies, 0.9),
                quantile(tally.latencies, 0.99), tally.latencies.back());
  for (auto& [type, l] : tally.by_type) {
    std::sort(l.begin(), l.end());
    std::printf("  %s: %.1f per subscriber, p50 %.2f, p99 %.2f, max %.2f ms\n", type.c_str(),
                static_cast<double>(l.size()) / static_cast<double>(subscribers), quantile(l, 0.5),
                quantile(l, 0.99), l.back());
  }
  int closed = 0;
  for (const auto& [k, n] : closes) closed += n;
  std::printf("subscribers closed by the server: %d\n", closed);
  for (const auto& [k, n] : closes) std::printf("  %dx %s\n", n, k.c_str());
  net::post(ioc, [&] {
    for (auto& s : subs) s->close();
  });
  guard.reset();
  receiver.join();
  return delivered == rounds ? 0 : 1;
}
