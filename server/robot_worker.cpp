#include "server/robot_worker.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <utility>

#include "server/metrics.hpp"
#include "server/store_failure.hpp"
#include "storage/store.hpp"

namespace situate::server {

using nlohmann::json;
namespace asio = boost::asio;

namespace {

// How often the worker looks at an outside robot's link (well inside the robot's own lost
// bound of 1.05 s, robot/dds/core/dds_robot.hpp).
constexpr std::chrono::milliseconds kLinkCheck{100};

}  // namespace

struct RobotWorker::Executor {
  asio::io_context io{1};
  asio::executor_work_guard<asio::io_context::executor_type> work = asio::make_work_guard(io);
  asio::steady_timer step_delay{io};
  asio::steady_timer help_expiry{io};
  std::optional<std::chrono::steady_clock::time_point> help_armed;  // the expiry waited for
  asio::steady_timer link_check{io};
  std::thread thread;
};

RobotWorker::RobotWorker(WorkerContext c)
    : ctx_(std::move(c)),
      help_(ctx_.store),
      stream_(
          ctx_.hub, ctx_.metrics, ctx_.run_id,
          [this](const HelpEvent& e, json& payload) {
            if (const auto id = help_.stored()) payload["help_id"] = *id;
            if (!e.answered && ctx_.settings.help_timeout_s > 0)
              payload["timeout_s"] = ctx_.settings.help_timeout_s;
          },
          ctx_.robot),
      exec_(std::make_unique<Executor>()) {
  // The dialogue manager's events, to each observer in this order: the help request's record
  // first (the stream's event carries its id), then the event log, the stream, the metrics.
  events_.attach(help_);
  events_.attach(ctx_.store);
  events_.attach(stream_);
  if (ctx_.metrics) {
    metrics_.emplace(*ctx_.metrics);
    events_.attach(*metrics_);
  }
}

RobotWorker::~RobotWorker() {
  stop();
}

void RobotWorker::rebuild(WorldState initial, std::string world_name) {
  dm_.reset();
  world_name_ = std::move(world_name);
  broken_ = false;
  help_.forget();
  DialogueOptions options;
  options.cycle.stop.cancel = &ctx_.cancel_cycle;
  options.cycle.planning.algorithm = ctx_.settings.planning_algorithm;
  if (ctx_.settings.cycle_deadline_ms > 0)
    options.cycle_budget = std::chrono::milliseconds(ctx_.settings.cycle_deadline_ms);
  options.inbox = &ctx_.inbox;
  if (ctx_.beliefs) options.robot = ctx_.robot;  // one of a fleet: check(NAME)
  beliefs_seen_ = 0;  // a new dialogue manager adopts the fleet's beliefs at its first step
  before_.reset();
  dm_ = std::make_unique<DialogueManager>(ctx_.domain, ctx_.task, ctx_.port, guard_,
                                          std::move(initial), options);
}

void RobotWorker::start() {
  if (exec_->thread.joinable()) return;
  if (ctx_.control) asio::post(exec_->io, [this] { on_link_timer(); });  // the first look at once
  asio::post(exec_->io, [this] { schedule(); });  // a task may start by itself
  set_idle(false);
  exec_->thread = std::thread([this] { exec_->io.run(); });
}

void RobotWorker::stop() {
  {
    std::lock_guard lk(idle_mutex_);
    stopping_ = true;
  }
  idle_cv_.notify_all();
  exec_->io.stop();  // after the handler that runs now
  if (exec_->thread.joinable()) exec_->thread.join();
}

void RobotWorker::post(Command command) {
  {
    std::lock_guard lk(idle_mutex_);
    ++posted_;
    idle_ = false;
  }
  asio::post(exec_->io, [this, command = std::move(command)] { run_command(command); });
}

bool RobotWorker::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock lk(idle_mutex_);
  return idle_cv_.wait_for(lk, timeout, [&] { return (idle_ && posted_ == 0) || stopping_; });
}

