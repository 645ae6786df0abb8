#include "server/operations.hpp"

#include <array>
#include <charconv>
#include <tuple>
#include <vector>

#include "schemas/json_io.hpp"
#include "server/api.hpp"
#include "server/facade.hpp"
#include "server/metrics.hpp"
#include "server/openapi.hpp"
#include "server/run_export.hpp"

namespace situate::server {

using nlohmann::json;

namespace {

// A kiosk owns the orders placed with its token (by the token's name).
bool owns(const TokenEntry& caller, const json& order) {
  return !caller.name.empty() && order.value("client", "") == caller.name &&
         order.value("client_role", "") == to_string(caller.role);
}

bool is_operator(const Call& c) {
  return c.caller != nullptr && c.caller->role == Role::kOperator;
}

HttpResponse json_response(const json& j, int status = 200) {
  HttpResponse r;
  r.status = status;
  r.body = dump_text(j);
  return r;
}

HttpResponse from_outcome(const Outcome& o) {
  if (o.failure)
    return error_response(o.failure->status, o.failure->code, o.failure->message,
                          o.failure->pointer);
  return json_response(o.value, o.status);
}

// A query parameter as an integer in lo..hi: nothing when absent, else the value or the 400.
struct QueryInt {
  std::optional<long long> value;
  std::optional<HttpResponse> fault;
};
QueryInt query_int(const HttpRequest& req, const char* name, long long lo, long long hi,
                   const std::string& expected) {
  const std::string s = query_param(req.target, name);
  if (s.empty()) return {};
  long long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi)
    return {std::nullopt, error_response(400, "bad_request",
                                         std::string("query: '") + name + "' must be " + expected)};
  return {v, std::nullopt};
}

// ---- Public.

HttpResponse get_metrics(const Call& c) {
  HttpResponse out;
  out.content_type = "text/plain; version=0.0.4; charset=utf-8";
  out.body = c.metrics ? c.metrics->text() : std::string();
  return out;
}

HttpResponse get_health(const Call& c) {
  return json_response(c.app.health());
}
HttpResponse get_openapi(const Call&) {
  return json_response(openapi_document());
}

// ---- Reads of the running task.

// ?robot=NAME: that robot of the fleet's; without it, the first robot's.
HttpResponse get_state(const Call& c) {
  const std::string robot = query_param(c.req.target, "robot");
  const auto state = robot.empty() ? c.app.state_json() : c.app.state_json(robot);
  if (!state) return error_response(404, "not_found", "no robot '" + robot + "' in the fleet");
  HttpResponse out;
  out.body = *state;
  return out;
}
HttpResponse get_robots(const Call& c) {
  return json_response(c.app.robots());
}

HttpResponse get_task(const Call& c) {
  return json_response(c.app.task_structure());
}
HttpResponse get_world(const Call& c) {
  return json_response(c.app.world());
}
// The kiosk reads it too: its buttons are the domain's catalogue.
HttpResponse get_domain(const Call& c) {
  return json_response(c.app.domain());
}

// ---- Orders and speech.

HttpResponse post_order(const Call& c) {
  return from_outcome(c.app.place_order(c.body["item"].get<std::string>(),
                                        to_string(c.caller->role), c.caller->name));
}

HttpResponse list_orders(const Call& c) {
  const auto limit = query_int(c.req, "limit", 1, 1000, "an integer in 1..1000");
  if (limit.fault) return *limit.fault;
  Outcome o = c.app.list_orders(query_param(c.req.target, "status"),
                                static_cast<int>(limit.value.value_or(100)));
  if (!o.failure && !is_operator(c) && o.value.contains("orders")) {  // a kiosk sees its own
    json mine = json::array();
    for (const auto& x : o.value["orders"])
      if (owns(*c.caller, x)) mine.push_back(x);
    o.value["orders"] = mine;
  }
  return from_outcome(o);
}

HttpResponse get_order(const Call& c) {
  Outcome o = c.app.get_order(c.id);
  // Another kiosk's order is as good as absent: a kiosk cannot probe which ids exist.
  if (!o.failure && !is_operator(c) && !owns(*c.caller, o.value))
    return error_response(404, "not_found", "no order " + std::to_string(c.id) + " of this kiosk");
  return from_outcome(o);
}

HttpResponse cancel_order(const Call& c) {
  return from_outcome(c.app.cancel_order(c.id));
}

HttpResponse post_speech(const Call& c) {
  return from_outcome(
      c.app.speech(c.body["text"].get<std::string>(), to_string(c.caller->role), c.caller->name));
}

// ---- Operator.

HttpResponse post_report(const Call& c) {
  // The schema allows one placement, {item, location}, or a non-empty list of them.
  std::vector<Placement> placed;
  const auto one = [&](const json& x) {
    placed.push_back({x["item"].get<std::string>(), x["location"].get<std::string>()});
  };
  if (c.body.contains("placed")) {
    for (const auto& x : c.body["placed"]) one(x);
  } else {
    one(c.body);
  }
  return from_outcome(c.app.report(placed));
}

HttpResponse list_cycles(const Call& c) {
  CycleListQuery q;
  for (auto [name, out] :
       {std::tuple<const char*, std::int64_t*>{"before", &q.before_id}, {"run", &q.run_id}}) {
    const auto v = query_int(c.req, name, 1, 1LL << 62, "a positive integer");
    if (v.fault) return *v.fault;
    if (v.value) *out = *v.value;
  }
  const auto limit = query_int(c.req, "limit", 1, 500, "an integer in 1..500");
  if (limit.fault) return *limit.fault;
  if (limit.value) q.limit = static_cast<int>(*limit.value);
  return from_outcome(c.app.list_cycles(q));
}

HttpResponse get_cycle(const Call& c) {
  return from_outcome(c.app.get_cycle(c.id));
}
HttpResponse cancel_cycle(const Call& c) {
  return from_outcome(c.app.cancel_cycle());
}

// The run as a download: JSON (the default) or MCAP, named situate-run-ID.<format>.
HttpResponse export_run(const Call& c) {
  const std::string name = query_param(c.req.target, "format");
  const auto format = parse_export_format(name.empty() ? "json" : name);
  if (!format) return error_response(400, "bad_request", "query: 'format' must be json or mcap");
  Outcome o = c.app.export_run(c.id);
  if (o.failure) return from_outcome(o);
  ExportFile file = export_file(o.value, *format, c.id);
  HttpResponse r;
  r.content_type = std::move(file.content_type);
  r.body = std::move(file.body);
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + file.filename + "\"");
  return r;
}

