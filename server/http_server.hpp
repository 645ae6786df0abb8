#pragma once
// The Boost.Beast HTTP and WebSocket server, after Beast's advanced server and chat-multi
// examples: one strand per connection, body and header limits, timeouts, keep-alive and
// pipelining (requests on a connection are answered in order), WebSocket sessions with one
// write in flight and a bounded queue, and a graceful shutdown on SIGINT/SIGTERM. Beast stays
// in http_server.cpp and server/http/; this header is plain.
#include <cstdint>
#include <memory>
#include <string>

#include "inference/result.hpp"

namespace situate::server {

class Api;
class StreamHub;

// Where and how the server listens; the limits each connection keeps are the request handler's
// (Api::limits(), from the configuration).
struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: any free port
  int threads = 2;
  int shutdown_grace_ms = 5000;  // in-flight requests get this long, then everything is cancelled
};

class HttpServer {
 public:
  // `api` and `hub` must outlive the server.
  HttpServer(const Api& api, StreamHub& hub, ServerOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and listens; the port it got (useful with port 0), or why it could not.
  Result<std::uint16_t> listen();
  // Serves on `threads` threads (the caller's among them) until SIGINT or SIGTERM, then stops
  // accepting, finishes the requests in flight, closes WebSockets with "going away", and
  // returns once every connection is gone or the grace period is over.
  void run();

  struct Impl;  // server/http/shared_state.hpp

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace situate::server
