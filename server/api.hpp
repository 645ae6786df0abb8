#pragma once
// The HTTP API (docs/contract.md) as a pure function from a request to a response: routing, roles,
// the Origin check, body limits, JSON parsing and JSON errors. No sockets and no Beast here:
// server/http/beast.cpp adapts Beast's messages to these and back, and the tests call it
// directly.
//
// Roles: kiosk tokens may place orders and read their own orders (by the token's name);
// operator tokens may do everything. A client address sending too many unknown tokens is
// refused with 429 for the rest of the minute (Limits::bad_tokens_per_minute). health, openapi.json
// and /metrics need no token. Missing or unknown token: 401; known token, wrong role: 403. Every
// error is {"error":{"code":..,"message":..}}, with "pointer" when the fault is at a place in the
// request body.
#include <optional>
#include <string>
#include <variant>

#include "server/auth.hpp"
#include "server/config.hpp"
#include "server/facade.hpp"
#include "server/http_message.hpp"
#include "server/route_table.hpp"

namespace situate::server {

class Metrics;

class Api {
 public:
  // `app`, `metrics` (may be null) must outlive the Api.
  Api(AppFacade& app, const ServerConfig& config, Metrics* metrics);

  // Handles one request; counts it in the metrics by route template and status.
  HttpResponse handle(const HttpRequest& req) const;

  // The WebSocket upgrade of /api/v1/stream: nothing when the client may subscribe, else the
  // response to send instead (401, 403 for a role or a foreign Origin). The token comes from
  // the Authorization header or ?token=.
  std::optional<HttpResponse> authorize_stream(const HttpRequest& req) const;

  const Limits& limits() const { return config_.limits; }
  Metrics* metrics() const { return metrics_; }

 private:
  // Matches the route table (server/operations.cpp), checks the caller, the path's id and the
  // body, and calls the operation's handler; `route_name` becomes the metrics' route label.
  HttpResponse route(const HttpRequest& req, std::string& route_name) const;
  // The caller of `route` (null when it is public), or the 401, 403 or 429 to answer instead;
  // the Origin is checked here for every operation that needs a token.
  std::variant<const TokenEntry*, HttpResponse> authorize(const HttpRequest& req,
                                                          const Route& route) const;
  bool origin_allowed(const HttpRequest& req) const;
  // A 403 when the Host header names a host this server does not answer to (allowed_hosts).
  std::optional<HttpResponse> foreign_host(const HttpRequest& req) const;
  HttpResponse static_file(const std::string& path) const;

  // A 401 for `req`, counted against its client address by the limiter.
  HttpResponse unknown_token(const HttpRequest& req, const std::string& message) const;

  AppFacade& app_;
  ServerConfig config_;
  Authenticator auth_;
  mutable BadTokenLimiter bad_tokens_;
  Metrics* metrics_;
};

// {"error":{"code":..,"message":..[,"pointer":..]}} with `status`.
HttpResponse error_response(int status, const std::string& code, const std::string& message,
                            const std::string& pointer = "");

}  // namespace situate::server
