// The application: what create() reads and builds, the run, the worker's start and stop, the
// reads from the snapshot, the cycles and help requests in the store, the operator's controls.
// The order path (orders, reports, speech) is application_orders.cpp.
#include "server/application.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <utility>

#include "inference/task/beliefs.hpp"
#include "robot/sim/world.hpp"
#include "schemas/json_io.hpp"
#include "server/domain_view.hpp"
#include "server/fleet_beliefs.hpp"
#include "server/metrics.hpp"
#include "server/robot_worker.hpp"
#include "server/setup.hpp"
#include "server/snapshot.hpp"
#include "server/store_failure.hpp"
#include "server/version.hpp"
#include "storage/event_json.hpp"
#include "storage/store.hpp"

namespace situate::server {

using nlohmann::json;

Application::Application(AppSettings settings, Store& store, StreamHub& hub, Metrics* metrics)
    : settings_(std::move(settings)), store_(store), hub_(hub), metrics_(metrics) {}

void Application::replace_snapshot(const std::string& robot, Snapshot s) {
  std::lock_guard lk(snap_mutex_);
  s.state["run_id"] = run_id_;
  RobotSnapshot& mine = snapshots_[robot];
  latest_ = robot;
  mine.state = std::make_shared<const std::string>(dump_text(s.state));
  mine.where = std::move(s.where);
  mine.world = std::move(s.world);
  mine.status = std::move(s.status);
  orders_->believe(robot, std::move(s.units), std::move(s.places), std::move(s.serving));
}

Result<std::unique_ptr<Application>> Application::create(AppSettings settings, Store& store,
                                                         StreamHub& hub, Metrics* metrics) {
  if (settings.robots.empty() && settings.outside_robot)
    settings.robots.push_back(
        {kDefaultRobot, settings.outside_robot, settings.outside_control, ""});
  if (settings.robots.empty())
    return Error{"", "", "the application needs a robot (AppSettings::robots)"};
  for (const auto& r : settings.robots)
    if (!r.port) return Error{"", "", "robot '" + r.name + "' has no port"};
  std::unique_ptr<Application> app(new Application(std::move(settings), store, hub, metrics));
  Result<Setup> setup = app->settings_.setup
                            ? Result<Setup>(std::move(*app->settings_.setup))
                            : load_setup(app->settings_.domain_path, app->settings_.task_path,
                                         app->settings_.world_path);
  app->settings_.setup.reset();
  if (!setup) return setup.error();
  app->domain_ = std::move(setup->domain);
  app->domain_json_ = domain_view(app->domain_);
  app->static_facts_ = app->domain_.static_facts();
  app->task_ = std::move(setup->task);
  app->task_json_ = std::move(setup->task_json);
  for (std::size_t i = 0; i < app->settings_.robots.size(); ++i) {
    const RobotSlot& r = app->settings_.robots[i];
    if (!r.at.empty() && !app->domain_.location(r.at))
      return Error{"", "/robots/" + std::to_string(i) + "/at",
                   "robot '" + r.name + "': unknown location '" + r.at + "'"};
    app->names_.push_back(r.name);
  }
  app->orders_ = std::make_unique<OrderQueue>(app->domain_, app->names_);
  if (app->names_.size() > 1)
    app->beliefs_ = std::make_unique<FleetBeliefs>(app->shared_start(setup->world));

  auto run = store.runs().start(app->settings_.domain_path, app->settings_.world_path,
                                app->settings_.run_config);
  if (!run) return run.error();
  app->run_id_ = run->id;
  Application* a = app.get();
  for (const RobotSlot& r : a->settings_.robots) {
    a->cancels_.push_back(std::make_unique<std::atomic<bool>>(false));
    auto worker = std::make_unique<RobotWorker>(WorkerContext{
        .robot = r.name,
        .port = *r.port,
        .control = r.control,
        .settings = a->settings_,
        .domain = a->domain_,
        .task = a->task_,
        .static_facts = a->static_facts_,
        .store = a->store_,
        .hub = a->hub_,
        .metrics = a->metrics_,
        .inbox = a->orders_->inbox(r.name),
        .cancel_cycle = *a->cancels_.back(),
        .estop = a->estop_,
        .run_id =
            [a] {
              std::lock_guard lk(a->snap_mutex_);
              return a->run_id_;
            },
        .replace_snapshot =
            [a, name = r.name](Snapshot s) { a->replace_snapshot(name, std::move(s)); },
        .available =
            [a, name = r.name](bool can) {
              a->orders_->set_available(name, can);
              // Failover: a robot lost gives its order back; another robot free takes it.
              if (!can)
                if (const auto id = a->orders_->requeue(name)) {
                  spdlog::warn("robot {} lost: order {} goes back to the queue", name, *id);
                  a->poke_all();
                }
              if (can) a->poke_all();  // back: the orders that waited for it may be taken
            },
        .beliefs = a->beliefs_.get(),
        .withdrawn = [a,
                      name = r.name](std::int64_t id) { return a->orders_->withdrawn(name, id); },
    });
    worker->rebuild(a->initial_state(setup->world, r),
                    std::filesystem::path(a->settings_.world_path).stem().string());
    worker->snapshot();
    a->workers_.push_back(std::move(worker));
  }
  return app;
}

SharedBeliefs Application::shared_start(const sim::WorldSpec& spec) const {
  return shared_part(Beliefs(domain_, initial_state(spec, settings_.robots.front())).state());
}

WorldState Application::initial_state(const sim::WorldSpec& spec, const RobotSlot& robot) const {
  WorldState initial;
  initial.report = spec.report;
  initial.facts = spec.known;
  // Where the robot starts, as far as its beliefs go (its own report of itself wins).
  if (!robot.at.empty())
    initial.robot_at = robot.at;
  else if (const auto it = spec.robots_at.find(robot.name); it != spec.robots_at.end())
    initial.robot_at = it->second;
  return initial;
}

Application::~Application() {
  stop();
}

void Application::start() {
  // Orders acknowledged by an earlier process and not finished: the fleet takes them again.
  if (auto pending = store_.orders().pending()) {
    for (const auto& o : *pending) {
      orders_->push({o.id, o.item});
      hear_order(o.id, o.item, "");
    }
  } else {
    spdlog::error("cannot read pending orders: {}", pending.error().str());
  }
  for (auto& w : workers_) w->start();
}

void Application::stop() {
  for (auto& w : workers_) w->stop();
}

bool Application::wait_idle(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  // Idle together: a robot that goes idle may still poke another (an order it left).
  for (int round = 0; round < 2; ++round)
    for (auto& w : workers_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !w->wait_idle(left)) return false;
    }
  return true;
}