void RobotWorker::set_idle(bool idle) {
  {
    std::lock_guard lk(idle_mutex_);
    idle_ = idle;
  }
  if (idle) idle_cv_.notify_all();
}

void RobotWorker::adopt_shared() {
  if (!ctx_.beliefs || !dm_) return;
  if (auto newer = ctx_.beliefs->newer(ctx_.robot, beliefs_seen_))
    dm_->adopt(newer->first, std::move(newer->second));
  before_ = shared_part(dm_->state());
}

void RobotWorker::publish_shared() {
  if (!ctx_.beliefs || !dm_ || !before_) return;
  const WorldState& s = dm_->state();
  std::vector<std::string> claims = s.requests;
  for (const auto& [arm, unit] : s.holding) claims.push_back(unit);
  ctx_.beliefs->publish(ctx_.robot, belief_change(*before_, shared_part(s)), std::move(claims),
                        beliefs_seen_);
  before_.reset();
}

void RobotWorker::run_command(const Command& command) {
  check_robot();
  adopt_shared();
  try {
    command(*this);
  } catch (const std::exception& e) {
    spdlog::error("command failed: {}", e.what());
  }
  publish_shared();
  poke_ = true;
  snapshot();
  {
    std::lock_guard lk(idle_mutex_);
    --posted_;
  }
  schedule();
}

void RobotWorker::OrderGuard::on_order(const OrderEvent& e) {
  const auto id = e.order_id.number();
  if (!id || !w_.ctx_.withdrawn || !w_.ctx_.withdrawn(*id)) return w_.events_.on_order(e);
  w_.events_.on_robot(RobotEvent{"order(" + std::to_string(*id) + ")", FailureKind::kNone,
                                 "order " + std::to_string(*id) +
                                     " went to another robot; this robot's own end of it (" +
                                     e.status + ") is not the order's"});
}

void RobotWorker::let_go_of_withdrawn() {
  if (!dm_ || broken_ || !ctx_.withdrawn || dm_->status() != DmStatus::kWaitingForHelp) return;
  const auto id = dm_->current_order().order_id.number();
  const auto pending = dm_->pending_help();
  if (!id || !pending || !ctx_.withdrawn(*id)) return;
  if (const std::int64_t stored = help_.waiting_id(); stored > 0)
    if (auto r = ctx_.store.help().expire(stored); !r) store_failure(r.error());
  help_.forget();
  const std::string reason =
      "order " + std::to_string(*id) + " went to another robot while this one was lost";
  adopt_shared();
  if (auto r = dm_->expire_help(pending->id, reason); !r)
    spdlog::error("the help request could not expire: {}", r.error().str());
  publish_shared();
  poke_ = true;
}

void RobotWorker::schedule() {
  if (step_queued_) return;  // the step posted (or its delay) comes back here
  let_go_of_withdrawn();
  if (!ctx_.estop && dm_ && !broken_) {
    const DmStatus s = dm_->status();
    const bool waiting = s == DmStatus::kWaitingForInput || s == DmStatus::kWaitingForHelp;
    if (s == DmStatus::kRunning || (waiting && poke_)) {
      step_queued_ = true;
      set_idle(false);
      asio::post(exec_->io, [this] { step(); });
      return;
    }
  }
  arm_help_timer();
  set_idle(true);
}

