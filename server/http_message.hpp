#pragma once
// HTTP requests and responses as plain values, so the request handler (api.hpp) is a pure
// function testable without sockets and without Boost.Beast (whose headers are slow to compile:
// only server/http_server.cpp and server/http/ include them).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace situate::server {

struct HttpRequest {
  std::string method;  // GET, POST, ...
  std::string target;  // path and query, as sent: /api/v1/orders/3?x=1
  std::vector<std::pair<std::string, std::string>>
      headers;  // names as sent; looked up case-insensitively
  std::string body;
  std::string remote;  // the client's address ("127.0.0.1"); "" when unknown (tests)

  // The first header named `name` (case-insensitive), or "" when absent.
  std::string_view header(std::string_view name) const;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>>
      headers;  // extra headers (Allow, WWW-Authenticate, ...)
};

// The path of a target without its query, and one query parameter (percent-decoded).
std::string_view target_path(std::string_view target);
std::string query_param(std::string_view target, std::string_view name);
std::string percent_decode(std::string_view s);

}  // namespace situate::server
