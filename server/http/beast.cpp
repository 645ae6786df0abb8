#include "server/http/beast.hpp"

#include <spdlog/spdlog.h>

#include <boost/beast/websocket/error.hpp>

namespace situate::server::http_detail {

HttpRequest to_request(const BeastRequest& req) {
  HttpRequest r;
  r.method = std::string(req.method_string());
  r.target = std::string(req.target());
  for (const auto& f : req)
    r.headers.emplace_back(std::string(f.name_string()), std::string(f.value()));
  r.body = req.body();
  return r;
}

BeastResponse to_response(HttpResponse r, const Framing& framing) {
  BeastResponse res{static_cast<http::status>(r.status), framing.version};
  res.set(http::field::server, "situate");
  res.set(http::field::content_type, r.content_type);
  for (auto& [k, v] : r.headers) res.set(k, v);
  res.keep_alive(framing.keep_alive);
  const std::size_t size = r.body.size();
  if (!framing.head) res.body() = std::move(r.body);
  res.prepare_payload();
  if (framing.head) res.content_length(size);
  return res;
}

void log_error(const char* what, const beast::error_code& ec) {
  if (ec == net::error::operation_aborted || ec == beast::websocket::error::closed ||
      ec == beast::error::timeout || ec == net::error::eof || ec == net::error::connection_reset ||
      ec == net::error::broken_pipe || ec == net::error::not_connected)
    return;
  spdlog::warn("{}: {}", what, ec.message());
}

}  // namespace situate::server::http_detail
