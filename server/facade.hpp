#pragma once
// What the request handler asks of the application: a thread-safe facade. Every call returns
// promptly on the calling (I/O) thread: reads come from snapshots and the store, changes to
// the running task go to the application's worker thread as queued commands. The facade knows
// nothing of HTTP beyond the status an outcome maps to.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inference/state.hpp"
#include "inference/term.hpp"

namespace situate::server {

// Why a call did not do what it was asked, with the HTTP status it becomes.
struct Failure {
  int status = 500;
  std::string code;  // not_found, bad_request, conflict, unavailable, internal, ...
  std::string message;
  std::string pointer;  // JSON pointer into the request body, when the fault is there
};

struct Outcome {
  int status = 200;
  nlohmann::json value;
  std::optional<Failure> failure;

  static Outcome ok(nlohmann::json v, int status = 200) {
    return {status, std::move(v), std::nullopt};
  }
  static Outcome fail(int status, std::string code, std::string message, std::string pointer = "") {
    return {status, nullptr,
            Failure{status, std::move(code), std::move(message), std::move(pointer)}};
  }
};

struct CycleListQuery {
  std::int64_t run_id = 0;
  std::int64_t before_id = 0;
  int limit = 50;
};

class AppFacade {
 public:
  virtual ~AppFacade() = default;

  // {status, version, robot, uptime_s, ...}; cheap, never fails.
  virtual nlohmann::json health() const = 0;
  // The latest snapshot of the running task, serialized: robot, beliefs, observations, current
  // situation, emotion. Taken after every step of the dialogue manager.
  virtual std::shared_ptr<const std::string> state_json() const = 0;
  // The same of robot `robot` of the fleet; null when there is no such robot.
  virtual std::shared_ptr<const std::string> state_json(const std::string& robot) const = 0;
  // {robots: [{name, at, holding, link, alive, emotion, situation, status, order, plan}]}: every
  // robot of the fleet as its last snapshot shows it.
  virtual nlohmann::json robots() const = 0;
  // The task structure as loaded, with the current situation.
  virtual nlohmann::json task_structure() const = 0;
  // The world as believed, as observed and (simulated robot only) as it truly is.
  virtual nlohmann::json world() const = 0;
  // The running domain as the pages show it (server/domain_view.hpp): places, categories,
  // items with labels and the catalogue customers may order from. It never changes while
  // the server runs.
  virtual nlohmann::json domain() const = 0;

  // A customer's order, durable before it returns (202 after it, never before). `role` is
  // the role that placed it, `client` the token's name. Unknown items: 400 with the pointer
  // /item; an item the robot believes is out of stock (none left beyond what the orders
  // ahead will take): 409 out_of_stock, at once. Orders are served in the order they came.
  virtual Outcome place_order(const std::string& item, const std::string& role,
                              const std::string& client) = 0;
  // {id, item, status, reason, client_role, ...}, and while it waits or is served its place in
  // the queue {position, ahead, estimated_wait_s}; 404 when there is none.
  virtual Outcome get_order(std::int64_t id) = 0;
  // An operator cancels an order still waiting in the queue: it fails with the reason. 409 when
  // the robot already serves it or it has ended; 404 when there is none.
  virtual Outcome cancel_order(std::int64_t id) = 0;
  virtual Outcome list_orders(const std::string& status, int limit) = 0;
  // What a person said, as transcribed ("bring me two sodas please", "the beer is on shelf
  // one", "where is the soup?"), interpreted in the domain's words (robot/interpretation.hpp):
  // a request becomes one order per unit (202), a report (operators only, else 403) goes to
  // the robot, a question is answered from the robot's beliefs (200, no orders). Not
  // understood: 422 with the question to ask back, never a guess.
  virtual Outcome speech(const std::string& text, const std::string& role,
                         const std::string& client) = 0;
  // What the human assistant says he placed, in his order.
  virtual Outcome report(const std::vector<Placement>& placed) = 0;

  virtual Outcome list_cycles(const CycleListQuery& q) = 0;
  virtual Outcome get_cycle(std::int64_t id) = 0;

  // One logged run for offline study: RunRepository::export_run's JSON ({format, schema_version,
  // run, cycles with their trees, events, orders, help_requests}); 404 when there is no such run.
  virtual Outcome export_run(std::int64_t id) = 0;

  virtual Outcome list_help(const std::string& status) = 0;
  // Answers a pending help request with a ground fact (at(soda,shelf3)) or give_up.
  virtual Outcome answer_help(std::int64_t id, const Term& answer) = 0;

  // Operator controls: start again on a named world (robot/sim/worlds/<name>.json), and the
  // emergency stop (engage: the dialogue manager takes no further step until released).
  virtual Outcome reset(const std::string& world) = 0;
  virtual Outcome emergency_stop(bool engage) = 0;
  // Cancels the inference cycle running now, if any ({running: bool}); the robot then asks for
  // help as after a cycle that found no plan.
  virtual Outcome cancel_cycle() = 0;
};

}  // namespace situate::server
