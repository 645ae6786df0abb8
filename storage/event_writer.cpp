// The writer thread: batches from the queue, one transaction each, and what it reports.
#include "storage/event_writer.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "storage/event_json.hpp"
#include "storage/event_log.hpp"
#include "storage/help_repository.hpp"
#include "storage/order_repository.hpp"
#include "storage/retention.hpp"

namespace situate::storage {

namespace {

// A batch's worth of events is one transaction: 256 keeps a commit well under a millisecond
// of work on the writer connection while amortizing the WAL append.
constexpr std::size_t kMaxBatch = 256;
// The writer applies retention after this many rows, so the table sizes stay near the limits.
constexpr std::size_t kRetentionEvery = 512;

}  // namespace

struct EventWriter::State {
  State(StoreSettings s, sqlite::Database connection, const std::atomic<std::int64_t>& run)
      : settings(std::move(s)), wdb(std::move(connection)), run_id(run) {}

  const StoreSettings settings;
  sqlite::Database wdb;  // the writer thread's own, synchronous=NORMAL
  const std::atomic<std::int64_t>& run_id;

  mutable std::mutex q_mutex;  // guards everything below
  std::condition_variable q_cv, done_cv;
  std::deque<Pending> queue;
  bool paused = false, stopping = false, stopped = false;
  std::uint64_t enqueued = 0, done = 0, written = 0, dropped = 0, failed = 0;
  std::string last_error;
  std::thread thread;
  std::size_t since_retention = 0;  // writer thread only
  // Writer thread only: the failure being reported (see StoreSettings::log).
  struct Failing {
    bool now = false;
    std::uint64_t lost = 0;  // events not written since it began
    std::chrono::steady_clock::time_point logged;
  } failing;

  void report(std::size_t written_now, std::size_t lost_now, const std::string& error) {
    if (!settings.log) return;
    const auto now = std::chrono::steady_clock::now();
    if (lost_now > 0 || !error.empty()) {
      failing.lost += lost_now;
      if (failing.now && now - failing.logged < std::chrono::minutes(1)) return;
      settings.log(settings.path + ": " +
                   (lost_now > 0
                        ? std::to_string(lost_now) + " event(s) not written (" +
                              std::to_string(failing.lost) + " since the writing began to fail): "
                        : std::string()) +
                   error);
      failing.now = true;
      failing.logged = now;
    } else if (failing.now && written_now > 0) {
      settings.log(settings.path + ": writing again; " + std::to_string(failing.lost) +
                   " event(s) were lost while it failed");
      failing = Failing{};
    }
  }

  // The event's row, and before it the row it stands for, whose id its payload then names.
  void write_one(const Pending& p) {
    std::visit(
        [&](const auto& e) {
          using E = std::decay_t<decltype(e)>;
          nlohmann::json payload = event_payload(e);
          if constexpr (std::is_same_v<E, CycleEvent>) {
            payload["cycle_id"] = insert_cycle(wdb, p.run_id, p.time_ms, e, settings.tree_limit);
          } else if constexpr (std::is_same_v<E, HelpEvent>) {
            if (const auto id = upsert_help(wdb, p.run_id, e, p.time_ms)) payload["help_id"] = *id;
          } else if constexpr (std::is_same_v<E, OrderEvent>) {
            if (const auto id = e.order_id.number())
              set_order_status(wdb, *id, e.status, e.reason, p.time_ms);
          }
          insert_event(wdb, p.run_id, p.time_ms, event_type(e), payload);
        },
        p.event);
  }

  // Returns how many of `batch` were written; the rest failed with `error`.
  std::size_t write_batch(const std::vector<Pending>& batch, std::string& error) {
    try {
      sqlite::Transaction tx(wdb);
      for (const auto& p : batch) write_one(p);
      tx.commit();
      return batch.size();
    } catch (const sqlite::Error& e) {
      error = e.what();
      // A full disk or a lock held past the busy timeout would fail each event again: give up
      // on the batch. Anything else is one bad event: write the others one by one.
      if (e.is_full() || e.is_busy()) return 0;
    } catch (const std::exception& e) {
      error = e.what();
    }
    std::size_t ok = 0;
    for (const auto& p : batch) {
      try {
        sqlite::Transaction tx(wdb);
        write_one(p);
        tx.commit();
        ++ok;
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    return ok;
  }

  void writer_loop() {
    std::unique_lock lk(q_mutex);
    for (;;) {
      q_cv.wait(lk, [&] { return stopping || (!paused && !queue.empty()); });
      if (queue.empty()) break;  // stopping, and everything is written
      std::vector<Pending> batch;
      while (!queue.empty() && batch.size() < kMaxBatch) {
        batch.push_back(std::move(queue.front()));
        queue.pop_front();
      }
      lk.unlock();
      std::string error;
      const std::size_t ok = write_batch(batch, error);
      since_retention += ok;
      if (since_retention >= kRetentionEvery) {
        since_retention = 0;
        try {
          retain(wdb, settings, run_id.load());
        } catch (const std::exception& e) {
          error = std::string("retention: ") + e.what();
        }
      }
      report(ok, batch.size() - ok, error);
      lk.lock();
      written += ok;
      failed += batch.size() - ok;
      done += batch.size();
      if (!error.empty()) last_error = std::move(error);
      done_cv.notify_all();
    }
    stopped = true;
    done_cv.notify_all();
  }
};

EventWriter::EventWriter(StoreSettings settings, sqlite::Database connection,
                         const std::atomic<std::int64_t>& run_id)
    : run_id_(run_id),
      state_(std::make_unique<State>(std::move(settings), std::move(connection), run_id)) {
  State* raw = state_.get();
  state_->thread = std::thread([raw] { raw->writer_loop(); });
}

EventWriter::~EventWriter() {
  stop();
}

void EventWriter::drop() {
  std::lock_guard lk(state_->q_mutex);
  ++state_->dropped;
}

void EventWriter::push(Pending p) {
  State& s = *state_;
  std::lock_guard lk(s.q_mutex);
  if (s.stopping || s.queue.size() >= s.settings.queue_capacity) {
    ++s.dropped;
    return;
  }
  s.queue.push_back(std::move(p));
  ++s.enqueued;
  s.q_cv.notify_one();
}

bool EventWriter::flush() {
  State& s = *state_;
  std::unique_lock lk(s.q_mutex);
  const std::uint64_t target = s.enqueued;
  s.done_cv.wait(lk, [&] { return s.done >= target || s.paused || s.stopped; });
  return s.done >= target;
}

void EventWriter::stop() {
  {
    std::lock_guard lk(state_->q_mutex);
    state_->stopping = true;
  }
  state_->q_cv.notify_all();
  if (state_->thread.joinable()) state_->thread.join();
}

void EventWriter::pause() {
  std::lock_guard lk(state_->q_mutex);
  state_->paused = true;
  state_->done_cv.notify_all();
}

void EventWriter::resume() {
  {
    std::lock_guard lk(state_->q_mutex);
    state_->paused = false;
  }
  state_->q_cv.notify_all();
}

WriterStats EventWriter::stats() const {
  const State& s = *state_;
  std::lock_guard lk(s.q_mutex);
  return {s.enqueued,  s.written, s.dropped, s.failed, s.queue.size(), s.settings.queue_capacity,
          s.last_error};
}

}  // namespace situate::storage
