#pragma once
// A facade that records what the handler asked and answers with canned values, so the
// handler's routing, roles and errors are tested without a dialogue manager or a database.
#include <map>
#include <string>
#include <vector>

#include "server/facade.hpp"

namespace situate::server::testing {

class FakeFacade : public AppFacade {
 public:
  std::vector<std::string> calls;
  // Order id -> who placed it: role and token name.
  std::map<std::int64_t, std::pair<std::string, std::string>> order_clients{
      {1, {"kiosk", "kiosk"}}, {2, {"operator", "op"}}, {3, {"kiosk", "kiosk-2"}}};

  nlohmann::json health() const override { return {{"status", "ok"}}; }
  std::shared_ptr<const std::string> state_json() const override {
    return std::make_shared<const std::string>(
        R"({"robot":{"at":"customer"},"beliefs":[],"observations":[],)"
        R"("situation":{"situation":"wait"},"emotion":{"emotion":"neutral","intensity":0}})");
  }
  std::shared_ptr<const std::string> state_json(const std::string& robot) const override {
    return robot == "golem" ? state_json() : nullptr;
  }
  nlohmann::json robots() const override {
    return {{"robots", nlohmann::json::array({{{"name", "golem"}, {"at", "customer"}}})}};
  }
  nlohmann::json task_structure() const override {
    return {{"task", {{"main", "serve"}}}, {"current", {{"situation", "wait"}}}};
  }
  nlohmann::json world() const override {
    return {{"believed", nlohmann::json::array()}, {"observed", nlohmann::json::array()}};
  }
  nlohmann::json domain() const override {
    return {
        {"name", "corner-shop"},
        {"home", "till"},
        {"catalogue", {{{"id", "tomato_soup"}, {"category", "tins"}, {"label", "Tomato soup"}}}}};
  }
  Outcome place_order(const std::string& item, const std::string& role,
                      const std::string& client) override {
    calls.push_back("order " + item + " " + role + " " + client);
    if (item == "caviar") return Outcome::fail(400, "unknown_item", "no caviar", "/item");
    return Outcome::ok({{"id", 7},
                        {"item", item},
                        {"status", "accepted"},
                        {"client_role", role},
                        {"client", client}},
                       202);
  }
  Outcome get_order(std::int64_t id) override {
    calls.push_back("get_order " + std::to_string(id));
    const auto it = order_clients.find(id);
    if (it == order_clients.end()) return Outcome::fail(404, "not_found", "no order");
    return Outcome::ok({{"id", id},
                        {"status", "accepted"},
                        {"client_role", it->second.first},
                        {"client", it->second.second}});
  }
  Outcome cancel_order(std::int64_t id) override {
    calls.push_back("cancel_order " + std::to_string(id));
    return Outcome::fail(409, "conflict", "order " + std::to_string(id) + " is delivered");
  }
  Outcome list_orders(const std::string& status, int limit) override {
    calls.push_back("list_orders " + status + " " + std::to_string(limit));
    nlohmann::json list = nlohmann::json::array();
    for (auto it = order_clients.rbegin(); it != order_clients.rend(); ++it)
      list.push_back(
          {{"id", it->first}, {"client_role", it->second.first}, {"client", it->second.second}});
    return Outcome::ok({{"orders", list}});
  }
  Outcome speech(const std::string& text, const std::string& role,
                 const std::string& client) override {
    calls.push_back("speech " + text + " " + role + " " + client);
    return Outcome::ok(
        {{"meaning", {"request(soda)"}}, {"orders", nlohmann::json::array()}, {"reported", 0}},
        202);
  }
  Outcome cancel_cycle() override {
    calls.push_back("cancel_cycle");
    return Outcome::ok({{"running", false}}, 202);
  }
  Outcome report(const std::vector<Placement>& placed) override {
    std::string s = "report";
    for (const auto& p : placed) s += " " + p.item + "@" + p.location;
    calls.push_back(s);
    return Outcome::ok({{"accepted", true}, {"count", placed.size()}}, 202);
  }
  Outcome list_cycles(const CycleListQuery& q) override {
    calls.push_back("cycles " + std::to_string(q.limit) + " " + std::to_string(q.before_id) + " " +
                    std::to_string(q.run_id));
    return Outcome::ok({{"cycles", nlohmann::json::array()}});
  }
  Outcome get_cycle(std::int64_t id) override {
    calls.push_back("cycle " + std::to_string(id));
    if (id != 3) return Outcome::fail(404, "not_found", "no cycle");
    return Outcome::ok({{"id", 3}, {"trees", nlohmann::json::object()}});
  }
  Outcome export_run(std::int64_t id) override {
    calls.push_back("export " + std::to_string(id));
    if (id != 2) return Outcome::fail(404, "not_found", "no run");
    return Outcome::ok({{"format", "situate-run"},
                        {"schema_version", 3},
                        {"run", {{"id", 2}, {"started_ms", 1000}}},
                        {"cycles", nlohmann::json::array()},
                        {"events",
                         {{{"id", 1},
                           {"run_id", 2},
                           {"time_ms", 1500},
                           {"type", "robot"},
                           {"payload", {{"command", "move(shelf1)"}}}}}},
                        {"orders", nlohmann::json::array()},
                        {"help_requests", nlohmann::json::array()}});
  }
  Outcome list_help(const std::string& status) override {
    calls.push_back("help " + status);
    return Outcome::ok({{"help", nlohmann::json::array()}});
  }
  Outcome answer_help(std::int64_t id, const Term& answer) override {
    calls.push_back("answer " + std::to_string(id) + " " + answer.str());
    return Outcome::ok({{"id", id}, {"status", "answered"}, {"answer", answer.str()}});
  }
  Outcome reset(const std::string& world) override {
    calls.push_back("reset " + world);
    if (world == "atlantis") return Outcome::fail(404, "not_found", "no world");
    return Outcome::ok({{"accepted", true}, {"world", world}}, 202);
  }
  Outcome emergency_stop(bool engage) override {
    calls.push_back(std::string("estop ") + (engage ? "on" : "off"));
    return Outcome::ok({{"emergency_stop", engage}});
  }
};

}  // namespace situate::server::testing
