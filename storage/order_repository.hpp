#pragma once
// The orders table: what people asked for, who asked, and how it ended. An order is written
// durably before anyone is told it was taken; its status changes come from the server (on the
// request connection) and from the dialogue manager's OrderEvents (through the event writer).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inference/result.hpp"
#include "storage/request_db.hpp"

namespace situate {

// An order's status: accepted, in_progress, delivered, failed.
struct OrderRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  std::string item;
  std::string status;
  std::string reason;
  std::int64_t created_ms = 0;
  std::int64_t updated_ms = 0;
  std::string client_role;  // kiosk, operator, or "" when it came another way
  std::string client;       // the name of the token that placed it (kiosk-1), "" otherwise
};

// Which orders list() answers; a filter added here is one more term of its WHERE.
struct OrderQuery {
  std::int64_t run_id = 0;  // 0: every run
  std::string status;       // "": any
  int limit = 100;
};

nlohmann::json to_json(const OrderRecord& o);

class OrderRepository {
 public:
  explicit OrderRepository(storage::RequestDb& db) : db_(db) {}

  // Returns only after the order is committed with synchronous=FULL: answer 202 after it,
  // never before. Error when no run has started.
  Result<OrderRecord> create(const std::string& item, const std::string& client_role,
                             const std::string& client = "");
  Result<std::optional<OrderRecord>> get(std::int64_t id);
  Result<std::vector<OrderRecord>> list(const OrderQuery& q = {});  // newest first
  // Sets status and reason (durably). Error when there is no such order.
  Result<OrderRecord> update(std::int64_t id, const std::string& status,
                             const std::string& reason = "");
  // Orders not yet delivered or failed, oldest first: on restart, resume them or fail them.
  Result<std::vector<OrderRecord>> pending();
  // Marks every pending order failed with `reason`; returns them as they are now.
  Result<std::vector<OrderRecord>> fail_pending(const std::string& reason);

 private:
  storage::RequestDb& db_;
};

namespace storage {

// On a connection the caller holds, inside its transaction (the event writer's, an export's).
// An OrderEvent's status; no row changes when there is no such order.
void set_order_status(sqlite::Database& db, std::int64_t id, const std::string& status,
                      const std::string& reason, std::int64_t time_ms);
// One run's orders as to_json gives them, oldest first, for an export.
nlohmann::json orders_of_run(sqlite::Database& db, std::int64_t run_id);

}  // namespace storage
}  // namespace situate
