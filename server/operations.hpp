#pragma once
// The HTTP API's operations (docs/contract.md): the rows of the route table, each with the
// handler that answers it once server/api.cpp has checked the caller, the path's id and the body.
#include <span>

#include "server/route_table.hpp"

namespace situate::server {

// Every operation, in the order paths are matched.
std::span<const Route> api_routes();

// The WebSocket of events: the one operation whose token may come in the query.
const Route& stream_route();

}  // namespace situate::server
