#pragma once
// One robot's worker: its dialogue manager, stepped on a single-threaded executor of its own
// (an Asio io_context run by one thread), never on an I/O thread, so a long search never stalls
// a request. What the worker owns is touched on that thread only: commands posted from any
// thread run there between steps, and the step delay, a help request's expiry and the checks of
// an outside robot's link are timers on it, not a polling loop. After every step and command it
// leaves a Snapshot for the API's readers. One robot, one worker: a fleet is several of them.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "inference/domain.hpp"
#include "inference/state.hpp"
#include "inference/task/dialogue_manager.hpp"
#include "inference/task/event_fan_out.hpp"
#include "inference/task/inbox.hpp"
#include "inference/task/task.hpp"
#include "server/application.hpp"
#include "server/fleet_beliefs.hpp"
#include "server/help_ledger.hpp"
#include "server/metrics_observer.hpp"
#include "server/snapshot.hpp"
#include "server/stream_publisher.hpp"

namespace situate::server {

// What the worker may use of the application, and no more: its robot, the settings and what
// create() built once (read-only), the store, the hub and the metrics, the inbox it hears
// people from, the flags it reads, and where it leaves its snapshot.
struct WorkerContext {
  std::string robot;      // its name in the fleet
  RobotPort& port;        // the robot; it must outlive the worker
  OutsideRobot* control;  // what else it tells and takes (may be null)
  const AppSettings& settings;
  const Domain& domain;
  const TaskStructure& task;
  const FactBase& static_facts;
  Store& store;
  StreamHub& hub;
  Metrics* metrics;
  Inbox& inbox;
  std::atomic<bool>& cancel_cycle;  // read by the cycle's searches; cleared after each step
  const std::atomic<bool>& estop;
  std::function<std::int64_t()> run_id;
  std::function<void(Snapshot)> replace_snapshot;
  // Told each change of whether the robot can serve (its link alive or not); may be empty.
  std::function<void(bool)> available = {};
  // The fleet's shared beliefs (server/fleet_beliefs.hpp); null for a robot alone.
  FleetBeliefs* beliefs = nullptr;
  // Whether the order of this id was taken from this robot for another (failover); may be empty.
  std::function<bool(std::int64_t)> withdrawn = {};
};

class RobotWorker final {
 public:
  using Command = std::function<void(RobotWorker&)>;

  explicit RobotWorker(WorkerContext c);
  ~RobotWorker();  // stop()
  RobotWorker(const RobotWorker&) = delete;
  RobotWorker& operator=(const RobotWorker&) = delete;

  // Starts the executor's thread.
  void start();
  // Lets the current step or command finish, then ends the thread. Idempotent.
  void stop();
  // Runs `command` on the worker's thread, after what was posted before it. Any thread.
  void post(Command command);
  // Waits until nothing is posted and the dialogue manager waits or is stopped; false on
  // timeout. Any thread.
  bool wait_idle(std::chrono::milliseconds timeout);
  // A step is running now (a cancel is for it). Any thread.
  bool stepping() const { return stepping_.load(); }

  // A new dialogue manager on the robot, from what it knows at the start (a start, a reset).
  // Before start() or on the worker's thread.
  void rebuild(WorldState initial, std::string world_name);
  // Leaves a snapshot for the readers. Before start() or on the worker's thread.
  void snapshot();

  const std::string& robot() const { return ctx_.robot; }
  // The store's id of the help request this robot waits on (0: none). Worker thread.
  std::int64_t help_id() const { return help_.waiting_id(); }
  OutsideRobot* control() const { return ctx_.control; }
  // For commands, on the worker's thread.
  DialogueManager& dm() { return *dm_; }
  void publish(const char* type, nlohmann::json payload) {
    stream_.publish(type, std::move(payload));
  }
  void on_order(const OrderEvent& e) { events_.on_order(e); }
  void on_robot(const RobotEvent& e) { events_.on_robot(e); }

 private:
  void run_command(const Command& command);
  // Steps when the dialogue manager has something to do, else arms the help timer and tells
  // wait_idle() that the worker is idle.
  void schedule();
  void step();
  void arm_help_timer();
  void on_link_timer();
  // Tells every change of the outside robot's link, and of its reactive systems (what stops it
  // by itself), as a robot event. True when either changed.
  bool check_robot();
  // Nobody answered in time: the request expires (in the store first, so that an answer given
  // at the same moment either wins or is refused), and the dialogue manager gives up on what
  // needed it: the order fails with the reason and the robot serves the next one.
  void expire_help();
  void set_idle(bool idle);
  // Around every step and command: the fleet's newer beliefs adopted before, what it changed
  // in them published after (nothing for a robot alone).
  // An order withdrawn from this robot while it waits for help about it (it was lost): it
  // gives the order up, the help request expires, and it goes back to its task.
  void let_go_of_withdrawn();
  void adopt_shared();
  void publish_shared();

  WorkerContext ctx_;
  HelpLedger help_;
  StreamPublisher stream_;
  std::optional<MetricsObserver> metrics_;
  EventFanOut events_;  // every observer of the dialogue manager's events
  // What the dialogue manager speaks to: events_, but what it says of an order withdrawn from
  // it (failover) is a robot event, not the order's news.
  class OrderGuard final : public EventSink {
   public:
    explicit OrderGuard(RobotWorker& w) : w_(w) {}
    void on_situation(const SituationEvent& e) override { w_.events_.on_situation(e); }
    void on_emotion(const EmotionChange& e) override { w_.events_.on_emotion(e); }
    void on_cycle(const CycleEvent& e) override { w_.events_.on_cycle(e); }
    void on_help(const HelpEvent& e) override { w_.events_.on_help(e); }
    void on_robot(const RobotEvent& e) override { w_.events_.on_robot(e); }
    void on_order(const OrderEvent& e) override;

   private:
    RobotWorker& w_;
  };
  OrderGuard guard_{*this};
  std::unique_ptr<DialogueManager> dm_;
  std::string world_name_;
  std::string link_;          // the outside robot's link as last seen: alive, lost, never_seen
  std::string reactive_;      // its reactive systems as last seen: "", emergency_stop, obstacle
  bool poke_ = false;         // something changed: step once even though the dialogue manager waits
  bool broken_ = false;       // the dialogue manager threw; no further steps until a reset
  bool step_queued_ = false;  // a step is posted, or the step delay runs
  std::atomic<bool> stepping_{false};
  std::uint64_t beliefs_seen_ = 0;       // the fleet's beliefs' version last adopted
  std::optional<SharedBeliefs> before_;  // the shared part as the step found it

  struct Executor;  // the io_context, its timers and its thread (robot_worker.cpp)
  std::unique_ptr<Executor> exec_;

  // Idle as wait_idle() sees it.
  mutable std::mutex idle_mutex_;
  std::condition_variable idle_cv_;
  int posted_ = 0;  // commands posted and not yet run
  bool idle_ = true;
  bool stopping_ = false;
};

}  // namespace situate::server
