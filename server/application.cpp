#include "server/application.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <utility>

#include "inference/stock.hpp"
#include "inference/task/dialogue_manager.hpp"
#include "inference/task/event_fan_out.hpp"
#include "robot/interpretation.hpp"
#include "robot/sim/world.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/json_io.hpp"
#include "schemas/state_io.hpp"
#include "schemas/task_io.hpp"
#include "server/domain_view.hpp"
#include "server/listening_robot.hpp"
#include "server/metrics.hpp"
#include "server/metrics_observer.hpp"
#include "server/setup.hpp"
#include "server/stream_hub.hpp"
#include "server/stream_publisher.hpp"
#include "server/version.hpp"
#include "storage/event_json.hpp"
#include "storage/store.hpp"

namespace situate::server {

using nlohmann::json;

namespace {

json where_to_json(const WhereReport& w) {
  return {{"status", to_string(w.status)},
          {"mode", w.mode},
          {"task", w.task},
          {"situation", w.situation},
          {"kind", to_string(w.kind)},
          {"stack", w.stack},
          {"reason", w.reason},
          {"cycle", w.cycle},
          {"plan_step", w.plan_step},
          {"plan", w.plan}};
}

// How often an idle worker looks at an outside robot's link (well inside the robot's own
// lost bound of 1.05 s, robot/dds/core/dds_robot.hpp).
constexpr std::chrono::milliseconds kLinkPoll{100};

// A request the store could not serve: 503 to the client, and a line in the server's log (the
// same message at most every 10 s, so a full disk under load does not flood the journal).
Outcome store_failure(const Error& e) {
  static std::mutex mutex;
  static std::string last;
  static std::chrono::steady_clock::time_point logged;
  const std::string message = "storage: " + e.str();
  {
    std::lock_guard lk(mutex);
    const auto now = std::chrono::steady_clock::now();
    if (message != last || now - logged >= std::chrono::seconds(10)) {
      spdlog::warn("a request failed with 503: {}", message);
      last = message;
      logged = now;
    }
  }
  return Outcome::fail(503, "unavailable", message);
}

}  // namespace

// The help request waiting for an answer, as the worker keeps it: written to the store the
// moment it is raised (an operator answers it by that id, so the stream's event carries it, as
// an order is written before its 202), and since when it waits.
struct HelpLedger final : EventObserver {
  explicit HelpLedger(HelpRepository& r) : requests(r) {}

  void on_help(const HelpEvent& e) override {
    stored.reset();
    if (auto id = requests.record(e))
      stored = *id;
    else
      store_failure(id.error());  // logged; the stream still tells the operator, without an id
    if (!e.answered) {
      since = std::chrono::steady_clock::now();
      store_id = stored.value_or(0);
    } else {
      since.reset();
    }
  }

  HelpRepository& requests;
  std::optional<std::int64_t> stored;  // the store's id of the request last told, if written
  std::optional<std::chrono::steady_clock::time_point> since;  // none: no request waits
  std::int64_t store_id = 0;                                   // of the one that waits
};

// What the worker may use of the application, and no more: the settings and what create()
// built once (read-only), the store, the hub and the metrics, the flags it reads, the admission
// of what the robot hears, and the snapshot it leaves after every step.
struct Application::WorkerContext {
  const AppSettings& settings;
  const Domain& domain;
  const TaskStructure& task;
  const FactBase& static_facts;
  Store& store;
  StreamHub& hub;
  Metrics* metrics;
  std::atomic<bool>& cancel_cycle;
  const std::atomic<bool>& estop;
  std::function<bool(const InputEvent&)> admit;
  std::function<std::int64_t()> run_id;
  std::function<void(Snapshot)> replace_snapshot;
};

// The worker thread's own state: only the worker touches it (commands run there too).
struct Application::Worker final {
  explicit Worker(WorkerContext c)
      : ctx(std::move(c)),
        help(ctx.store.help()),
        stream(ctx.hub, ctx.metrics, ctx.run_id, [this](const HelpEvent& e, json& payload) {
          if (help.stored) payload["help_id"] = *help.stored;
          if (!e.answered && ctx.settings.help_timeout_s > 0)
            payload["timeout_s"] = ctx.settings.help_timeout_s;
        }) {
    // The dialogue manager's events, to each observer in this order: the help request's record
    // first (the stream's event carries its id), then the event log, the stream, the metrics.
    events.attach(help);
    events.attach(ctx.store);
    events.attach(stream);
    if (ctx.metrics) {
      metrics.emplace(*ctx.metrics);
      events.attach(*metrics);
    }
  }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  WorkerContext ctx;
  HelpLedger help;
  StreamPublisher stream;
  std::optional<MetricsObserver> metrics;
  EventFanOut events;  // the one sink the dialogue manager speaks to
  std::unique_ptr<sim::SimWorld> world;
  std::unique_ptr<ListeningRobot> robot;  // the world, plus what came in through the API
  std::unique_ptr<DialogueManager> dm;
  std::string world_name;
  std::string link;      // the outside robot's link as last seen: alive, lost, never_seen
  std::string reactive;  // its reactive systems as last seen: "", emergency_stop, obstacle
  bool poke = false;     // something changed: step once even though the dialogue manager waits
  bool broken = false;   // the dialogue manager threw; no further steps until a reset

