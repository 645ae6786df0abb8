// The application: what create() reads and builds, the run, the worker's start and stop, the
// reads from the snapshot, the cycles and help requests in the store, the operator's controls.
// The order path (orders, reports, speech) is application_orders.cpp.
#include "server/application.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <utility>

#include "robot/sim/world.hpp"
#include "schemas/json_io.hpp"
#include "server/domain_view.hpp"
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

namespace {

// What the robot knows at the start of a run: what the assistant says he placed (the starting
// beliefs) and what else the world file says it knows.
WorldState initial_state(const sim::WorldSpec& spec) {
  WorldState initial;
  initial.report = spec.report;
  initial.facts = spec.known;
  return initial;
}

}  // namespace

Application::Application(AppSettings settings, Store& store, StreamHub& hub, Metrics* metrics)
    : settings_(std::move(settings)), store_(store), hub_(hub), metrics_(metrics) {}

void Application::replace_snapshot(Snapshot s) {
  std::lock_guard lk(snap_mutex_);
  s.state["run_id"] = run_id_;
  state_ = std::make_shared<const std::string>(dump_text(s.state));
  where_ = std::move(s.where);
  world_ = std::move(s.world);
  dm_status_ = std::move(s.status);
  orders_.believe(std::move(s.units), std::move(s.places), std::move(s.serving));
}

Result<std::unique_ptr<Application>> Application::create(AppSettings settings, Store& store,
                                                         StreamHub& hub, Metrics* metrics) {
  if (!settings.outside_robot)
    return Error{"", "", "the application needs a robot (AppSettings::outside_robot)"};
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

  auto run = store.runs().start(app->settings_.domain_path, app->settings_.world_path,
                                app->settings_.run_config);
  if (!run) return run.error();
  app->run_id_ = run->id;
  Application* a = app.get();
  app->worker_ = std::make_unique<RobotWorker>(WorkerContext{
      .settings = a->settings_,
      .domain = a->domain_,
      .task = a->task_,
      .static_facts = a->static_facts_,
      .store = a->store_,
      .hub = a->hub_,
      .metrics = a->metrics_,
      .inbox = a->orders_,
      .cancel_cycle = a->cancel_cycle_,
      .estop = a->estop_,
      .run_id =
          [a] {
            std::lock_guard lk(a->snap_mutex_);
            return a->run_id_;
          },
      .replace_snapshot = [a](Snapshot s) { a->replace_snapshot(std::move(s)); },
  });
  app->worker_->rebuild(initial_state(setup->world),
                        std::filesystem::path(app->settings_.world_path).stem().string());
  app->worker_->snapshot();
  return app;
}

Application::~Application() {
  stop();
}

void Application::start() {
  // Orders acknowledged by an earlier process and not finished: the robot takes them again.
  if (auto pending = store_.orders().pending()) {
    for (const auto& o : *pending) {
      orders_.push({o.id, o.item});
      hear_order(o.id, o.item, "");
    }
  } else {
    spdlog::error("cannot read pending orders: {}", pending.error().str());
  }
  worker_->start();
}

void Application::stop() {
  if (worker_) worker_->stop();
}

bool Application::wait_idle(std::chrono::milliseconds timeout) {
  return worker_->wait_idle(timeout);
}

// ---- Reads -------------------------------------------------------------------------------

json Application::health() const {
  const std::chrono::duration<double> up = std::chrono::steady_clock::now() - started_;
  std::lock_guard lk(snap_mutex_);
  json robot = settings_.outside_control
                   ? settings_.outside_control->info()
                   : json{{"kind", settings_.robot_kind}, {"link", "in_process"}};
  return {{"status", "ok"},
          {"version", std::string(kVersion)},
          {"robot", settings_.robot_kind},
          {"robot_detail", std::move(robot)},
          {"uptime_s", up.count()},
          {"dm_status", dm_status_},
          {"emergency_stop", estop_.load()},
          {"run_id", run_id_}};
}

std::shared_ptr<const std::string> Application::state_json() const {
  std::lock_guard lk(snap_mutex_);
  return state_;
}

json Application::task_structure() const {
  std::lock_guard lk(snap_mutex_);
  return {{"task", task_json_}, {"current", where_}};
}

json Application::world() const {
  std::lock_guard lk(snap_mutex_);
  return world_;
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
  worker_->post([request = static_cast<std::uint64_t>(rec.request_id), answer](RobotWorker& w) {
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
  auto spec = sim::load_world_file(path, domain_);
  if (!spec) return Outcome::fail(400, "bad_world", spec.error().str());
  worker_->post([this, spec = std::move(spec).value(), world, path](RobotWorker& w) mutable {
    if (auto failed = store_.orders().fail_pending("the operator reset the world to " + world)) {
      for (const auto& o : *failed)
        w.publish("order", {{"order_id", std::to_string(o.id)},
                            {"content", "request(" + o.item + ")"},
                            {"status", o.status},
                            {"reason", o.reason}});
    }
    orders_.clear();  // failed above; a new robot hears nothing of them
    auto run = store_.runs().start(settings_.domain_path, path, settings_.run_config);
    if (run) {
      std::lock_guard lk(snap_mutex_);
      run_id_ = run->id;
    } else {
      spdlog::error("cannot start a run: {}", run.error().str());
    }
    if (settings_.outside_control) settings_.outside_control->reset_world(path);
    w.rebuild(initial_state(spec), world);
    w.on_robot(
        RobotEvent{"reset(" + world + ")", FailureKind::kNone, "the world was reset to " + world});
  });
  return Outcome::ok({{"accepted", true}, {"world", world}}, 202);
}

Outcome Application::cancel_cycle() {
  const bool running = worker_->stepping();
  if (running) cancel_cycle_ = true;
  return Outcome::ok({{"running", running}}, 202);
}

void Application::robot_notice(std::string what, std::string detail, bool lost) {
  worker_->post([what = std::move(what), detail = std::move(detail), lost](RobotWorker& w) {
    w.on_robot(RobotEvent{what, lost ? FailureKind::kRobotLost : FailureKind::kNone, detail});
  });
}

Outcome Application::emergency_stop(bool engage) {
  // The robot first, from this thread: it stops by itself, whatever the worker is waiting on.
  if (settings_.outside_control) settings_.outside_control->emergency_stop(engage);
  estop_ = engage;  // at once: the worker checks it before every step
  {
    // ... and the state says so at once, not after the worker's next snapshot.
    std::lock_guard lk(snap_mutex_);
    if (state_) {
      json s = json::parse(*state_, nullptr, false);
      if (s.is_object()) {
        s["emergency_stop"] = engage;
        state_ = std::make_shared<const std::string>(dump_text(s));
      }
    }
  }
  worker_->post([engage](RobotWorker& w) {
    w.on_robot(RobotEvent{
        engage ? "emergency_stop" : "emergency_release", FailureKind::kNone,
        engage ? "the operator stopped the robot" : "the operator released the emergency stop"});
  });
  return Outcome::ok({{"emergency_stop", engage}});
}

}  // namespace situate::server
