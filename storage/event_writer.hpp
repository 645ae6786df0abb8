#pragma once
// The event writer: the dialogue manager's events go into a bounded queue and one background
// thread commits them in batches on its own connection (synchronous=NORMAL), so the cycle
// never waits on disk. A committed batch survives kill -9 (WAL frames are in the OS once
// COMMIT returns); only a power cut can lose the last batches. Each event is one row of the
// events table, and the rows it stands for besides: a cycle's trees, a help request, an
// order's status.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <variant>

#include "inference/task/event_sink.hpp"
#include "storage/row.hpp"
#include "storage/sqlite.hpp"
#include "storage/store_settings.hpp"

namespace situate {

struct WriterStats {
  std::uint64_t enqueued = 0;  // accepted into the queue
  std::uint64_t written = 0;   // committed
  std::uint64_t dropped = 0;   // refused: queue full, no run started, or after stop()
  std::uint64_t failed = 0;    // taken from the queue but not written (see last_error)
  std::size_t queued = 0;      // waiting now
  std::size_t capacity = 0;
  std::string last_error;
};

namespace storage {

class EventWriter {
 public:
  using Event =
      std::variant<SituationEvent, EmotionChange, CycleEvent, HelpEvent, OrderEvent, RobotEvent>;
  struct Pending {
    std::int64_t run_id;
    std::int64_t time_ms;
    Event event;
  };

  // Starts the thread on `connection` (opened with open_connection(settings, false)). Events
  // are logged under `run_id` as it is when each is queued (0: dropped); it must outlive this.
  EventWriter(StoreSettings settings, sqlite::Database connection,
              const std::atomic<std::int64_t>& run_id);
  ~EventWriter();  // stop()
  EventWriter(const EventWriter&) = delete;
  EventWriter& operator=(const EventWriter&) = delete;

  // Copies the event into the queue and returns; never blocks on disk or on a full queue (a
  // full queue drops the event and counts it).
  template <class E>
  void enqueue(const E& e) {
    const std::int64_t run = run_id_.load();
    if (run == 0) {
      drop();
      return;
    }
    push(Pending{run, now_ms(), Event(std::in_place_type<E>, e)});  // copied outside the lock
  }

  // Waits until every event queued before the call has been committed or has failed.
  // Returns false (at once) when the writer is paused or stopped with events still queued.
  bool flush();
  // Writes what is queued, then ends the thread. Later events are dropped. Idempotent.
  void stop();
  // The writer stops taking events (they queue, and drop when the queue is full) until
  // resume(): for a backup, and for tests of a full queue.
  void pause();
  void resume();
  WriterStats stats() const;

  struct State;

 private:
  void drop();
  void push(Pending p);
  const std::atomic<std::int64_t>& run_id_;
  std::unique_ptr<State> state_;
};

}  // namespace storage
}  // namespace situate