  void rebuild(sim::WorldSpec spec, std::string name) {
    dm.reset();  // it refers to the robot, which refers to the world
    robot.reset();
    WorldState initial;
    initial.report = spec.report;  // what the assistant says he placed: the starting beliefs
    initial.facts = spec.known;    // and what else the robot knows at the start
    if (ctx.settings.outside_robot) {
      world.reset();
      robot = std::make_unique<ListeningRobot>(*ctx.settings.outside_robot, ctx.admit);
    } else {
      world = std::make_unique<sim::SimWorld>(ctx.domain, std::move(spec));
      robot = std::make_unique<ListeningRobot>(*world, ctx.admit);
    }
    world_name = std::move(name);
    broken = false;
    help.since.reset();
    DialogueOptions options;
    options.cycle.stop.cancel = &ctx.cancel_cycle;
    options.cycle.planning.algorithm = ctx.settings.planning_algorithm;
    if (ctx.settings.cycle_deadline_ms > 0)
      options.cycle_budget = std::chrono::milliseconds(ctx.settings.cycle_deadline_ms);
    dm = std::make_unique<DialogueManager>(ctx.domain, ctx.task, *robot, events, std::move(initial),
                                           options);
  }

  // Events the application tells besides the dialogue manager's.
  void publish(const char* type, json payload) { stream.publish(type, std::move(payload)); }
  void on_order(const OrderEvent& e) { events.on_order(e); }
  void on_robot(const RobotEvent& e) { events.on_robot(e); }

  // Tells every change of the outside robot's link, and of its reactive systems (what stops it
  // by itself), as a robot event. True when either changed.
  bool check_robot() {
    OutsideRobot* o = ctx.settings.outside_control;
    if (!o) return false;
    bool changed = false;
    if (std::string r = o->reactive(); r != reactive) {
      const std::string was = std::exchange(reactive, r);
      on_robot(RobotEvent{"reactive", FailureKind::kNone,
                          r.empty() ? "the robot's " + was + " is over: it may move again"
                                    : "the robot's reactive systems hold it: " + r});
      changed = true;
    }
    std::string now = o->link();
    if (now == link) return changed;
    const std::string was = std::exchange(link, now);
    if (was.empty() && now == "alive") return true;  // as it should be from the start
    // A lost link says how long ago the last heartbeat came: the event log then tells how soon
    // after it the robot was seen lost, afraid and asking for help
    // (tests/api/frozen_robot_test.py).
    std::string since;
    if (now != "alive")
      if (const auto ms = o->silence_ms())
        since = " (the last heartbeat " + std::to_string(*ms) + " ms before)";
    on_robot(RobotEvent{
        "link", now == "alive" ? FailureKind::kNone : FailureKind::kRobotLost,
        "robot link: " + (was.empty() ? std::string("unknown") : was) + " -> " + now + since});
    return true;
  }

  // When the help request waiting now expires (none: no request, or no timeout).
  std::optional<std::chrono::steady_clock::time_point> help_deadline() const {
    if (!help.since || ctx.settings.help_timeout_s <= 0) return std::nullopt;
    return *help.since + std::chrono::seconds(ctx.settings.help_timeout_s);
  }

  // Nobody answered in time: the request expires (in the store first, so that an answer given
  // at the same moment either wins or is refused), and the dialogue manager gives up on what
  // needed it: the order fails with the reason and the robot serves the next one.
  void expire_help() {
    help.since.reset();
    if (help.store_id > 0) {
      auto expired = ctx.store.help().expire(help.store_id);
      if (!expired) {
        store_failure(expired.error());
      } else if (!*expired) {
        return;  // answered just now: the answer's command is on its way
      }
    }
    const std::string reason = "help request " + std::to_string(help.store_id) +
                               " was not answered within " +
                               std::to_string(ctx.settings.help_timeout_s) + " s";
    if (const auto pending = dm->pending_help())
      if (auto r = dm->expire_help(pending->id, reason); !r)
        spdlog::error("the help request could not expire: {}", r.error().str());
    poke = true;
  }

