#pragma once
// What the Beast side of the server shares: the namespace aliases, Beast's message types and
// their conversion to and from the plain ones the request handler takes (server/http_message.hpp),
// and the one log line for a connection's error. Only the files of server/http/ and
// server/http_server.cpp include it: Boost.Beast is slow to compile.
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "server/http_message.hpp"

namespace situate::server::http_detail {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

using BeastRequest = http::request<http::string_body>;
using BeastResponse = http::response<http::string_body>;

HttpRequest to_request(const BeastRequest& req);

// How a response goes out: the request's HTTP version, whether the connection stays open after
// it, and whether it answers a HEAD (the headers only, with the body's length).
struct Framing {
  unsigned version = 11;
  bool keep_alive = false;
  bool head = false;
};
BeastResponse to_response(HttpResponse r, const Framing& framing);

// One warning in the log, unless the error is the ordinary end of a connection (closed, reset,
// dropped, timed out, cancelled at shutdown).
void log_error(const char* what, const beast::error_code& ec);

}  // namespace situate::server::http_detail
