#include "server/api.hpp"

#include <arpa/inet.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <variant>
#include <vector>

#include "schemas/json_io.hpp"
#include "server/metrics.hpp"
#include "server/openapi.hpp"
#include "server/operations.hpp"
#include "storage/row.hpp"  // parse_id: the ids in paths are the store's

namespace situate::server {

using nlohmann::json;

HttpResponse error_response(int status, const std::string& code, const std::string& message,
                            const std::string& pointer) {
  json e = {{"code", code}, {"message", message}};
  if (!pointer.empty()) e["pointer"] = pointer;
  HttpResponse r;
  r.status = status;
  // Messages quote what the client sent (a Host, an Origin, a path), which need not be UTF-8
  // (found by fuzz_http): dump_text never throws on it.
  r.body = dump_text(json{{"error", e}});
  return r;
}

namespace {

// By the file's extension (lower-cased); what Vite emits and what a page links to.
std::string content_type_for(const std::string& path) {
  const auto slash = path.rfind('/');
  const auto dot = path.rfind('.');
  std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash)
                        ? ""
                        : path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "html" || ext == "htm") return "text/html; charset=utf-8";
  if (ext == "js" || ext == "mjs") return "text/javascript; charset=utf-8";
  if (ext == "css") return "text/css; charset=utf-8";
  if (ext == "json" || ext == "map") return "application/json";
  if (ext == "webmanifest") return "application/manifest+json";
  if (ext == "svg") return "image/svg+xml";
  if (ext == "png") return "image/png";
  if (ext == "ico") return "image/x-icon";
  if (ext == "woff2") return "font/woff2";
  if (ext == "woff") return "font/woff";
  if (ext == "txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// The path of a static request as segments, percent-decoded, or nothing when it could name a
// file outside the web root or a hidden one: "..", ".", dot-files, backslashes, NUL and other
// control bytes, a malformed escape. Decoding comes first so %2e%2e is caught like "..".
std::optional<std::vector<std::string>> safe_segments(std::string_view path) {
  const auto hex = [](char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
  };
  std::vector<std::string> out;
  for (const auto raw : split_path(path)) {
    std::string seg;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '%') {
        seg.push_back(raw[i]);
        continue;
      }
      if (i + 2 >= raw.size()) return std::nullopt;  // a truncated escape
      const int hi = hex(raw[i + 1]), lo = hex(raw[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      seg.push_back(static_cast<char>(hi * 16 + lo));
      i += 2;
    }
    if (seg.empty() || seg.front() == '.') return std::nullopt;
    for (const char c : seg)
      if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        return std::nullopt;
    out.push_back(std::move(seg));
  }
  return out;
}

}  // namespace

Api::Api(AppFacade& app, const ServerConfig& config, Metrics* metrics)
    : app_(app),
      config_(config),
      auth_(config.tokens),
      bad_tokens_(config.limits.bad_tokens_per_minute, std::chrono::seconds(60)),
      metrics_(metrics) {}

HttpResponse Api::unknown_token(const HttpRequest& req, const std::string& message) const {
  bad_tokens_.bad_token(req.remote, std::chrono::steady_clock::now());
  auto r = error_response(401, "unauthorized", message);
  r.headers.emplace_back("WWW-Authenticate", "Bearer error=\"invalid_token\"");
  return r;
}

namespace {

// 429 while `req`'s client address is being slowed down for bad tokens.
std::optional<HttpResponse> too_many_bad_tokens(const BadTokenLimiter& limiter,
                                                const HttpRequest& req) {
  const auto wait = limiter.refused(req.remote, std::chrono::steady_clock::now());
  if (!wait) return std::nullopt;
  auto r = error_response(
      429, "too_many_requests",
      "too many unknown tokens from this address: try again in " + std::to_string(*wait) + " s");
  r.headers.emplace_back("Retry-After", std::to_string(*wait));
  return r;
}

}  // namespace

HttpResponse Api::handle(const HttpRequest& req) const {
  const auto t0 = std::chrono::steady_clock::now();
  std::string route_name = "unmatched";
  HttpResponse r;
  try {
    if (auto refused = foreign_host(req)) {
      route_name = "foreign_host";
      r = std::move(*refused);
    } else {
      r = route(req, route_name);
    }
  } catch (const std::exception& e) {
    // A bug or a failed allocation: the client gets a JSON 500, the connection lives on.
    r = error_response(500, "internal", std::string("internal error: ") + e.what());
  }
  // API answers are live data; a static file says how long it may be kept.
  const bool has_cache_control = std::any_of(
      r.headers.begin(), r.headers.end(), [](const auto& h) { return h.first == "Cache-Control"; });
  if (!has_cache_control) r.headers.emplace_back("Cache-Control", "no-store");
  const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
  if (metrics_) metrics_->observe_request(route_name, req.method, r.status, dt.count());
  // The access log, at debug level: the path without its query (a stream's token rides there).
  if (spdlog::should_log(spdlog::level::debug))
    spdlog::debug("access: {} {} {} {} {} bytes {:.2f} ms ({})",
                  req.remote.empty() ? "-" : req.remote, req.method.substr(0, 16),
                  target_path(req.target), r.status, r.body.size(), dt.count() * 1e3, route_name);
  return r;
}

namespace {

// The host of a Host header without its port: "[::1]:8080" -> "::1", "robot.local:80" ->
// "robot.local". Lower case (host names are case-insensitive).
std::string host_name(std::string_view host) {
  std::string_view name = host;
  if (!name.empty() && name.front() == '[') {
    const auto close = name.find(']');
    name = close == std::string_view::npos ? name.substr(1) : name.substr(1, close - 1);
  } else if (const auto colon = name.rfind(':'); colon != std::string_view::npos) {
    name = name.substr(0, colon);
  }
  std::string out(name);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// An IPv4 or IPv6 literal: a name no DNS answer can rebind.
bool ip_literal(const std::string& name) {
  unsigned char buf[16];
  return inet_pton(AF_INET, name.c_str(), buf) == 1 || inet_pton(AF_INET6, name.c_str(), buf) == 1;
}

}  // namespace

std::optional<HttpResponse> Api::foreign_host(const HttpRequest& req) const {
  const std::string_view host = req.header("Host");
  if (host.empty()) return std::nullopt;  // HTTP/1.0 without Host: nothing to check
  const std::string name = host_name(host);
  if (ip_literal(name) || name == "localhost" || name.ends_with(".localhost")) return std::nullopt;
  for (const auto& h : config_.allowed_hosts)
    if (h == "*" || host_name(h) == name) return std::nullopt;
  return error_response(403, "forbidden_host",
                        "host '" + name +
                            "' is not one this server answers to: add it to allowed_hosts in the "
                            "configuration (IP addresses and localhost are always allowed)");
}

bool Api::origin_allowed(const HttpRequest& req) const {
  const std::string_view origin = req.header("Origin");
  if (origin.empty()) return true;  // not a browser, or a same-origin GET
  // The Host was checked (foreign_host), so "the server's own origin" cannot be a rebound name.
  const std::string_view host = req.header("Host");
  if (!host.empty() &&
      (origin == "http://" + std::string(host) || origin == "https://" + std::string(host)))
    return true;
  for (const auto& o : config_.allowed_origins)
    if (o == origin || o == "*") return true;
  return false;
}

HttpResponse Api::static_file(const std::string& path) const {
  auto segs = safe_segments(path);
  if (!segs) return error_response(404, "not_found", "no such file");
  if (config_.web_root.empty()) return error_response(404, "not_found", "no route for " + path);
  // The two pages: / is the operator dashboard, /kiosk the customer kiosk.
  if (segs->size() == 1 && (*segs)[0] == "kiosk")
    (*segs)[0] = "kiosk.html";
  else if (segs->empty() || path.back() == '/')
    segs->push_back("index.html");

  namespace fs = std::filesystem;
  const fs::path root(config_.web_root);
  fs::path file = root;
  for (const auto& s : *segs) file /= s;
  std::error_code ec;
  if (segs->size() == 1 && (*segs)[0] == "kiosk.html" && !fs::is_regular_file(file, ec))
    file = root / "kiosk" / "index.html";  // a build that puts the kiosk in its own folder
  if (!fs::is_regular_file(file, ec)) {
    if (!fs::is_directory(root, ec))
      return error_response(
          404, "not_found",
          "the web pages are not built (no " + config_.web_root + "): run make web");
    return error_response(404, "not_found", "no such file: " + path);
  }
  // A symbolic link inside the root must not lead out of it.
  std::error_code ec_root, ec_file;
  const fs::path real_root = fs::canonical(root, ec_root), real_file = fs::canonical(file, ec_file);
  const auto inside =
      std::mismatch(real_root.begin(), real_root.end(), real_file.begin(), real_file.end()).first;
  if (ec_root || ec_file || inside != real_root.end())
    return error_response(404, "not_found", "no such file: " + path);

  std::ifstream in(file, std::ios::binary);
  const auto size = fs::file_size(file, ec);
  if (!in || ec) return error_response(404, "not_found", "no such file: " + path);
  HttpResponse r;
  r.body.resize(size);
  in.read(r.body.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size))
    return error_response(404, "not_found", "no such file: " + path);
  r.content_type = content_type_for(file.filename().string());
  // Vite names what it emits under assets/ by content hash: such a file never changes. The
  // pages that name them must be revalidated, so a new build is picked up at once.
  const bool hashed = segs->size() >= 2 && (*segs)[0] == "assets";
  r.headers.emplace_back("Cache-Control",
                         hashed ? "public, max-age=31536000, immutable" : "no-cache");
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  return r;
}

std::variant<const TokenEntry*, HttpResponse> Api::authorize(const HttpRequest& req,
                                                             const Route& route) const {
  if (route.access == Access::kPublic) return static_cast<const TokenEntry*>(nullptr);
  const std::string_view authz = req.header("Authorization");
  std::string token(bearer_token(authz));
  if (token.empty() && route.token_in_query) token = query_param(req.target, "token");
  if (token.empty()) {
    const std::string how = route.token_in_query ? "Authorization: Bearer <token> or ?token="
                                                 : "Authorization: Bearer <token>";
    auto r = error_response(401, "unauthorized",
                            authz.empty() ? "missing token: send " + how
                                          : "malformed Authorization header: expected " + how);
    r.headers.emplace_back("WWW-Authenticate", "Bearer");
    return r;
  }
  if (auto slowed = too_many_bad_tokens(bad_tokens_, req)) return *slowed;
  const TokenEntry* caller = auth_.find(token);
  if (!caller) return unknown_token(req, "unknown token");
  if (route.access == Access::kOperator && caller->role != Role::kOperator)
    return error_response(
        403, "forbidden",
        "this needs the operator role; the token is a " + to_string(caller->role) + "'s");
  if (!origin_allowed(req))
    return error_response(403, "forbidden_origin",
                          "origin '" + std::string(req.header("Origin")) + "' is not allowed");
  return caller;
}

std::optional<HttpResponse> Api::authorize_stream(const HttpRequest& req) const {
  if (auto refused = foreign_host(req)) return refused;
  auto who = authorize(req, stream_route());
  if (auto* denied = std::get_if<HttpResponse>(&who)) return std::move(*denied);
  return std::nullopt;
}

namespace {

// The body of `req` as `route`'s operation takes it: parsed (a key given twice is refused) and
// checked against the OpenAPI document's schema; {} when the operation takes none.
std::variant<json, HttpResponse> checked_body(const HttpRequest& req, const Route& route) {
  const RequestBody* spec = request_body(route.method, route.path);
  if (spec == nullptr) return json::object();
  if (req.body.empty()) {
    if (!spec->required) return json::object();
    return error_response(400, "bad_request",
                          "request body: empty; " + std::string(route.method) + " " +
                              std::string(route.path) + " takes a JSON object");
  }
  auto j = parse_json_text(req.body, "request body");
  if (!j) return error_response(400, "invalid_json", j.error().str(), j.error().pointer);
  if (auto fault = spec->schema.check(*j, "request body"))
    return error_response(400, "bad_request", fault->str(), fault->pointer);
  return std::move(j).value();
}

}  // namespace

HttpResponse Api::route(const HttpRequest& req, std::string& route_name) const {
  const std::string path(target_path(req.target));
  const RouteMatch match = match_route(api_routes(), req.method, path);
  if (match.path.empty()) {
    const auto seg = split_path(path);
    const bool api = seg.size() >= 2 && seg[0] == "api" && seg[1] == "v1";
    if (!api && (req.method == "GET" || req.method == "HEAD")) {
      route_name = "static";
      return static_file(path);
    }
    return error_response(404, "not_found", "no route for " + path);
  }
  route_name = std::string(match.path);
  if (match.route == nullptr) {
    auto r = error_response(405, "method_not_allowed",
                            "method " + req.method + " is not allowed on " + route_name +
                                " (allowed: " + match.allow + ")");
    r.headers.emplace_back("Allow", match.allow);
    return r;
  }
  const Route& route = *match.route;

  auto who = authorize(req, route);
  if (auto* denied = std::get_if<HttpResponse>(&who)) return std::move(*denied);
  if (route.access == Access::kPublic && !origin_allowed(req))
    return error_response(403, "forbidden_origin",
                          "origin '" + std::string(req.header("Origin")) + "' is not allowed");
  if (req.body.size() > config_.limits.body_bytes)
    return error_response(413, "payload_too_large",
                          "request body of " + std::to_string(req.body.size()) +
                              " bytes exceeds the limit of " +
                              std::to_string(config_.limits.body_bytes));
  std::int64_t id = 0;
  if (!match.param.empty()) {
    const auto parsed = parse_id(match.param);
    if (!parsed)
      return error_response(
          404, "not_found",
          "no such id '" + std::string(match.param) + "' (ids are positive integers)");
    id = *parsed;
  }
  auto body = checked_body(req, route);
  if (auto* fault = std::get_if<HttpResponse>(&body)) return std::move(*fault);
  return route.handle(
      Call{req, std::get<const TokenEntry*>(who), id, std::get<json>(body), app_, metrics_});
}

}  // namespace situate::server