  // A simulator's true facts as the world view shows them: those that are not the domain's own
  // static ones (the static ones it no longer holds are missing from `facts`).
  json true_facts(const std::vector<Term>& facts) const {
    json out = json::array();
    for (const auto& f : facts)
      if (!ctx.static_facts.contains(f)) out.push_back(f.str());
    return out;
  }

  void snapshot() {
    json s = json::object();
    json w = json::object();
    json where = json::object();
    std::string status = "stopped";
    if (dm) {
      const WorldState& st = dm->state();
      s = state_to_json(st);
      if (!s.contains("beliefs")) s["beliefs"] = s["report"];  // none of its own: the report
      const WhereReport wr = dm->where();
      where = where_to_json(wr);
      status = broken ? "error" : to_string(dm->status());
      s["status"] = status;
      s["situation"] = where;
      s["emotion"] = {{"emotion", to_string(wr.emotion)}, {"intensity", wr.intensity}};
      if (const auto h = dm->pending_help())
        s["help"] = {{"request_id", h->id},
                     {"task", h->task},
                     {"situation", h->situation},
                     {"question", h->question.str()},
                     {"reason", h->reason}};
      else
        s["help"] = nullptr;
      s["steps"] = dm->steps();
      s["cycles"] = dm->total_cycles();
      s["error"] = dm->error();
      s["robot"]["kind"] = ctx.settings.robot_kind;
      s["robot"]["link"] = link.empty() ? "in_process" : link;
      s["robot"]["reactive"] = reactive;
      s["world"] = world_name;

      w = {{"believed", s["beliefs"]}, {"observed", s["observations"]}, {"world", world_name}};
      json believed_facts = json::array();
      for (const auto& f : st.facts) believed_facts.push_back(f.str());
      w["believed_facts"] = std::move(believed_facts);
      if (world) {  // the simulated world in process: its truth is known
        w["true_facts"] = true_facts(world->facts());
        json truth = json::object();
        for (const auto& l : ctx.domain.locations) truth[l.id] = world->contents(l.id);
        json holding = json::object();
        for (const auto& [arm, item] : world->holding()) holding[arm] = item;
        w["true"] = truth;
        w["handed_over"] = world->handed_over();
        w["robot_at"] = world->robot_at();
        w["holding"] = holding;
      } else if (auto truth = ctx.settings.outside_control ? ctx.settings.outside_control->truth()
                                                           : std::nullopt) {
        w["true"] = std::move(*truth);  // a simulator over DDS tells its truth
        if (auto facts = ctx.settings.outside_control->truth_facts())
          w["true_facts"] = true_facts(*facts);
        if (auto handed = ctx.settings.outside_control->truth_handed_over())
          w["handed_over"] = std::move(*handed);
        w["robot_at"] = st.robot_at;
        w["holding"] = s["robot"]["holding"];
      } else {
        w["true"] = nullptr;
        w["robot_at"] = st.robot_at;
        w["holding"] = s["robot"]["holding"];
      }
    }
    std::map<std::string, int> units;
    std::map<std::string, std::string> places;
    std::optional<OrderQueue::Order> serving;
    if (dm) {
      const WorldState& st = dm->state();
      units = units_in_stock(ctx.domain, st);
      for (const auto& p : believed(st))
        if (!ctx.domain.is_handover(p.location)) places.emplace(product_of(p.item), p.location);
      for (const auto& [arm, item] : st.holding)
        places.emplace(product_of(item), ctx.domain.robot.home);
      const InputEvent& o = dm->current_order();
      if (const auto id = o.order_id.number(); id && !o.content.args.empty())
        serving = OrderQueue::Order{*id, o.content.args[0].str()};
    }
    s["emergency_stop"] = ctx.estop.load();
    if (ctx.metrics) {
      const WriterStats ws = ctx.store.writer_stats();
      ctx.metrics->set_store_queue(ws.queued, ws.dropped);
    }
    ctx.replace_snapshot(Snapshot{std::move(s), std::move(where), std::move(w), std::move(status),
                                  std::move(units), std::move(places), std::move(serving)});
  }
};

Application::Application(AppSettings settings, Store& store, StreamHub& hub, Metrics* metrics)
    : settings_(std::move(settings)), store_(store), hub_(hub), metrics_(metrics) {}

Application::WorkerContext Application::worker_context() {
  return WorkerContext{
      .settings = settings_,
      .domain = domain_,
      .task = task_,
      .static_facts = static_facts_,
      .store = store_,
      .hub = hub_,
      .metrics = metrics_,
      .cancel_cycle = cancel_cycle_,
      .estop = estop_,
      .admit = [this](const InputEvent& e) { return admit(e); },
      .run_id =
          [this] {
            std::lock_guard lk(snap_mutex_);
            return run_id_;
          },
      .replace_snapshot = [this](Snapshot s) { replace_snapshot(std::move(s)); },
  };
}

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
  auto world = std::move(setup->world);

