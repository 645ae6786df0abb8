#pragma once
// What the API reads of one robot, taken after every step of its worker: a pure function from
// the dialogue manager's state and the robot's truth (a simulator's, when it tells it) to the
// JSON of GET /api/v1/state, /api/v1/task's current situation and /api/v1/world, with what the
// order queue needs of the beliefs (units in stock, where each item is, the order served).
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/task/dialogue_manager.hpp"
#include "inference/term.hpp"
#include "server/order_queue.hpp"

namespace situate::server {

// What a simulator says is true (every part nullopt for a real robot).
struct RobotTruth {
  std::optional<nlohmann::json> contents;     // {location: [items]}
  std::optional<std::vector<Term>> facts;     // every true fact, the domain's static ones too
  std::optional<nlohmann::json> handed_over;  // {item: units}
};

// The robot as the worker last saw it, beside the dialogue manager.
struct RobotView {
  std::string kind;      // sim, dds
  std::string link;      // alive, lost, never_seen; "" not seen yet
  std::string reactive;  // "", emergency_stop, obstacle
  std::string world;     // the world file's name
  bool emergency_stop = false;
  bool broken = false;  // the dialogue manager threw; status "error"
  std::string name;     // the robot's name in the fleet
};

struct Snapshot {
  nlohmann::json state = nlohmann::json::object();  // GET /api/v1/state, without run_id
  nlohmann::json where = nlohmann::json::object();
  nlohmann::json world = nlohmann::json::object();
  std::string status = "stopped";  // the dialogue manager's
  // What the robot believes is in stock, and the order it serves (OrderQueue::believe).
  std::map<std::string, int> units;
  std::map<std::string, std::string> places;
  std::optional<OrderQueue::Order> serving;
};

nlohmann::json where_to_json(const WhereReport& w);

// `dm` null: no dialogue manager (status "stopped"). `static_facts` are the domain's, left
// out of the true facts shown.
Snapshot take_snapshot(const Domain& domain, const FactBase& static_facts,
                       const DialogueManager* dm, const RobotView& robot, const RobotTruth& truth);

}  // namespace situate::server
