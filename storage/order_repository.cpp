// The orders table's SQL, on the request connection and the writer's.
#include "storage/order_repository.hpp"

#include <algorithm>
#include <stdexcept>

#include "storage/row.hpp"

namespace situate {

namespace {

constexpr const char* kOrderColumns =
    "id, run_id, item, status, reason, created, updated, client_role, client";

std::string select_orders(const char* rest) {
  return std::string("SELECT ") + kOrderColumns + " FROM orders " + rest;
}

OrderRecord read_order(const sqlite::Statement& s) {
  return {s.int64(0), s.int64(1), s.text(2), s.text(3), s.text(4),
          s.int64(5), s.int64(6), s.text(7), s.text(8)};
}

}  // namespace

nlohmann::json to_json(const OrderRecord& o) {
  return {{"id", o.id},
          {"run_id", o.run_id},
          {"item", o.item},
          {"status", o.status},
          {"reason", o.reason},
          {"created_ms", o.created_ms},
          {"updated_ms", o.updated_ms},
          {"client_role", o.client_role},
          {"client", o.client}};
}

Result<OrderRecord> OrderRepository::create(const std::string& item, const std::string& client_role,
                                            const std::string& client) {
  return db_.with([&](sqlite::Database& db) {
    const std::int64_t run = db_.current_run().load();
    if (run == 0) throw std::runtime_error("no run started: call start_run() before taking orders");
    const std::int64_t t = now_ms();
    OrderRecord o{0, run, item, "accepted", "", t, t, client_role, client};
    sqlite::Transaction tx(db);
    db.prepare(
          "INSERT INTO orders(run_id, item, status, reason, created, updated, client_role, client) "
          "VALUES (?1, ?2, ?3, '', ?4, ?4, ?5, ?6)")
        .bind_all(run, item, o.status, t, client_role, client)
        .run();
    o.id = db.last_insert_rowid();
    tx.commit();  // synchronous=FULL: the WAL is fsynced before this returns
    return o;
  });
}

Result<std::optional<OrderRecord>> OrderRepository::get(std::int64_t id) {
  return db_.with([&](sqlite::Database& db) {
    auto s = db.prepare(select_orders("WHERE id = ?1"));
    s.bind(1, id);
    return s.step() ? std::optional<OrderRecord>(read_order(s)) : std::optional<OrderRecord>();
  });
}

Result<std::vector<OrderRecord>> OrderRepository::list(const OrderQuery& q) {
  return db_.with([&](sqlite::Database& db) {
    std::vector<OrderRecord> out;
    auto s = db.prepare(select_orders(
        "WHERE (?1 = 0 OR run_id = ?1) AND (?2 = '' OR status = ?2) ORDER BY id DESC LIMIT ?3"));
    s.bind_all(q.run_id, q.status, q.limit);
    while (s.step()) out.push_back(read_order(s));
    return out;
  });
}

Result<OrderRecord> OrderRepository::update(std::int64_t id, const std::string& status,
                                            const std::string& reason) {
  return db_.with([&](sqlite::Database& db) {
    sqlite::Transaction tx(db);
    storage::set_order_status(db, id, status, reason, now_ms());
    if (db.changes() == 0) throw std::runtime_error("no order " + std::to_string(id));
    auto s = db.prepare(select_orders("WHERE id = ?1"));
    s.bind(1, id);
    s.step();
    OrderRecord o = read_order(s);
    s.reset();
    tx.commit();
    return o;
  });
}

Result<std::vector<OrderRecord>> OrderRepository::pending() {
  return db_.with([&](sqlite::Database& db) {
    std::vector<OrderRecord> out;
    auto s = db.prepare(select_orders("WHERE status NOT IN ('delivered', 'failed') ORDER BY id"));
    while (s.step()) out.push_back(read_order(s));
    return out;
  });
}

Result<std::vector<OrderRecord>> OrderRepository::fail_pending(const std::string& reason) {
  return db_.with([&](sqlite::Database& db) {
    std::vector<OrderRecord> out;
    sqlite::Transaction tx(db);
    auto s =
        db.prepare(std::string("UPDATE orders SET status = 'failed', reason = ?1, updated = ?2 "
                               "WHERE status NOT IN ('delivered', 'failed') RETURNING ") +
                   kOrderColumns);
    s.bind_all(reason, now_ms());
    while (s.step()) out.push_back(read_order(s));
    s.reset();
    tx.commit();
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    return out;
  });
}

namespace storage {

void set_order_status(sqlite::Database& db, std::int64_t id, const std::string& status,
                      const std::string& reason, std::int64_t time_ms) {
  db.prepare("UPDATE orders SET status = ?2, reason = ?3, updated = ?4 WHERE id = ?1")
      .bind_all(id, status, reason, time_ms)
      .run();
}

nlohmann::json orders_of_run(sqlite::Database& db, std::int64_t run_id) {
  nlohmann::json out = nlohmann::json::array();
  auto s = db.prepare(select_orders("WHERE run_id = ?1 ORDER BY id"));
  s.bind(1, run_id);
  while (s.step()) out.push_back(to_json(read_order(s)));
  return out;
}

}  // namespace storage
}  // namespace situate
