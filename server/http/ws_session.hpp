#pragma once
// A subscriber of GET /api/v1/stream: the WebSocket session that takes the hub's events in
// order, with the batching layer under it (server/http/batching_stream.hpp), a bounded queue
// that drops a client too slow to keep up, and a close with "going away" at shutdown.
#include "server/http/shared_state.hpp"

namespace situate::server::http_detail {

// Takes over an upgraded connection whose request the server has authorised, and answers
// the WebSocket handshake on it.
void start_websocket(beast::tcp_stream&& stream, Impl& impl, const BeastRequest& request);

}  // namespace situate::server::http_detail
