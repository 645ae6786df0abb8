#pragma once
// The application behind the API: the domain, the task structure, the order queue and the
// robot's worker (server/robot_worker.hpp: the dialogue manager on an executor of its own,
// never on an I/O thread, so a long search never stalls a request). The I/O threads reach it
// only through the AppFacade: reads come from the snapshot the worker leaves after every step,
// orders and reports go into the order queue, the robot's inbox, and other changes are posted
// to the worker, which runs them between steps. Events go to the store (logged), the stream hub
// (pushed) and the metrics.
//
// The robot is given (AppSettings::outside_robot): Golem-III, or situate-sim as the server's
// child process or on its own, over Cyclone DDS; tests give one of their own.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/planning.hpp"
#include "inference/result.hpp"
#include "inference/state.hpp"
#include "inference/task/belief_board.hpp"
#include "inference/task/robot_port.hpp"
#include "inference/task/task.hpp"
#include "inference/term.hpp"
#include "server/facade.hpp"
#include "server/order_queue.hpp"
#include "server/setup.hpp"

namespace situate {
class Store;
}
namespace situate::sim {
struct WorldSpec;
}

namespace situate::server {

class Metrics;
class StreamHub;
class RobotWorker;
class FleetBeliefs;
struct Snapshot;

// What the application asks of an outside robot beyond the RobotPort (server_main.cpp
// implements it over the DDS bridge and, for situate-sim, the child process).
class OutsideRobot {
 public:
  virtual ~OutsideRobot() = default;
  // "alive", "lost" or "never_seen". Any thread.
  virtual std::string link() const = 0;
  // How long since the robot's last heartbeat, in ms; nullopt before the first. Any thread.
  virtual std::optional<std::int64_t> silence_ms() const { return std::nullopt; }
  // A simulator's true world, {location: [items]}; nullopt for a real robot. Worker thread.
  virtual std::optional<nlohmann::json> truth() = 0;
  // The simulator's true facts (every one, the domain's static ones included); nullopt for a
  // real robot. Worker thread.
  virtual std::optional<std::vector<Term>> truth_facts() { return std::nullopt; }
  // What the simulator handed over at a hand-over place, {item: units}; nullopt for a real robot.
  virtual std::optional<nlohmann::json> truth_handed_over() { return std::nullopt; }
  // For /api/v1/health: the kind of robot and, for a child simulator, its pid and restarts.
  virtual nlohmann::json info() const = 0;
  // The operator's reset to the world file `path`: a simulator starts again on it (this
  // may take a few seconds); a real robot cannot be reset and ignores it. Worker thread.
  virtual void reset_world(const std::string& path) = 0;
  // The robot's emergency stop, sent at once from the calling thread: the robot's reactive
  // systems stop it by themselves, without waiting on the dialogue manager. Any thread.
  // Default: nothing (a robot without one).
  virtual void emergency_stop(bool /*engage*/) {}
  // The robot's autonomous reactive systems as it last told them: "", "emergency_stop",
  // "obstacle". Any thread.
  virtual std::string reactive() const { return ""; }
};

// One robot of the fleet as the application is given it.
struct RobotSlot {
  std::string name;                    // unique in the fleet
  situate::RobotPort* port = nullptr;  // required; owned by the caller, outliving the application
  OutsideRobot* control = nullptr;     // may be null
  std::string at;                      // where its beliefs start ("": the world file's)
};

struct AppSettings {
  // The domain, task and world already read and checked from the paths below (situate-server
  // reads them before it starts the robot); none: create() reads them.
  std::optional<Setup> setup;
  std::string domain_path;  // resolved paths
  std::string task_path;
  std::string world_path;
  std::string worlds_dir;  // where reset finds <name>.json
  int step_delay_ms = 0;
  int cycle_deadline_ms = 10000;  // each inference cycle's budget (0: none)
  situate::SearchAlgorithm planning_algorithm = situate::SearchAlgorithm::kAnytime;
  int help_timeout_s = 300;  // a help request's wait for an answer (0: for ever)
  nlohmann::json run_config = nlohmann::json::object();  // recorded with each run
  // The fleet (Golem-III or situate-sim over DDS; a test's own), each robot owned by the
  // caller and outliving the application; at least one. The world file gives the assistant's
  // report and what else the robots know at the start; the true world is what each robot's
  // control tells, if any. One robot may be given as outside_robot and outside_control
  // instead: the fleet of one, named kDefaultRobot.
  std::vector<RobotSlot> robots;
  situate::RobotPort* outside_robot = nullptr;
  OutsideRobot* outside_control = nullptr;  // with outside_robot; may be null
  std::string robot_kind = "sim";
};

// The name of the one robot of a fleet of one.
inline constexpr const char* kDefaultRobot = "golem";

class Application final : public AppFacade {
 public:
  // Loads the domain, task and world (errors name the file and the JSON pointer) and starts a
  // run in `store`. `store`, `hub` and `metrics` (may be null) must outlive the application.
  static Result<std::unique_ptr<Application>> create(AppSettings settings, Store& store,
                                                     StreamHub& hub, Metrics* metrics);
  ~Application() override;  // stop()
  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  // Starts the worker; orders still pending from an earlier run are resumed.
  void start();
  // Lets the worker finish its current step, then ends it. Idempotent.
  void stop();
  // Waits until the worker has nothing to do (no command queued, the dialogue manager waiting
  // or stopped); false on timeout. For tests and an orderly shutdown.
  bool wait_idle(std::chrono::milliseconds timeout);

