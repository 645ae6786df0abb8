// The order path: orders placed and cancelled, the assistant's reports, speech interpreted
// into orders, reports or answers. What is accepted goes into the order queue, the robot's
// inbox, where the dialogue manager takes it up at a listening situation.
#include <spdlog/spdlog.h>

#include <map>
#include <mutex>
#include <utility>

#include "inference/phrasing.hpp"
#include "inference/stock.hpp"
#include "robot/interpretation.hpp"
#include "server/application.hpp"
#include "server/metrics.hpp"
#include "server/robot_worker.hpp"
#include "server/store_failure.hpp"
#include "storage/event_json.hpp"
#include "storage/store.hpp"

namespace situate::server {

using nlohmann::json;

namespace {

// An order as the API shows it: the stored record, and its status as the person waiting reads
// it (`reason` stays the dialogue manager's trace).
json shown(const Domain& domain, const OrderRecord& r) {
  json out = to_json(r);
  out["sentence"] = order_sentence(domain, r.item, r.status, r.reason);
  return out;
}

}  // namespace

Outcome Application::place_order(const std::string& item, const std::string& role,
                                 const std::string& client) {
  if (!domain_.item(item))
    return Outcome::fail(400, "unknown_item", "the domain has no item '" + item + "'", "/item");
  if (!domain_.in_catalogue(item))
    return Outcome::fail(
        400, "unknown_item",
        "'" + item + "' is not in the domain's catalogue: customers cannot ask for it", "/item");
  std::lock_guard placing(order_mutex_);
  if (auto refused = out_of_stock(item, 1)) return std::move(*refused);
  return accept_order(item, role, client);
}

std::optional<Outcome> Application::out_of_stock(const std::string& item, int wanted) {
  const std::string why = orders_->out_of_stock(item, wanted);
  if (why.empty()) return std::nullopt;
  if (metrics_) metrics_->on_order("out_of_stock");
  return Outcome::fail(409, "out_of_stock", "sorry, " + item + " is out of stock: " + why, "/item");
}

Outcome Application::accept_order(const std::string& item, const std::string& role,
                                  const std::string& client) {
  auto o = store_.orders().create(item, role, client);
  if (!o) return store_failure(o.error());
  const OrderRecord rec = *o;  // committed: only now may we acknowledge it
  json out = shown(domain_, rec);
  orders_->push({rec.id, rec.item});
  out["queue"] = orders_->place(rec.id);
  hear_order(rec.id, rec.item, rec.status);
  if (metrics_) metrics_->on_order(rec.status);
  return Outcome::ok(std::move(out), 202);
}

void Application::hear_order(std::int64_t id, const std::string& item, const std::string& status) {
  quiet_worker().post([this, id, item, status](RobotWorker& w) {
    if (!status.empty())
      w.publish("order", {{"order_id", std::to_string(id)},
                          {"content", "request(" + item + ")"},
                          {"status", status}});
    orders_->hear({Term("request", {Term(item)}), OrderId::stored(id)});
    poke_all();  // the robot that comes free first takes it
  });
}

RobotWorker& Application::quiet_worker() {
  for (auto& w : workers_)
    if (!w->stepping()) return *w;
  return *workers_.front();
}

Outcome Application::get_order(std::int64_t id) {
  auto o = store_.orders().get(id);
  if (!o) return store_failure(o.error());
  if (!*o) return Outcome::fail(404, "not_found", "no order " + std::to_string(id));
  json out = shown(domain_, **o);
  if (json q = orders_->place(id); !q.is_null()) out["queue"] = std::move(q);
  return Outcome::ok(std::move(out));
}

Outcome Application::cancel_order(std::int64_t id) {
  std::string item;
  switch (orders_->cancel(id, item)) {
    case OrderQueue::Cancel::kServed:
      return Outcome::fail(409, "conflict",
                           "order " + std::to_string(id) +
                               " is being served: the robot has started it; if it is stuck, "
                               "answer its help request with give_up");
    case OrderQueue::Cancel::kNotWaiting: {
      auto o = store_.orders().get(id);
      if (!o) return store_failure(o.error());
      if (!*o) return Outcome::fail(404, "not_found", "no order " + std::to_string(id));
      return Outcome::fail(409, "conflict",
                           "order " + std::to_string(id) + " is " + (*o)->status +
                               ": only an order "
                               "waiting in the queue can be cancelled");
    }
    case OrderQueue::Cancel::kCancelled:
      break;
  }
  const std::string reason = "cancelled by the operator while it waited";
  auto done = store_.orders().update(id, "failed", reason);
  if (!done) return store_failure(done.error());
  quiet_worker().post([id, item, reason](RobotWorker& w) {
    w.on_order(OrderEvent{OrderId::stored(id), Term("request", {Term(item)}), "failed", reason});
  });
  return Outcome::ok(shown(domain_, *done));
}

Outcome Application::list_orders(const std::string& status, int limit) {
  OrderQuery q;
  q.status = status;
  q.limit = limit;
  auto o = store_.orders().list(q);
  if (!o) return store_failure(o.error());
  json list = json::array();
  for (const auto& r : *o) list.push_back(shown(domain_, r));
  return Outcome::ok({{"orders", list}});
}

Outcome Application::report(const std::vector<Placement>& placed) {
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const std::string p = placed.size() == 1 ? "" : "/placed/" + std::to_string(i);
    if (!domain_.item(placed[i].item))
      return Outcome::fail(400, "unknown_item", "the domain has no item '" + placed[i].item + "'",
                           p + "/item");
    if (!domain_.location(placed[i].location))
      return Outcome::fail(400, "unknown_location",
                           "the domain has no location '" + placed[i].location + "'",
                           p + "/location");
  }
  quiet_worker().post([this, placed](RobotWorker&) {
    for (const auto& pl : placed)
      orders_->hear({Term("report", {Term(pl.item), Term(pl.location)}), {}});
    poke_all();  // every robot hears a report
  });
  return Outcome::ok({{"accepted", true}, {"count", placed.size()}}, 202);
}

