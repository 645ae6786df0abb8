#include "server/api.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>
#include <variant>
#include <vector>

#include <arpa/inet.h>

#include "schemas/json_io.hpp"
#include "server/metrics.hpp"
#include "server/openapi.hpp"
#include "storage/store.hpp"  // parse_id: the ids in paths are the store's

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

// A kiosk owns the orders placed with its token (by the token's name).
bool owns(const TokenEntry& caller, const json& order) {
  return !caller.name.empty() && order.value("client", "") == caller.name && order.value("client_role", "") == to_string(caller.role);
}

HttpResponse json_response(const json& j, int status = 200) {
  HttpResponse r;
  r.status = status;
  r.body = dump_text(j);
  return r;
}

HttpResponse from_outcome(const Outcome& o) {
  if (o.failure) return error_response(o.failure->status, o.failure->code, o.failure->message, o.failure->pointer);
  return json_response(o.value, o.status);
}

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> out;
  while (!path.empty()) {
    if (path.front() == '/') {
      path.remove_prefix(1);
      continue;
    }
    const auto slash = path.find('/');
    out.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path = path.substr(slash);
  }
  return out;
}

std::optional<long long> parse_int_param(const std::string& s) {
  long long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

bool is_identifier(std::string_view s) {
  if (s.empty() || s.size() > 64 || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  return true;
}

// What a route needs.
enum class Access { kPublic, kAnyRole, kOperator };

// Parses a JSON object body with only `keys` allowed.
std::variant<json, HttpResponse> parse_object(const HttpRequest& req, const std::set<std::string>& keys,
                                              bool allow_empty = false) {
  if (req.body.empty()) {
    if (allow_empty) return json::object();
    return error_response(400, "bad_request", "request body: empty; expected a JSON object");
  }
  auto j = parse_json_text(req.body, "request body");
  if (!j) return error_response(400, "invalid_json", j.error().str(), j.error().pointer);
  if (!j->is_object()) return error_response(400, "bad_request", "request body: expected a JSON object", "");
  for (const auto& [k, v] : j->items())
    if (!keys.count(k)) return error_response(400, "bad_request", "request body: unknown key '" + k + "'", pointer_join("", k));
  return std::move(j).value();
}

std::optional<HttpResponse> require_string(const json& j, const char* key, std::string& out) {
  const std::string p = std::string("/") + key;
  if (!j.contains(key)) return error_response(400, "bad_request", std::string("request body: '") + key + "' is required", p);
  if (!j[key].is_string()) return error_response(400, "bad_request", std::string("request body: '") + key + "' must be a string", p);
  out = j[key].get<std::string>();
  return std::nullopt;
}

// By the file's extension (lower-cased); what Vite emits and what a page links to.
std::string content_type_for(const std::string& path) {
  const auto slash = path.rfind('/');
  const auto dot = path.rfind('.');
  std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? "" : path.substr(dot + 1);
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
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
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
      if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return std::nullopt;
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
std::optional<HttpResponse> too_many_bad_tokens(const BadTokenLimiter& limiter, const HttpRequest& req) {
  const auto wait = limiter.refused(req.remote, std::chrono::steady_clock::now());
  if (!wait) return std::nullopt;
  auto r = error_response(429, "too_many_requests",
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
  const bool has_cache_control = std::any_of(r.headers.begin(), r.headers.end(),
                                             [](const auto& h) { return h.first == "Cache-Control"; });
  if (!has_cache_control) r.headers.emplace_back("Cache-Control", "no-store");
  if (metrics_) {
    const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
    metrics_->observe_request(route_name, req.method, r.status, dt.count());
  }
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
                        "host '" + name + "' is not one this server answers to: add it to allowed_hosts in the "
                        "configuration (IP addresses and localhost are always allowed)");
}

bool Api::origin_allowed(const HttpRequest& req) const {
  const std::string_view origin = req.header("Origin");
  if (origin.empty()) return true;  // not a browser, or a same-origin GET
  // The Host was checked (foreign_host), so "the server's own origin" cannot be a rebound name.
  const std::string_view host = req.header("Host");
  if (!host.empty() && (origin == "http://" + std::string(host) || origin == "https://" + std::string(host)))
    return true;
  for (const auto& o : config_.allowed_origins)
    if (o == origin || o == "*") return true;
  return false;
}

std::optional<HttpResponse> Api::authorize_stream(const HttpRequest& req) const {
  if (auto refused = foreign_host(req)) return refused;
  std::string token(bearer_token(req.header("Authorization")));
  if (token.empty()) token = query_param(req.target, "token");
  if (token.empty()) {
    auto r = error_response(401, "unauthorized", "the stream needs a token: Authorization: Bearer <token> or ?token=");
    r.headers.emplace_back("WWW-Authenticate", "Bearer");
    return r;
  }
  if (auto slowed = too_many_bad_tokens(bad_tokens_, req)) return slowed;
  const TokenEntry* e = auth_.find(token);
  if (!e) return unknown_token(req, "unknown token");
  if (e->role != Role::kOperator) return error_response(403, "forbidden", "the stream is for operators");
  if (!origin_allowed(req))
    return error_response(403, "forbidden_origin", "origin '" + std::string(req.header("Origin")) + "' is not allowed");
  return std::nullopt;
}

HttpResponse Api::static_file(const std::string& path) const {
  auto segs = safe_segments(path);
  if (!segs) return error_response(404, "not_found", "no such file");
  if (config_.web_root.empty()) return error_response(404, "not_found", "no route for " + path);
  // The two pages: / is the operator dashboard, /kiosk the customer kiosk.
  if (segs->empty()) segs->push_back("index.html");
  else if (segs->size() == 1 && (*segs)[0] == "kiosk") (*segs)[0] = "kiosk.html";
  else if (path.back() == '/') segs->push_back("index.html");

  namespace fs = std::filesystem;
  const fs::path root(config_.web_root);
  fs::path file = root;
  for (const auto& s : *segs) file /= s;
  std::error_code ec;
  if (segs->size() == 1 && (*segs)[0] == "kiosk.html" && !fs::is_regular_file(file, ec))
    file = root / "kiosk" / "index.html";  // a build that puts the kiosk in its own folder
  if (!fs::is_regular_file(file, ec)) {
    if (!fs::is_directory(root, ec))
      return error_response(404, "not_found", "the web pages are not built (no " + config_.web_root + "): run make web");
    return error_response(404, "not_found", "no such file: " + path);
  }
  // A symbolic link inside the root must not lead out of it.
  std::error_code ec_root, ec_file;
  const fs::path real_root = fs::canonical(root, ec_root), real_file = fs::canonical(file, ec_file);
  const auto inside = std::mismatch(real_root.begin(), real_root.end(), real_file.begin(), real_file.end()).first;
  if (ec_root || ec_file || inside != real_root.end()) return error_response(404, "not_found", "no such file: " + path);

  std::ifstream in(file, std::ios::binary);
  const auto size = fs::file_size(file, ec);
  if (!in || ec) return error_response(404, "not_found", "no such file: " + path);
  HttpResponse r;
  r.body.resize(size);
  in.read(r.body.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) return error_response(404, "not_found", "no such file: " + path);
  r.content_type = content_type_for(file.filename().string());
  // Vite names what it emits under assets/ by content hash: such a file never changes. The
  // pages that name them must be revalidated, so a new build is picked up at once.
  const bool hashed = segs->size() >= 2 && (*segs)[0] == "assets";
  r.headers.emplace_back("Cache-Control", hashed ? "public, max-age=31536000, immutable" : "no-cache");
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  return r;
}

HttpResponse Api::route(const HttpRequest& req, std::string& route_name) const {
  const std::string path(target_path(req.target));
  const auto seg = split_path(path);
  const std::string& m = req.method;

  // ---- Match the route: its template, the methods it takes and who may call it.
  struct Match {
    std::string name;
    std::vector<std::string> methods;
    Access access = Access::kOperator;
  };
  std::optional<Match> match;
  const bool api = seg.size() >= 2 && seg[0] == "api" && seg[1] == "v1";
  const auto n = seg.size();
  const auto at = [&](std::size_t i) { return i < n ? seg[i] : std::string_view{}; };
  std::optional<std::int64_t> id;
  if (n == 1 && seg[0] == "metrics") {
    match = Match{"/metrics", {"GET"}, Access::kPublic};
  } else if (api && n == 3) {
    const auto r = at(2);
    if (r == "health") match = Match{"/api/v1/health", {"GET"}, Access::kPublic};
    else if (r == "openapi.json") match = Match{"/api/v1/openapi.json", {"GET"}, Access::kPublic};
    else if (r == "state") match = Match{"/api/v1/state", {"GET"}, Access::kOperator};
    else if (r == "task") match = Match{"/api/v1/task", {"GET"}, Access::kOperator};
    else if (r == "world") match = Match{"/api/v1/world", {"GET"}, Access::kOperator};
    else if (r == "domain") match = Match{"/api/v1/domain", {"GET"}, Access::kAnyRole};
    else if (r == "orders") match = Match{"/api/v1/orders", {"GET", "POST"}, Access::kAnyRole};
    else if (r == "reports") match = Match{"/api/v1/reports", {"POST"}, Access::kOperator};
    else if (r == "speech") match = Match{"/api/v1/speech", {"POST"}, Access::kAnyRole};
    else if (r == "cycles") match = Match{"/api/v1/cycles", {"GET"}, Access::kOperator};
    else if (r == "help") match = Match{"/api/v1/help", {"GET"}, Access::kOperator};
    else if (r == "reset") match = Match{"/api/v1/reset", {"POST"}, Access::kOperator};
    else if (r == "emergency-stop") match = Match{"/api/v1/emergency-stop", {"POST"}, Access::kOperator};
    else if (r == "stream") match = Match{"/api/v1/stream", {"GET"}, Access::kOperator};
  } else if (api && n == 4 && at(2) == "cycles" && at(3) == "cancel") {
    match = Match{"/api/v1/cycles/cancel", {"POST"}, Access::kOperator};
  } else if (api && n == 4 && (at(2) == "orders" || at(2) == "cycles")) {
    id = parse_id(at(3));
    if (at(2) == "orders") match = Match{"/api/v1/orders/{id}", {"GET"}, Access::kAnyRole};
    else match = Match{"/api/v1/cycles/{id}", {"GET"}, Access::kOperator};
  } else if (api && n == 5 && at(2) == "orders" && at(4) == "cancel") {
    id = parse_id(at(3));
    match = Match{"/api/v1/orders/{id}/cancel", {"POST"}, Access::kOperator};
  } else if (api && n == 5 && at(2) == "help" && at(4) == "answer") {
    id = parse_id(at(3));
    match = Match{"/api/v1/help/{id}/answer", {"POST"}, Access::kOperator};
  }

  if (!match) {
    if (!api && (m == "GET" || m == "HEAD")) {
      route_name = "static";
      return static_file(path);
    }
    return error_response(404, "not_found", "no route for " + path);
  }
  route_name = match->name;

  bool allowed = false;
  std::string allow;
  for (const auto& x : match->methods) {
    allowed = allowed || x == m;
    allow += (allow.empty() ? "" : ", ") + x;
  }
  if (!allowed) {
    auto r = error_response(405, "method_not_allowed", "method " + m + " is not allowed on " + match->name + " (allowed: " + allow + ")");
    r.headers.emplace_back("Allow", allow);
    return r;
  }

  // ---- Who is asking.
  const TokenEntry* caller = nullptr;
  if (match->access != Access::kPublic) {
    if (match->name == "/api/v1/stream") {
      if (auto denied = authorize_stream(req)) return *denied;
      return error_response(426, "upgrade_required", "GET /api/v1/stream is a WebSocket: send Upgrade: websocket");
    }
    const std::string_view authz = req.header("Authorization");
    const std::string_view token = bearer_token(authz);
    if (token.empty()) {
      auto r = error_response(401, "unauthorized",
                              authz.empty() ? "missing token: send Authorization: Bearer <token>"
                                            : "malformed Authorization header: expected Bearer <token>");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return r;
    }
    if (auto slowed = too_many_bad_tokens(bad_tokens_, req)) return *slowed;
    caller = auth_.find(token);
    if (!caller) return unknown_token(req, "unknown token");
    if (match->access == Access::kOperator && caller->role != Role::kOperator)
      return error_response(403, "forbidden", "this needs the operator role; the token is a " + to_string(caller->role) + "'s");
  }
  if (!origin_allowed(req))
    return error_response(403, "forbidden_origin", "origin '" + std::string(req.header("Origin")) + "' is not allowed");
  if (req.body.size() > config_.limits.body_bytes)
    return error_response(413, "payload_too_large",
                          "request body of " + std::to_string(req.body.size()) + " bytes exceeds the limit of " +
                              std::to_string(config_.limits.body_bytes));
  if (match->name.find("{id}") != std::string::npos && !id)
    return error_response(404, "not_found", "no such id '" + std::string(at(3)) + "' (ids are positive integers)");

  const bool is_operator = caller != nullptr && caller->role == Role::kOperator;
  const std::string& r = match->name;

  // ---- Public.
  if (r == "/metrics") {
    HttpResponse out;
    out.content_type = "text/plain; version=0.0.4; charset=utf-8";
    out.body = metrics_ ? metrics_->text() : std::string();
    return out;
  }
  if (r == "/api/v1/health") return json_response(app_.health());
  if (r == "/api/v1/openapi.json") return json_response(openapi_document());

  // ---- Reads of the running task.
  if (r == "/api/v1/state") {
    HttpResponse out;
    out.body = *app_.state_json();
    return out;
  }
  if (r == "/api/v1/task") return json_response(app_.task_structure());
  if (r == "/api/v1/world") return json_response(app_.world());
  // The kiosk reads it too: its buttons are the domain's catalogue.
  if (r == "/api/v1/domain") return json_response(app_.domain());

  // ---- Orders.
  if (r == "/api/v1/orders" && m == "POST") {
    auto body = parse_object(req, {"item"});
    if (auto* e = std::get_if<HttpResponse>(&body)) return *e;
    const json& j = std::get<json>(body);
    std::string item;
    if (auto e = require_string(j, "item", item)) return *e;
    if (!is_identifier(item)) return error_response(400, "bad_request", "request body: 'item' must be an item name such as soda", "/item");
    return from_outcome(app_.place_order(item, to_string(caller->role), caller->name));
  }
  if (r == "/api/v1/orders") {
    const std::string status = query_param(req.target, "status");
    int limit = 100;
    if (const auto l = query_param(req.target, "limit"); !l.empty()) {
      const auto v = parse_int_param(l);
      if (!v || *v < 1 || *v > 1000) return error_response(400, "bad_request", "query: 'limit' must be an integer in 1..1000");
      limit = static_cast<int>(*v);
    }
    Outcome o = app_.list_orders(status, limit);
    if (!o.failure && !is_operator && o.value.contains("orders")) {  // a kiosk sees its own
      json mine = json::array();
      for (const auto& x : o.value["orders"])
        if (owns(*caller, x)) mine.push_back(x);
      o.value["orders"] = mine;
    }
    return from_outcome(o);
  }
  if (r == "/api/v1/orders/{id}") {
    Outcome o = app_.get_order(*id);
    // Another kiosk's order is as good as absent: a kiosk cannot probe which ids exist.
    if (!o.failure && !is_operator && !owns(*caller, o.value))
      return error_response(404, "not_found", "no order " + std::to_string(*id) + " of this kiosk");
    return from_outcome(o);
  }

  if (r == "/api/v1/orders/{id}/cancel") return from_outcome(app_.cancel_order(*id));

  if (r == "/api/v1/speech") {
    auto body = parse_object(req, {"text"});
    if (auto* e = std::get_if<HttpResponse>(&body)) return *e;
    std::string text;
    if (auto e = require_string(std::get<json>(body), "text", text)) return *e;
    return from_outcome(app_.speech(text, to_string(caller->role), caller->name));
  }

  // ---- Operator.
  if (r == "/api/v1/cycles/cancel") return from_outcome(app_.cancel_cycle());
  if (r == "/api/v1/reports") {
    auto body = parse_object(req, {"item", "location", "placed"});
    if (auto* e = std::get_if<HttpResponse>(&body)) return *e;
    const json& j = std::get<json>(body);
    std::vector<Placement> placed;
    const auto one = [&](const json& x, const std::string& p) -> std::optional<HttpResponse> {
      if (!x.is_object()) return error_response(400, "bad_request", "request body: expected {item, location}", p);
      for (const char* k : {"item", "location"}) {
        if (!x.contains(k) || !x[k].is_string() || !is_identifier(x[k].get<std::string>()))
          return error_response(400, "bad_request", std::string("request body: '") + k + "' must be a name", pointer_join(p, k));
      }
      for (const auto& [k, v] : x.items())
        if (k != "item" && k != "location") return error_response(400, "bad_request", "request body: unknown key '" + k + "'", pointer_join(p, k));
      placed.push_back({x["item"].get<std::string>(), x["location"].get<std::string>()});
      return std::nullopt;
    };
    if (j.contains("placed")) {
      if (j.contains("item") || j.contains("location"))
        return error_response(400, "bad_request", "request body: give either 'placed' or 'item' and 'location'", "/placed");
      if (!j["placed"].is_array() || j["placed"].empty())
        return error_response(400, "bad_request", "request body: 'placed' must be a non-empty array", "/placed");
      for (std::size_t i = 0; i < j["placed"].size(); ++i)
        if (auto e = one(j["placed"][i], pointer_join("/placed", i))) return *e;
    } else if (auto e = one(j, "")) {
      return *e;
    }
    return from_outcome(app_.report(placed));
  }
  if (r == "/api/v1/cycles") {
    CycleListQuery q;
    for (auto [name, out, lo, hi] : {std::tuple<const char*, std::int64_t*, long long, long long>{"before", &q.before_id, 1, 1LL << 62},
                                     {"run", &q.run_id, 1, 1LL << 62}}) {
      const auto s = query_param(req.target, name);
      if (s.empty()) continue;
      const auto v = parse_int_param(s);
      if (!v || *v < lo || *v > hi)
        return error_response(400, "bad_request", std::string("query: '") + name + "' must be a positive integer");
      *out = *v;
    }
    if (const auto l = query_param(req.target, "limit"); !l.empty()) {
      const auto v = parse_int_param(l);
      if (!v || *v < 1 || *v > 500) return error_response(400, "bad_request", "query: 'limit' must be an integer in 1..500");
      q.limit = static_cast<int>(*v);
    }
    return from_outcome(app_.list_cycles(q));
  }
  if (r == "/api/v1/cycles/{id}") return from_outcome(app_.get_cycle(*id));
  if (r == "/api/v1/help") {
    const std::string status = query_param(req.target, "status");
    if (!status.empty() && status != "pending" && status != "answered" && status != "expired")
      return error_response(400, "bad_request", "query: 'status' must be pending, answered or expired");
    return from_outcome(app_.list_help(status));
  }
  if (r == "/api/v1/help/{id}/answer") {
    auto body = parse_object(req, {"answer"});
    if (auto* e = std::get_if<HttpResponse>(&body)) return *e;
    std::string text;
    if (auto e = require_string(std::get<json>(body), "answer", text)) return *e;
    auto term = parse_term_at(text, "request body", "/answer");
    if (!term) return error_response(400, "bad_request", term.error().str(), "/answer");
    if (!term->is_ground())
      return error_response(400, "bad_request", "request body: the answer must be ground (no variables), e.g. at(soda,shelf3) or give_up", "/answer");
    return from_outcome(app_.answer_help(*id, *term));
  }
  if (r == "/api/v1/reset") {
    auto body = parse_object(req, {"world"}, true);
    if (auto* e = std::get_if<HttpResponse>(&body)) return *e;
    const json& j = std::get<json>(body);
    std::string world = "paper";
    if (j.contains("world")) {
      if (auto e = require_string(j, "world", world)) return *e;
      if (!is_identifier(world))
        return error_response(400, "bad_request", "request body: 'world' must be the name of a world file such as paper", "/world");
    }
    return from_outcome(app_.reset(world));
  }
  if (r == "/api/v1/emergency-stop") {
    auto body = parse_object(req, {"engaged"}, true);
    if (auto* e = std::get_if<HttpResponse>(&body)) return *e;
    const json& j = std::get<json>(body);
    bool engage = true;
    if (j.contains("engaged")) {
      if (!j["engaged"].is_boolean()) return error_response(400, "bad_request", "request body: 'engaged' must be true or false", "/engaged");
      engage = j["engaged"].get<bool>();
    }
    return from_outcome(app_.emergency_stop(engage));
  }
  // A route matched above but has no handler: a bug.
  throw std::logic_error("route " + r + " has no handler");
}

}  // namespace situate::server