  nlohmann::json health() const override;
  std::shared_ptr<const std::string> state_json() const override;
  std::shared_ptr<const std::string> state_json(const std::string& robot) const override;
  nlohmann::json robots() const override;
  nlohmann::json task_structure() const override;
  nlohmann::json world() const override;
  nlohmann::json domain() const override;
  Outcome place_order(const std::string& item, const std::string& role,
                      const std::string& client) override;
  Outcome get_order(std::int64_t id) override;
  Outcome cancel_order(std::int64_t id) override;
  Outcome list_orders(const std::string& status, int limit) override;
  Outcome report(const std::vector<Placement>& placed) override;
  Outcome speech(const std::string& text, const std::string& role,
                 const std::string& client) override;
  Outcome list_cycles(const CycleListQuery& q) override;
  Outcome get_cycle(std::int64_t id) override;
  Outcome export_run(std::int64_t id) override;
  Outcome list_help(const std::string& status) override;
  Outcome answer_help(std::int64_t id, const Term& answer) override;
  Outcome reset(const std::string& world) override;
  Outcome emergency_stop(bool engage) override;
  Outcome cancel_cycle() override;

  // Something that happened to robot `robot` outside the dialogue (its process exited, was
  // restarted): logged and pushed as a robot event. Any thread.
  void robot_notice(const std::string& robot, const std::string& what, const std::string& detail,
                    bool lost = false);

 private:
  Application(AppSettings settings, Store& store, StreamHub& hub, Metrics* metrics);
  void replace_snapshot(const std::string& robot, Snapshot s);
  // Every robot's worker listens once more (an order or a report came). Any thread.
  void poke_all();
  // A worker not in the middle of a step, for what the order path posts (an order's event,
  // its hearing); the first when every one is busy.
  RobotWorker& quiet_worker();
  // What robot `robot` knows at the start of a run: what the assistant says he placed (the
  // starting beliefs), what else the world file says it knows, and where it starts.
  WorldState initial_state(const sim::WorldSpec& spec, const RobotSlot& robot) const;
  // What the fleet believes together at the start of a run (the first robot's start).
  SharedBeliefs shared_start(const sim::WorldSpec& spec) const;
  // 409 out_of_stock when fewer than `wanted` units of `item` are left for a new order: the
  // robot believes none is in the world, or (where what is handed over leaves it) the orders
  // ahead have taken them. With order_mutex_ held.
  std::optional<Outcome> out_of_stock(const std::string& item, int wanted);
  // Records the order durably, queues it and lets the robot hear it. With order_mutex_ held.
  Outcome accept_order(const std::string& item, const std::string& role, const std::string& client);
  // The order's own event on the stream, then the order in the fleet's inboxes. Any thread.
  void hear_order(std::int64_t id, const std::string& item, const std::string& status);

  AppSettings settings_;
  Store& store_;
  StreamHub& hub_;
  Metrics* metrics_;
  Domain domain_;          // immutable after create(): read by any thread
  FactBase static_facts_;  // the domain's, built once (the world view filters the truth by them)
  nlohmann::json domain_json_;  // domain_ for the pages, built once in create()
  TaskStructure task_;          // immutable after create()
  nlohmann::json task_json_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();

  std::atomic<bool> estop_{false};

  // Each robot's snapshot, replaced after every step of its worker.
  struct RobotSnapshot {
    std::shared_ptr<const std::string> state;
    nlohmann::json where;
    nlohmann::json world;
    std::string status = "stopped";
  };
  mutable std::mutex snap_mutex_;
  std::map<std::string, RobotSnapshot> snapshots_;
  std::string latest_;  // the robot whose snapshot is the newest: its world view is the freshest
  std::int64_t run_id_ = 0;
  std::vector<std::string> names_;      // the fleet, in the configuration's order
  std::unique_ptr<OrderQueue> orders_;  // the inboxes: the orders waiting, what is in stock
  std::mutex order_mutex_;  // one order placed at a time: the robots hear them in id order

  // One per robot, in names_' order: the flag its cycle's searches read (cleared after each
  // step), and its worker (last: it runs on all of the above).
  std::vector<std::unique_ptr<std::atomic<bool>>> cancels_;
  std::unique_ptr<FleetBeliefs> beliefs_;  // a fleet's shared beliefs; null for one robot
  std::vector<std::unique_ptr<RobotWorker>> workers_;
};

}  // namespace situate::server