  auto run = store.runs().start(app->settings_.domain_path, app->settings_.world_path,
                                app->settings_.run_config);
  if (!run) return run.error();
  app->run_id_ = run->id;
  app->worker_ = std::make_unique<Worker>(app->worker_context());
  app->worker_->rebuild(std::move(world),
                        std::filesystem::path(app->settings_.world_path).stem().string());
  app->worker_->snapshot();
  return app;
}

Application::~Application() {
  stop();
}

void Application::start() {
  if (thread_.joinable()) return;
  // Orders acknowledged by an earlier process and not finished: the robot takes them again.
  if (auto pending = store_.orders().pending()) {
    for (const auto& o : *pending) {
      orders_.push({o.id, o.item});
      post([item = o.item, id = o.id](Worker& w) {
        w.robot->hear({Term("request", {Term(item)}), OrderId::stored(id)});
      });
    }
  } else {
    spdlog::error("cannot read pending orders: {}", pending.error().str());
  }
  thread_ = std::thread([this] { run_worker(); });
}

void Application::stop() {
  {
    std::lock_guard lk(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool Application::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock lk(mutex_);
  return idle_cv_.wait_for(lk, timeout, [&] { return (!busy_ && commands_.empty()) || stopping_; });
}

void Application::post(std::function<void(Worker&)> command) {
  {
    std::lock_guard lk(mutex_);
    commands_.push_back(std::move(command));
    busy_ = true;
  }
  cv_.notify_all();
}

void Application::run_worker() {
  Worker& w = *worker_;
  std::unique_lock lk(mutex_);
  for (;;) {
    while (!commands_.empty() && !stopping_) {
      auto c = std::move(commands_.front());
      commands_.pop_front();
      busy_ = true;
      lk.unlock();
      w.check_robot();
      try {
        c(w);
      } catch (const std::exception& e) {
        spdlog::error("command failed: {}", e.what());
      }
      w.poke = true;
      w.snapshot();
      lk.lock();
    }
    if (stopping_) break;
    if (const auto due = w.help_deadline(); due && std::chrono::steady_clock::now() >= *due) {
      busy_ = true;
      lk.unlock();
      w.expire_help();
      w.snapshot();
      lk.lock();
      continue;
    }
    bool stepped = false;
    if (!estop_ && w.dm && !w.broken) {
      const DmStatus before = w.dm->status();
      const bool waiting =
          before == DmStatus::kWaitingForInput || before == DmStatus::kWaitingForHelp;
      if (before == DmStatus::kRunning || (waiting && w.poke)) {
        busy_ = true;
        lk.unlock();
        w.poke = false;
        w.check_robot();
        stepping_ = true;
        try {
          const DmStatus after = w.dm->step();
          // Running into "waiting for input": more input may already be queued; listen once more.
          if (before == DmStatus::kRunning && after == DmStatus::kWaitingForInput) w.poke = true;
        } catch (const std::exception& e) {
          w.broken = true;
          spdlog::critical("the dialogue manager failed: {}", e.what());
        }
        stepping_ = false;
        cancel_cycle_ = false;  // a cancel is for the step that was running
        w.check_robot();        // a step that found the robot lost shows it in the same snapshot
        w.snapshot();
        lk.lock();
        stepped = true;
        if (settings_.step_delay_ms > 0)
          cv_.wait_for(lk, std::chrono::milliseconds(settings_.step_delay_ms),
                       [&] { return stopping_; });
      }
    }
    if (!stepped && commands_.empty()) {
      busy_ = false;
      idle_cv_.notify_all();
      const auto help_due = w.help_deadline();
      if (!settings_.outside_control && !help_due) {
        cv_.wait(lk, [&] { return stopping_ || !commands_.empty(); });
      } else if (!settings_.outside_control) {
        cv_.wait_until(lk, *help_due, [&] { return stopping_ || !commands_.empty(); });
      } else if (!cv_.wait_for(lk, kLinkPoll, [&] { return stopping_ || !commands_.empty(); })) {
        lk.unlock();  // an outside robot may come and go, or be moved, while nothing else happens
        bool changed = w.check_robot();
        if (w.dm && !w.broken && w.dm->notice_robot()) changed = true;
        if (changed) w.snapshot();
        lk.lock();
      }
    }
  }
  busy_ = false;
  idle_cv_.notify_all();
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

// ---- Orders and reports ---------------------------------------------------------------------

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
  const std::string why = orders_.out_of_stock(item, wanted);
  if (why.empty()) return std::nullopt;
  if (metrics_) metrics_->on_order("out_of_stock");
  return Outcome::fail(409, "out_of_stock", "sorry, " + item + " is out of stock: " + why, "/item");
}

Outcome Application::accept_order(const std::string& item, const std::string& role,
                                  const std::string& client) {
  auto o = store_.orders().create(item, role, client);
  if (!o) return store_failure(o.error());
  const OrderRecord rec = *o;  // committed: only now may we acknowledge it
  json out = to_json(rec);
  orders_.push({rec.id, rec.item});
  out["queue"] = orders_.place(rec.id);
  post([rec](Worker& w) {
    w.publish("order", {{"order_id", std::to_string(rec.id)},
                        {"content", "request(" + rec.item + ")"},
                        {"status", rec.status}});
    w.robot->hear({Term("request", {Term(rec.item)}), OrderId::stored(rec.id)});
  });
  if (metrics_) metrics_->on_order(rec.status);
  return Outcome::ok(std::move(out), 202);
}

bool Application::admit(const InputEvent& e) {
  const auto id = e.order_id.number();
  if (!id) return true;       // an assistant's report, not an order
  return orders_.admit(*id);  // false: cancelled while it waited
}

Outcome Application::get_order(std::int64_t id) {
  auto o = store_.orders().get(id);
  if (!o) return store_failure(o.error());
  if (!*o) return Outcome::fail(404, "not_found", "no order " + std::to_string(id));
  json out = to_json(**o);
  if (json q = orders_.place(id); !q.is_null()) out["queue"] = std::move(q);
  return Outcome::ok(std::move(out));
}

Outcome Application::cancel_order(std::int64_t id) {
  std::string item;
  switch (orders_.cancel(id, item)) {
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
  post([id, item, reason](Worker& w) {
    w.on_order(OrderEvent{OrderId::stored(id), Term("request", {Term(item)}), "failed", reason});
  });
  return Outcome::ok(to_json(*done));
}

Outcome Application::list_orders(const std::string& status, int limit) {
  OrderQuery q;
  q.status = status;
  q.limit = limit;
  auto o = store_.orders().list(q);
  if (!o) return store_failure(o.error());
  json list = json::array();
  for (const auto& r : *o) list.push_back(to_json(r));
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
  post([placed](Worker& w) {
    for (const auto& pl : placed)
      w.robot->hear({Term("report", {Term(pl.item), Term(pl.location)}), {}});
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
  post([request = static_cast<std::uint64_t>(rec.request_id), answer](Worker& w) {
    if (auto r = w.dm->answer_help(request, answer); !r)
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
  post([this, spec = std::move(spec).value(), world, path](Worker& w) mutable {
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
    w.rebuild(std::move(spec), world);
    w.on_robot(
        RobotEvent{"reset(" + world + ")", FailureKind::kNone, "the world was reset to " + world});
  });
  return Outcome::ok({{"accepted", true}, {"world", world}}, 202);
}

Outcome Application::cancel_cycle() {
  const bool running = stepping_.load();
  if (running) cancel_cycle_ = true;
  return Outcome::ok({{"running", running}}, 202);
}

void Application::robot_notice(std::string what, std::string detail, bool lost) {
  post([what = std::move(what), detail = std::move(detail), lost](Worker& w) {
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
  post([engage](Worker& w) {
    w.on_robot(RobotEvent{
        engage ? "emergency_stop" : "emergency_release", FailureKind::kNone,
        engage ? "the operator stopped the robot" : "the operator released the emergency stop"});
  });
  return Outcome::ok({{"emergency_stop", engage}});
}

}  // namespace situate::server