HttpResponse list_help(const Call& c) {
  const std::string status = query_param(c.req.target, "status");
  if (!status.empty() && status != "pending" && status != "answered" && status != "expired")
    return error_response(400, "bad_request",
                          "query: 'status' must be pending, answered or expired");
  return from_outcome(c.app.list_help(status));
}

HttpResponse answer_help(const Call& c) {
  auto term = parse_term_at(c.body["answer"].get<std::string>(), "request body", "/answer");
  if (!term) return error_response(400, "bad_request", term.error().str(), "/answer");
  if (!term->is_ground())
    return error_response(
        400, "bad_request",
        "request body: the answer must be ground (no variables), e.g. at(soda,shelf3) or give_up",
        "/answer");
  return from_outcome(c.app.answer_help(c.id, *term));
}

HttpResponse post_reset(const Call& c) {
  return from_outcome(c.app.reset(c.body.value("world", std::string("paper"))));
}
HttpResponse post_emergency_stop(const Call& c) {
  return from_outcome(c.app.emergency_stop(c.body.value("engaged", true)));
}

// Only an upgrade is answered (server/http/http_session.cpp hands it to Api::authorize_stream); a
// plain GET that passed the checks is told so.
HttpResponse get_stream(const Call&) {
  return error_response(426, "upgrade_required",
                        "GET /api/v1/stream is a WebSocket: send Upgrade: websocket");
}

// Literal segments before templates that would also fit them (/cycles/cancel, /cycles/{id}).
constexpr std::array kRoutes{
    Route{"GET", "/metrics", Access::kPublic, get_metrics},
    Route{"GET", "/api/v1/health", Access::kPublic, get_health},
    Route{"GET", "/api/v1/openapi.json", Access::kPublic, get_openapi},
    Route{"GET", "/api/v1/state", Access::kOperator, get_state},
    Route{"GET", "/api/v1/robots", Access::kOperator, get_robots},
    Route{"GET", "/api/v1/task", Access::kOperator, get_task},
    Route{"GET", "/api/v1/world", Access::kOperator, get_world},
    Route{"GET", "/api/v1/domain", Access::kAnyRole, get_domain},
    Route{"GET", "/api/v1/orders", Access::kAnyRole, list_orders},
    Route{"POST", "/api/v1/orders", Access::kAnyRole, post_order},
    Route{"GET", "/api/v1/orders/{id}", Access::kAnyRole, get_order},
    Route{"POST", "/api/v1/orders/{id}/cancel", Access::kOperator, cancel_order},
    Route{"POST", "/api/v1/speech", Access::kAnyRole, post_speech},
    Route{"POST", "/api/v1/reports", Access::kOperator, post_report},
    Route{"GET", "/api/v1/cycles", Access::kOperator, list_cycles},
    Route{"POST", "/api/v1/cycles/cancel", Access::kOperator, cancel_cycle},
    Route{"GET", "/api/v1/cycles/{id}", Access::kOperator, get_cycle},
    Route{"GET", "/api/v1/runs/{id}/export", Access::kOperator, export_run},
    Route{"GET", "/api/v1/help", Access::kOperator, list_help},
    Route{"POST", "/api/v1/help/{id}/answer", Access::kOperator, answer_help},
    Route{"POST", "/api/v1/reset", Access::kOperator, post_reset},
    Route{"POST", "/api/v1/emergency-stop", Access::kOperator, post_emergency_stop},
    Route{"GET", "/api/v1/stream", Access::kOperator, get_stream, true},
};

}  // namespace

std::span<const Route> api_routes() {
  return kRoutes;
}

const Route& stream_route() {
  for (const Route& r : kRoutes)
    if (r.token_in_query) return r;
  throw std::logic_error("the route table has no stream");
}

}  // namespace situate::server