void Application::poke_all() {
  for (auto& w : workers_) w->post([](RobotWorker&) {});
}

// ---- Reads -------------------------------------------------------------------------------

json Application::health() const {
  const std::chrono::duration<double> up = std::chrono::steady_clock::now() - started_;
  const RobotSlot& first = settings_.robots.front();
  json robot = first.control ? first.control->info()
                             : json{{"kind", settings_.robot_kind}, {"link", "in_process"}};
  std::lock_guard lk(snap_mutex_);
  const auto it = snapshots_.find(first.name);
  return {{"status", "ok"},
          {"version", std::string(kVersion)},
          {"robot", settings_.robot_kind},
          {"robot_detail", std::move(robot)},
          {"robots", names_.size()},
          {"uptime_s", up.count()},
          {"dm_status", it == snapshots_.end() ? "stopped" : it->second.status},
          {"emergency_stop", estop_.load()},
          {"run_id", run_id_}};
}

std::shared_ptr<const std::string> Application::state_json() const {
  return state_json(names_.front());
}

std::shared_ptr<const std::string> Application::state_json(const std::string& robot) const {
  std::lock_guard lk(snap_mutex_);
  const auto it = snapshots_.find(robot);
  return it == snapshots_.end() ? nullptr : it->second.state;
}

json Application::robots() const {
  json list = json::array();
  std::lock_guard lk(snap_mutex_);
  for (const auto& name : names_) {
    const auto it = snapshots_.find(name);
    if (it == snapshots_.end() || !it->second.state) continue;
    const json s = json::parse(*it->second.state, nullptr, false);
    if (!s.is_object()) continue;
    const json& r = s.value("robot", json::object());
    const json& where = it->second.where;
    json plan = where.value("plan", json::array());
    list.push_back(
        {{"name", name},
         {"at", r.value("at", json())},
         {"holding", r.value("holding", json::object())},
         {"link", r.value("link", json())},
         {"alive", r.value("link", "") == "alive" || r.value("link", "") == "in_process"},
         {"emotion", s.value("emotion", json())},
         {"status", it->second.status},
         {"situation", where.value("situation", json())},
         {"order", orders_->serving_order(name)},
         {"plan", std::move(plan)},
         {"plan_step", where.value("plan_step", 0)}});
  }
  return {{"robots", std::move(list)}};
}