void RobotWorker::step() {
  const DmStatus before = dm_->status();
  poke_ = false;
  check_robot();
  stepping_ = true;
  adopt_shared();
  try {
    const DmStatus after = dm_->step();
    // Running into "waiting for input": more input may already be queued; listen once more.
    if (before == DmStatus::kRunning && after == DmStatus::kWaitingForInput) poke_ = true;
  } catch (const std::exception& e) {
    broken_ = true;
    spdlog::critical("the dialogue manager failed: {}", e.what());
  }
  publish_shared();
  stepping_ = false;
  ctx_.cancel_cycle = false;  // a cancel is for the step that was running
  check_robot();              // a step that found the robot lost shows it in the same snapshot
  snapshot();
  const auto next = [this] {
    step_queued_ = false;
    schedule();
  };
  if (ctx_.settings.step_delay_ms <= 0) {
    asio::post(exec_->io, next);
    return;
  }
  exec_->step_delay.expires_after(std::chrono::milliseconds(ctx_.settings.step_delay_ms));
  exec_->step_delay.async_wait([next](const boost::system::error_code& ec) {
    if (!ec) next();
  });
}

void RobotWorker::arm_help_timer() {
  const auto due = help_.deadline(ctx_.settings.help_timeout_s);
  if (due == exec_->help_armed) return;
  exec_->help_armed = due;
  if (!due) {
    exec_->help_expiry.cancel();
    return;
  }
  exec_->help_expiry.expires_at(*due);
  exec_->help_expiry.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;  // re-armed or cancelled
    exec_->help_armed.reset();
    const auto now_due = help_.deadline(ctx_.settings.help_timeout_s);
    if (now_due && std::chrono::steady_clock::now() >= *now_due) {
      set_idle(false);
      adopt_shared();
      expire_help();
      publish_shared();
      snapshot();
    }
    schedule();
  });
}

void RobotWorker::on_link_timer() {
  // An outside robot may come and go, or be moved, while nothing else happens.
  bool changed = check_robot();
  if (!step_queued_ && dm_ && !broken_ && dm_->notice_robot()) changed = true;
  if (changed) snapshot();
  exec_->link_check.expires_after(kLinkCheck);
  exec_->link_check.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) on_link_timer();
  });
}

bool RobotWorker::check_robot() {
  OutsideRobot* o = ctx_.control;
  if (!o) return false;
  bool changed = false;
  if (std::string r = o->reactive(); r != reactive_) {
    const std::string was = std::exchange(reactive_, r);
    on_robot(RobotEvent{"reactive", FailureKind::kNone,
                        r.empty() ? "the robot's " + was + " is over: it may move again"
                                  : "the robot's reactive systems hold it: " + r});
    changed = true;
  }
  std::string now = o->link();
  if (now == link_) return changed;
  const std::string was = std::exchange(link_, now);
  if (ctx_.available) ctx_.available(now == "alive");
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

void RobotWorker::expire_help() {
  const std::int64_t id = help_.waiting_id();
  help_.forget();
  if (id > 0) {
    auto expired = ctx_.store.help().expire(id);
    if (!expired) {
      store_failure(expired.error());
    } else if (!*expired) {
      return;  // answered just now: the answer's command is on its way
    }
  }
  const std::string reason = "help request " + std::to_string(id) + " was not answered within " +
                             std::to_string(ctx_.settings.help_timeout_s) + " s";
  if (const auto pending = dm_->pending_help())
    if (auto r = dm_->expire_help(pending->id, reason); !r)
      spdlog::error("the help request could not expire: {}", r.error().str());
  poke_ = true;
}

void RobotWorker::snapshot() {
  RobotView view{ctx_.settings.robot_kind, link_,   reactive_, world_name_,
                 ctx_.estop.load(),        broken_, ctx_.robot};
  RobotTruth truth;
  if (OutsideRobot* o = ctx_.control; o && dm_) {
    truth.contents = o->truth();
    if (truth.contents) {
      truth.facts = o->truth_facts();
      truth.handed_over = o->truth_handed_over();
    }
  }
  if (ctx_.metrics) {
    const WriterStats ws = ctx_.store.writer_stats();
    ctx_.metrics->set_store_queue(ws.queued, ws.dropped);
  }
  ctx_.replace_snapshot(take_snapshot(ctx_.domain, ctx_.static_facts, dm_.get(), view, truth));
}

}  // namespace situate::server