namespace {

// What the latest snapshot says the robot believes, as answer() takes it: where it believes
// each item is ("beliefs": [{item, at}]) and what it holds ("robot": {"holding": {arm: item}}).
// Only an operator hears of items that are not in the catalogue.
struct Believed {
  std::vector<Placement> where;
  std::map<std::string, std::string> holding;
};
Believed believed(const std::shared_ptr<const std::string>& state, const Domain& domain,
                  bool everything) {
  Believed out;
  if (!state) return out;
  const json s = json::parse(*state, nullptr, false);
  if (!s.is_object()) return out;
  // In products: the beliefs name units (soda.2), people ask about sodas.
  const auto may = [&](const json& item) {
    return item.is_string() &&
           (everything || domain.in_catalogue(product_of(item.get<std::string>())));
  };
  const auto product = [](const json& item) {
    return std::string(product_of(item.get<std::string>()));
  };
  if (const auto b = s.find("beliefs"); b != s.end() && b->is_array())
    for (const auto& p : *b)
      if (p.is_object() && may(p.value("item", json())) && p.value("at", json()).is_string())
        out.where.push_back({product(p["item"]), p["at"].get<std::string>()});
  if (const auto r = s.find("robot"); r != s.end() && r->is_object())
    if (const auto h = r->find("holding"); h != r->end() && h->is_object())
      for (const auto& [arm, item] : h->items())
        if (may(item)) out.holding[arm] = product(item);
  return out;
}

}  // namespace

Outcome Application::speech(const std::string& text, const std::string& role,
                            const std::string& client) {
  const Interpretation in = interpret(domain_, text);
  if (!in.understood()) return Outcome::fail(422, "not_understood", in.clarification, "/text");
  json meaning = json::array();
  for (const Term& t : in.meaning) meaning.push_back(t.str());
  const std::string kind(to_string(in.kind));

  // A question is answered from what the robot believes now; nothing is ordered or reported.
  if (in.kind == Utterance::kQuestion) {
    const Believed b = believed(state_json(), domain_, role == "operator");
    return Outcome::ok({{"kind", kind},
                        {"meaning", meaning},
                        {"answer", answer(in, b.where, b.holding)},
                        {"orders", json::array()},
                        {"reported", 0}});
  }
  // A report, of what was put where or of where something is: an operator's, never an order.
  if (in.kind == Utterance::kReport) {
    if (role != "operator")
      return Outcome::fail(403, "forbidden", "only an operator may report where things are");
    std::vector<Placement> placed;
    for (const Term& t : in.meaning) placed.push_back({t.args[0].str(), t.args[1].str()});
    if (Outcome o = report(placed); o.failure) return o;
    return Outcome::ok({{"kind", kind},
                        {"meaning", meaning},
                        {"orders", json::array()},
                        {"reported", placed.size()}},
                       202);
  }
  // A request: one order per unit asked for. Every item is checked before any is ordered.
  for (const Term& t : in.meaning)
    if (const std::string item = t.args[0].str(); !domain_.in_catalogue(item))
      return Outcome::fail(
          400, "unknown_item",
          "'" + item + "' is not in the domain's catalogue: customers cannot ask for it", "/text");
  // Every unit must be in stock before any is ordered: all of them, or none and the reason.
  std::lock_guard placing(order_mutex_);
  std::map<std::string, int> wanted;
  for (const Term& t : in.meaning) ++wanted[t.args[0].str()];
  for (const auto& [item, n] : wanted)
    if (auto refused = out_of_stock(item, n)) {
      refused->failure->pointer = "/text";
      return std::move(*refused);
    }
  json orders = json::array();
  for (const Term& t : in.meaning) {
    Outcome o = accept_order(t.args[0].str(), role, client);
    if (o.failure) return o;
    orders.push_back(o.value);
  }
  return Outcome::ok({{"kind", kind}, {"meaning", meaning}, {"orders", orders}, {"reported", 0}},
                     202);
}

}  // namespace situate::server
