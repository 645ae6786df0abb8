#pragma once
// The shape of the HTTP API's one route table (its rows are in server/api.cpp, beside their
// handlers): each operation's method, path template, who may call it and what answers it. The
// table drives matching, the Allow header of a 405 and the metrics' route label; the OpenAPI
// document (server/openapi.json) lists exactly its operations, with their roles, and gives the
// schema each request body is checked against (tests/server/route_table_test.cpp holds the two
// together).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "server/auth.hpp"
#include "server/http_message.hpp"

namespace situate::server {

class AppFacade;
class Metrics;

// Who may call an operation: anyone, any known token (a kiosk's or an operator's), operators.
enum class Access { kPublic, kAnyRole, kOperator };

// The roles of an access as the OpenAPI document's x-roles names them: [], [kiosk, operator],
// [operator].
std::span<const std::string_view> roles_of(Access access);

// One request as a handler sees it, every check passed: the caller is known and allowed, the
// {id} of the path is a valid id, the body conforms to the operation's schema.
struct Call {
  const HttpRequest& req;
  const TokenEntry* caller;    // null on a public operation
  std::int64_t id;             // the path's {id}; 0 when it has none
  const nlohmann::json& body;  // the request body, checked; {} when the operation takes none
  AppFacade& app;
  Metrics* metrics;  // may be null
};

using Handler = HttpResponse (*)(const Call&);

struct Route {
  std::string_view method;  // GET, POST
  std::string_view path;    // /api/v1/orders/{id}: a {name} segment stands for one segment
  Access access;
  Handler handle;
  // The token may also come as ?token= (browsers cannot set headers on a WebSocket).
  bool token_in_query = false;
};

// What a request's method and path found in a table.
struct RouteMatch {
  const Route* route = nullptr;  // the operation, or null: no path matched, or not this method
  std::string_view path;         // the template that matched the path; empty when none did
  std::string allow;             // that path's methods, as an Allow header lists them
  std::string_view param;        // the text of the path's {..} segment, if it has one
};

// Matches `path` (segments split at '/', empty ones ignored) against every row of `table`.
RouteMatch match_route(std::span<const Route> table, std::string_view method,
                       std::string_view path);

// The path's segments, empty ones skipped: "/api//v1/" -> [api, v1].
std::vector<std::string_view> split_path(std::string_view path);

}  // namespace situate::server