json Application::task_structure() const {
  std::lock_guard lk(snap_mutex_);
  const auto it = snapshots_.find(names_.front());
  return {{"task", task_json_}, {"current", it == snapshots_.end() ? json() : it->second.where}};
}

json Application::world() const {
  std::lock_guard lk(snap_mutex_);
  const auto it = snapshots_.find(latest_);
  return it == snapshots_.end() ? json::object() : it->second.world;
}

json Application::domain() const {
  return domain_json_;
}  // immutable: no lock

// ---- Cycles and help ------------------------------------------------------------------------

Outcome Application::list_cycles(const CycleListQuery& q) {
  CycleQuery sq;
  sq.run_id = q.run_id;
  sq.before_id = q.before_id;
  sq.limit = q.limit;
  auto c = store_.log().list_cycles(sq);
  if (!c) return store_failure(c.error());
  json list = json::array();
  for (const auto& r : *c) list.push_back(to_json(r));
  return Outcome::ok({{"cycles", list}});
}

Outcome Application::get_cycle(std::int64_t id) {
  auto c = store_.log().get_cycle(id);
  if (!c) return store_failure(c.error());
  if (!*c) return Outcome::fail(404, "not_found", "no cycle " + std::to_string(id));
  return Outcome::ok(to_json(**c));
}

Outcome Application::export_run(std::int64_t id) {
  auto run = store_.runs().get(id);
  if (!run) return store_failure(run.error());
  if (!*run) return Outcome::fail(404, "not_found", "no run " + std::to_string(id));
  auto j = store_.runs().export_run(id);
  if (!j) return store_failure(j.error());
  return Outcome::ok(std::move(j).value());
}

Outcome Application::list_help(const std::string& status) {
  auto h = store_.help().list({.status = status});
  if (!h) return store_failure(h.error());
  json list = json::array();
  const std::int64_t now = now_ms();
  for (const auto& r : *h) {
    json x = to_json(r);
    // How long it waited (waits): the dashboard shows it; and, while it waits, when it expires.
    x["waited_s"] = static_cast<double>(r.answered_ms.value_or(now) - r.created_ms) / 1000.0;
    if (r.status == "pending" && settings_.help_timeout_s > 0)
      x["expires_in_s"] = std::max(0.0, settings_.help_timeout_s - x["waited_s"].get<double>());
    list.push_back(std::move(x));
  }
  return Outcome::ok({{"help", list}, {"timeout_s", settings_.help_timeout_s}});
}

Outcome Application::answer_help(std::int64_t id, const Term& answer) {
  auto h = store_.help().get(id);
  if (!h) return store_failure(h.error());
  if (!*h) return Outcome::fail(404, "not_found", "no help request " + std::to_string(id));
  const HelpRecord rec = **h;
  if (rec.status == "expired")
    return Outcome::fail(409, "expired",
                         "help request " + std::to_string(id) +
                             " expired: nobody answered it within " +
                             std::to_string(settings_.help_timeout_s) +
                             " s, so the robot gave up on it and went on with its task");
  if (rec.status != "pending")
    return Outcome::fail(409, "conflict",
                         "help request " + std::to_string(id) + " is " + rec.status);
  {
    std::lock_guard lk(snap_mutex_);
    if (rec.run_id != run_id_)
      return Outcome::fail(409, "conflict",
                           "help request " + std::to_string(id) + " belongs to an earlier run");
  }
  auto done = store_.help().answer(id, answer.str());
  if (!done) return Outcome::fail(409, "conflict", done.error().str());
  // The robot whose help request it is: the one whose ledger holds its id.
  for (auto& worker : workers_)
    worker->post(
        [id, request = static_cast<std::uint64_t>(rec.request_id), answer](RobotWorker& w) {
          if (w.help_id() != id) return;
          if (auto r = w.dm().answer_help(request, answer); !r)
            spdlog::warn("the dialogue manager refused the answer: {}", r.error().str());
        });
  return Outcome::ok(to_json(*done));
}

