#pragma once
// What went over `lo`, as a packet capture sees it: a raw AF_PACKET socket bound to the
// loopback interface, read on a thread of its own from construction to stop(), keeping the
// payload of every IPv4 UDP datagram sent to a port in [first_port, last_port) (a DDS domain's
// ports). Each datagram on lo is seen twice (sent and received); only the received copy is
// kept. Needs CAP_NET_RAW (root): without it available() is false and error() says why.
#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace situate::dds::testing {

class LoopbackCapture {
 public:
  LoopbackCapture(std::uint16_t first_port, std::uint16_t last_port)
      : first_(first_port), last_(last_port) {
    fd_ = ::socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
    if (fd_ < 0) {
      error_ = std::string("socket(AF_PACKET): ") + std::strerror(errno);
      return;
    }
    sockaddr_ll at{};
    at.sll_family = AF_PACKET;
    at.sll_protocol = htons(ETH_P_IP);
    at.sll_ifindex = static_cast<int>(::if_nametoindex("lo"));
    // A receive buffer far larger than a test's traffic: a datagram dropped here would hide
    // what the test looks for.
    const int buffer = 16 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &buffer, sizeof buffer);
    const timeval poll{0, 100000};  // the reader checks for stop() every 100 ms
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &poll, sizeof poll);
    if (at.sll_ifindex == 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&at), sizeof at) != 0) {
      error_ = std::string("bind to lo: ") + std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
      return;
    }
    reader_ = std::thread([this] { read(); });
  }
  ~LoopbackCapture() { stop(); }
  LoopbackCapture(const LoopbackCapture&) = delete;
  LoopbackCapture& operator=(const LoopbackCapture&) = delete;

  bool available() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }

  // Ends the capture; returns the payloads captured, in arrival order.
  std::vector<std::string> stop() {
    stop_ = true;
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    const std::lock_guard<std::mutex> lock(mutex_);
    return payloads_;
  }

 private:
  void read() {
    std::vector<unsigned char> buf(1 << 16);
    while (!stop_) {
      sockaddr_ll from{};
      socklen_t len = sizeof from;
      const ssize_t n =
          ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0) continue;  // the poll's timeout (or EINTR)
      if (from.sll_pkttype == PACKET_OUTGOING) continue;
      keep(buf.data(), static_cast<std::size_t>(n));
    }
  }

  void keep(const unsigned char* p, std::size_t n) {
    if (n < sizeof(iphdr)) return;
    iphdr ip{};
    std::memcpy(&ip, p, sizeof ip);
    const std::size_t ip_len = static_cast<std::size_t>(ip.ihl) * 4;
    if (ip.version != 4 || ip.protocol != IPPROTO_UDP || n < ip_len + sizeof(udphdr)) return;
    udphdr udp{};
    std::memcpy(&udp, p + ip_len, sizeof udp);
    const std::uint16_t port = ntohs(udp.dest);
    if (port < first_ || port >= last_) return;
    const auto* payload = reinterpret_cast<const char*>(p + ip_len + sizeof udp);
    const std::lock_guard<std::mutex> lock(mutex_);
    payloads_.emplace_back(payload, n - ip_len - sizeof udp);
  }

  std::uint16_t first_, last_;
  int fd_ = -1;
  std::string error_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
  std::mutex mutex_;
  std::vector<std::string> payloads_;
};

}  // namespace situate::dds::testing