// ---- Operator controls -----------------------------------------------------------------------

Outcome Application::reset(const std::string& world) {
  const std::string path =
      (std::filesystem::path(settings_.worlds_dir) / (world + ".json")).string();
  if (!std::filesystem::exists(path))
    return Outcome::fail(404, "not_found", "no world '" + world + "' in " + settings_.worlds_dir);
  auto loaded = sim::load_world_file(path, domain_);
  if (!loaded) return Outcome::fail(400, "bad_world", loaded.error().str());
  const sim::WorldSpec spec = std::move(loaded).value();
  // Once for the fleet, on the first robot's worker: the orders failed, a new run; then every
  // robot's world reset and its dialogue manager made anew.
  workers_.front()->post([this, spec, world, path](RobotWorker& w) {
    if (auto failed = store_.orders().fail_pending("the operator reset the world to " + world)) {
      for (const auto& o : *failed)
        w.publish("order", {{"order_id", std::to_string(o.id)},
                            {"content", "request(" + o.item + ")"},
                            {"status", o.status},
                            {"reason", o.reason}});
    }
    orders_->clear();  // failed above; a new robot hears nothing of them
    if (beliefs_) beliefs_->reset(shared_start(spec));
    auto run = store_.runs().start(settings_.domain_path, path, settings_.run_config);
    if (run) {
      std::lock_guard lk(snap_mutex_);
      run_id_ = run->id;
    } else {
      spdlog::error("cannot start a run: {}", run.error().str());
    }
  });
  for (std::size_t i = 0; i < workers_.size(); ++i)
    workers_[i]->post([this, spec, world, path, i](RobotWorker& w) {
      if (w.control()) w.control()->reset_world(path);
      w.rebuild(initial_state(spec, settings_.robots[i]), world);
      w.on_robot(RobotEvent{"reset(" + world + ")", FailureKind::kNone,
                            "the world was reset to " + world});
    });
  return Outcome::ok({{"accepted", true}, {"world", world}}, 202);
}

Outcome Application::cancel_cycle() {
  bool running = false;
  for (std::size_t i = 0; i < workers_.size(); ++i)
    if (workers_[i]->stepping()) {
      *cancels_[i] = true;
      running = true;
    }
  return Outcome::ok({{"running", running}}, 202);
}

void Application::robot_notice(const std::string& robot, const std::string& what,
                               const std::string& detail, bool lost) {
  for (auto& worker : workers_)
    if (worker->robot() == robot)
      worker->post([what, detail, lost](RobotWorker& w) {
        w.on_robot(RobotEvent{what, lost ? FailureKind::kRobotLost : FailureKind::kNone, detail});
      });
}

Outcome Application::emergency_stop(bool engage) {
  // The robots first, from this thread: each stops by itself, whatever its worker waits on.
  for (const RobotSlot& r : settings_.robots)
    if (r.control) r.control->emergency_stop(engage);
  estop_ = engage;  // at once: the workers check it before every step
  {
    // ... and the state says so at once, not after the workers' next snapshots.
    std::lock_guard lk(snap_mutex_);
    for (auto& [name, snap] : snapshots_) {
      if (!snap.state) continue;
      json s = json::parse(*snap.state, nullptr, false);
      if (s.is_object()) {
        s["emergency_stop"] = engage;
        snap.state = std::make_shared<const std::string>(dump_text(s));
      }
    }
  }
  for (auto& worker : workers_)
    worker->post([engage](RobotWorker& w) {
      w.on_robot(RobotEvent{
          engage ? "emergency_stop" : "emergency_release", FailureKind::kNone,
          engage ? "the operator stopped the robot" : "the operator released the emergency stop"});
    });
  return Outcome::ok({{"emergency_stop", engage}});
}

}  // namespace situate::server
