#include "storage/store.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <variant>

#include "schemas/cycle_json.hpp"
#include "storage/event_json.hpp"
#include "storage/schema.hpp"
#include "storage/sqlite.hpp"

namespace situate {

void warn_in_log(const std::string& line) {
  spdlog::warn("{}", line);
}

using nlohmann::json;

std::int64_t now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

namespace {

// A help request as the dialogue manager reports it (raised, or answered) into help_requests,
// whichever connection writes it first; the row's id, or nullopt when none is there.
std::optional<std::int64_t> upsert_help(sqlite::Database& db, std::int64_t run_id,
                                        const HelpEvent& e, std::int64_t time_ms) {
  const auto request_id = static_cast<std::int64_t>(e.request.id);
  if (!e.answered) {
    db.prepare(
          "INSERT INTO help_requests(run_id, request_id, task, situation, question, reason, "
          "status, "
          "created) VALUES (?1, ?2, ?3, ?4, ?5, ?6, 'pending', ?7) ON CONFLICT(run_id, request_id) "
          "DO NOTHING")
        .bind_all(run_id, request_id, e.request.task, e.request.situation, e.request.question.str(),
                  e.request.reason, time_ms)
        .run();
  } else {
    // The dialogue manager took an answer (perhaps given through answer_help()).
    db.prepare(
          "INSERT INTO help_requests(run_id, request_id, task, situation, question, reason, "
          "status, "
          "answer, created, answered) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?9, ?7, ?8, ?8) "
          "ON CONFLICT(run_id, request_id) DO UPDATE SET status = excluded.status, "
          "answer = excluded.answer, answered = COALESCE(answered, excluded.answered)")
        .bind_all(run_id, request_id, e.request.task, e.request.situation, e.request.question.str(),
                  e.request.reason, e.answer.str(), time_ms,
                  std::string(e.expired ? "expired" : "answered"))
        .run();
  }
  auto s = db.prepare("SELECT id FROM help_requests WHERE run_id = ?1 AND request_id = ?2");
  s.bind_all(run_id, request_id);
  if (!s.step()) return std::nullopt;
  return s.int64(0);
}

json parse_column(const sqlite::Statement& s, int col) {
  if (s.is_null(col)) return nullptr;
  return json::parse(s.text(col));
}

// A batch's worth of events is one transaction: 256 keeps a commit well under a millisecond
// of work on the writer connection while amortizing the WAL append.
constexpr std::size_t kMaxBatch = 256;
// The writer applies retention after this many rows, so the table sizes stay near the limits.
constexpr std::size_t kRetentionEvery = 512;

constexpr const char* kRunColumns = "id, started, domain, world, config";
constexpr const char* kOrderColumns =
    "id, run_id, item, status, reason, created, updated, client_role, client";
constexpr const char* kHelpColumns =
    "id, run_id, request_id, task, situation, question, reason, status, answer, created, answered";
constexpr const char* kEventColumns = "id, run_id, time, type, payload";
constexpr const char* kCycleColumns =
    "id, run_id, number, started, task, situation, trigger, outcome, observation, chosen, scores, "
    "timings, "
    "emotions";
constexpr const char* kTreeColumns = ", diagnosis_tree, decision_tree, planning_tree";

RunRecord read_run(const sqlite::Statement& s) {
  return {s.int64(0), s.int64(1), s.text(2), s.text(3), parse_column(s, 4)};
}

OrderRecord read_order(const sqlite::Statement& s) {
  return {s.int64(0), s.int64(1), s.text(2), s.text(3), s.text(4),
          s.int64(5), s.int64(6), s.text(7), s.text(8)};
}

HelpRecord read_help(const sqlite::Statement& s) {
  HelpRecord h;
  h.id = s.int64(0);
  h.run_id = s.int64(1);
  h.request_id = s.int64(2);
  h.task = s.text(3);
  h.situation = s.text(4);
  h.question = s.text(5);
  h.reason = s.text(6);
  h.status = s.text(7);
  if (!s.is_null(8)) h.answer = s.text(8);
  h.created_ms = s.int64(9);
  if (!s.is_null(10)) h.answered_ms = s.int64(10);
  return h;
}

EventRecord read_event(const sqlite::Statement& s) {
  return {s.int64(0), s.int64(1), s.int64(2), s.text(3), parse_column(s, 4)};
}

CycleRecord read_cycle(const sqlite::Statement& s, bool with_trees) {
  CycleRecord c;
  c.id = s.int64(0);
  c.run_id = s.int64(1);
  c.number = static_cast<int>(s.int64(2));
  c.started_ms = s.int64(3);
  c.task = s.text(4);
  c.situation = s.text(5);
  c.trigger = s.text(6);
  c.outcome = s.text(7);
  c.observation = parse_column(s, 8);
  c.chosen = parse_column(s, 9);
  c.scores = parse_column(s, 10);
  c.timings = parse_column(s, 11);
  c.emotions = parse_column(s, 12);
  if (with_trees)
    c.trees = {{"diagnosis", parse_column(s, 13)},
               {"decision", parse_column(s, 14)},
               {"planning", parse_column(s, 15)}};
  return c;
}

std::string outcome_of(const CycleResult& r) {
  if (r.ok()) return "ok";
  return r.diagnosis.found ? "no_plan" : "no_diagnosis";
}

// What was observed when the cycle ran. CycleEvent carries the trigger only; the diagnosis
// records what it could not account for.
json observation_of(const CycleEvent& e) {
  return {{"trigger", e.trigger}, {"unaccounted", e.result.diagnosis.unaccounted}};
}

RetentionReport retain(sqlite::Database& db, const StoreSettings& s, std::int64_t keep_run) {
  RetentionReport r;
  const auto limit = [](std::size_t n) { return static_cast<std::int64_t>(n); };
  if (s.max_runs > 0) {
    db.prepare(
          "DELETE FROM runs WHERE id <> ?1 AND id <= (SELECT id FROM runs ORDER BY id DESC LIMIT 1 "
          "OFFSET ?2)")
        .bind_all(keep_run, limit(s.max_runs))
        .run();
    r.runs_deleted = db.changes();
  }
  if (s.max_cycles > 0) {
    db.prepare(
          "DELETE FROM cycles WHERE id <= (SELECT id FROM cycles ORDER BY id DESC LIMIT 1 OFFSET "
          "?1)")
        .bind_all(limit(s.max_cycles))
        .run();
    r.cycles_deleted = db.changes();
  }
  if (s.max_events > 0) {
    db.prepare(
          "DELETE FROM events WHERE id <= (SELECT id FROM events ORDER BY id DESC LIMIT 1 OFFSET "
          "?1)")
        .bind_all(limit(s.max_events))
        .run();
    r.events_deleted = db.changes();
  }
  return r;
}

void configure(sqlite::Database& db, const StoreSettings& s, bool durable) {
  const std::string mode = db.query_text("PRAGMA journal_mode=WAL");
  if (mode != "wal")
    throw std::runtime_error(db.path() + ": cannot use WAL mode (journal_mode is " + mode + ")");
  db.exec(durable ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
  db.exec("PRAGMA foreign_keys=ON");
  if (s.max_page_count > 0)
    db.query_int("PRAGMA max_page_count=" + std::to_string(s.max_page_count));
}

}  // namespace

json to_json(const RunRecord& r) {
  return {{"id", r.id},
          {"started_ms", r.started_ms},
          {"domain", r.domain},
          {"world", r.world},
          {"config", r.config}};
}

json to_json(const CycleRecord& c) {
  json j = {{"id", c.id},
            {"run_id", c.run_id},
            {"number", c.number},
            {"started_ms", c.started_ms},
            {"task", c.task},
            {"situation", c.situation},
            {"trigger", c.trigger},
            {"outcome", c.outcome},
            {"ok", c.outcome == "ok"},
            {"observation", c.observation},
            {"chosen", c.chosen},
            {"scores", c.scores},
            {"timings", c.timings},
            {"emotions", c.emotions}};
  if (!c.trees.is_null()) j["trees"] = c.trees;
  return j;
}

json to_json(const EventRecord& e) {
  return {{"id", e.id},
          {"run_id", e.run_id},
          {"time_ms", e.time_ms},
          {"type", e.type},
          {"payload", e.payload}};
}

json to_json(const OrderRecord& o) {
  return {{"id", o.id},
          {"run_id", o.run_id},
          {"item", o.item},
          {"status", o.status},
          {"reason", o.reason},
          {"created_ms", o.created_ms},
          {"updated_ms", o.updated_ms},
          {"client_role", o.client_role},
          {"client", o.client}};
}

std::optional<std::int64_t> parse_id(std::string_view s) {
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

json to_json(const HelpRecord& h) {
  json j = {{"id", h.id},         {"run_id", h.run_id},       {"request_id", h.request_id},
            {"task", h.task},     {"situation", h.situation}, {"question", h.question},
            {"reason", h.reason}, {"status", h.status},       {"created_ms", h.created_ms}};
  j["answer"] = h.answer ? json(*h.answer) : json(nullptr);
  j["answered_ms"] = h.answered_ms ? json(*h.answered_ms) : json(nullptr);
  return j;
}

// --- Impl --------------------------------------------------------------------------------

struct Store::Impl {
  using Event =
      std::variant<SituationEvent, EmotionChange, CycleEvent, HelpEvent, OrderEvent, RobotEvent>;
  struct Pending {
    std::int64_t run_id;
    std::int64_t time_ms;
    Event event;
  };

  Impl(StoreSettings s, sqlite::Database request, sqlite::Database writer)
      : settings(std::move(s)), db(std::move(request)), wdb(std::move(writer)) {}

  StoreSettings settings;
  std::mutex db_mutex;   // guards db
  sqlite::Database db;   // the request connection, synchronous=FULL
  sqlite::Database wdb;  // the writer thread's own, synchronous=NORMAL
  std::atomic<std::int64_t> run_id{0};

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

  // Runs `f(db)` under the request lock; any exception becomes an Error naming the database.
  template <class F>
  auto with_db(F&& f) -> Result<std::invoke_result_t<F, sqlite::Database&>> {
    std::lock_guard lk(db_mutex);
    try {
      return f(db);
    } catch (const std::exception& e) {
      return Error{settings.path, "", e.what()};
    }
  }

  template <class E>
  void enqueue(const E& e) {
    const std::int64_t run = run_id.load();
    if (run == 0) {
      std::lock_guard lk(q_mutex);
      ++dropped;
      return;
    }
    Pending p{run, now_ms(), Event(std::in_place_type<E>, e)};  // copied outside the lock
    std::lock_guard lk(q_mutex);
    if (stopping || queue.size() >= settings.queue_capacity) {
      ++dropped;
      return;
    }
    queue.push_back(std::move(p));
    ++enqueued;
    q_cv.notify_one();
  }

  void insert_event(std::int64_t run, std::int64_t time, const char* type, const json& payload) {
    wdb.prepare("INSERT INTO events(run_id, time, type, payload) VALUES (?1, ?2, ?3, ?4)")
        .bind_all(run, time, type, payload.dump())
        .run();
  }

  void write_one(const Pending& p) {
    std::visit(
        [&](const auto& e) {
          using E = std::decay_t<decltype(e)>;
          json payload = event_payload(e);
          if constexpr (std::is_same_v<E, CycleEvent>) {
            const json c = cycle_to_json(e.result, settings.tree_limit);
            const json chosen = {
                {"diagnosis", c["diagnosis"]}, {"decision", c["decision"]}, {"plan", c["plan"]}};
            wdb.prepare(
                   "INSERT INTO cycles(run_id, number, started, task, situation, trigger, "
                   "observation, "
                   "diagnosis_tree, decision_tree, planning_tree, chosen, scores, timings, "
                   "outcome, emotions) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)")
                .bind_all(p.run_id, e.number, p.time_ms, e.task, e.situation, e.trigger,
                          observation_of(e).dump(), c["detail"]["diagnosis"].dump(),
                          c["detail"]["decision"].dump(), c["detail"]["planning"].dump(),
                          chosen.dump(), c["scores"].dump(), c["stats"].dump(),
                          outcome_of(e.result), c["emotions"].dump())
                .run();
            payload["cycle_id"] = wdb.last_insert_rowid();
          } else if constexpr (std::is_same_v<E, HelpEvent>) {
            if (const auto id = upsert_help(wdb, p.run_id, e, p.time_ms)) payload["help_id"] = *id;
          } else if constexpr (std::is_same_v<E, OrderEvent>) {
            if (const auto id = parse_id(e.order_id)) {
              wdb.prepare("UPDATE orders SET status = ?2, reason = ?3, updated = ?4 WHERE id = ?1")
                  .bind_all(*id, e.status, e.reason, p.time_ms)
                  .run();
            }
          }
          insert_event(p.run_id, p.time_ms, event_type(e), payload);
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

// --- Store -------------------------------------------------------------------------------

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Store::~Store() {
  stop();
}

Result<std::unique_ptr<Store>> Store::open(StoreSettings settings) {
  const std::string path = settings.path;
  try {
    auto request = sqlite::Database::open(settings.path, settings.busy_timeout_ms);
    configure(request, settings, /*durable=*/true);
    storage::migrate(request);
    auto writer = sqlite::Database::open(settings.path, settings.busy_timeout_ms);
    configure(writer, settings, /*durable=*/false);
    auto impl = std::make_unique<Impl>(std::move(settings), std::move(request), std::move(writer));
    // The newest run stays current until start_run(), so a restarted server logs on.
    impl->run_id = impl->db.query_int("SELECT COALESCE(MAX(id), 0) FROM runs");
    Impl* raw = impl.get();
    impl->thread = std::thread([raw] { raw->writer_loop(); });
    return std::unique_ptr<Store>(new Store(std::move(impl)));
  } catch (const std::exception& e) {
    return Error{path, "", e.what()};
  }
}

Result<RunRecord> Store::start_run(const std::string& domain, const std::string& world,
                                   const json& config) {
  auto r = impl_->with_db([&](sqlite::Database& db) {
    RunRecord run{0, now_ms(), domain, world, config};
    {
      sqlite::Transaction tx(db);
      db.prepare("INSERT INTO runs(started, domain, world, config) VALUES (?1, ?2, ?3, ?4)")
          .bind_all(run.started_ms, domain, world, config.dump())
          .run();
      run.id = db.last_insert_rowid();
      tx.commit();
    }
    impl_->run_id = run.id;
    sqlite::Transaction tx(db);
    retain(db, impl_->settings, run.id);
    tx.commit();
    return run;
  });
  return r;
}

std::int64_t Store::current_run() const {
  return impl_->run_id.load();
}

Result<std::vector<RunRecord>> Store::list_runs() {
  return impl_->with_db([&](sqlite::Database& db) {
    std::vector<RunRecord> out;
    auto s = db.prepare(std::string("SELECT ") + kRunColumns + " FROM runs ORDER BY id DESC");
    while (s.step()) out.push_back(read_run(s));
    return out;
  });
}

Result<std::optional<RunRecord>> Store::get_run(std::int64_t id) {
  return impl_->with_db([&](sqlite::Database& db) {
    auto s = db.prepare(std::string("SELECT ") + kRunColumns + " FROM runs WHERE id = ?1");
    s.bind(1, id);
    return s.step() ? std::optional<RunRecord>(read_run(s)) : std::optional<RunRecord>();
  });
}

void Store::on_situation(const SituationEvent& e) {
  impl_->enqueue(e);
}
void Store::on_emotion(const EmotionChange& e) {
  impl_->enqueue(e);
}
void Store::on_cycle(const CycleEvent& e) {
  impl_->enqueue(e);
}
void Store::on_help(const HelpEvent& e) {
  impl_->enqueue(e);
}

Result<std::int64_t> Store::record_help(const HelpEvent& e) {
  const std::int64_t run = impl_->run_id.load();
  return impl_->with_db([&](sqlite::Database& db) -> std::int64_t {
    if (run == 0)
      throw std::runtime_error("no run started: call start_run() before recording help requests");
    const auto id = upsert_help(db, run, e, now_ms());
    if (!id)
      throw std::runtime_error("help request " + std::to_string(e.request.id) + " was not written");
    return *id;
  });
}
void Store::on_order(const OrderEvent& e) {
  impl_->enqueue(e);
}
void Store::on_robot(const RobotEvent& e) {
  impl_->enqueue(e);
}

bool Store::flush() {
  std::unique_lock lk(impl_->q_mutex);
  const std::uint64_t target = impl_->enqueued;
  impl_->done_cv.wait(lk, [&] { return impl_->done >= target || impl_->paused || impl_->stopped; });
  return impl_->done >= target;
}

void Store::stop() {
  {
    std::lock_guard lk(impl_->q_mutex);
    impl_->stopping = true;
  }
  impl_->q_cv.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
}

void Store::pause_writer() {
  std::lock_guard lk(impl_->q_mutex);
  impl_->paused = true;
  impl_->done_cv.notify_all();
}

void Store::resume_writer() {
  {
    std::lock_guard lk(impl_->q_mutex);
    impl_->paused = false;
  }
  impl_->q_cv.notify_all();
}

WriterStats Store::writer_stats() const {
  std::lock_guard lk(impl_->q_mutex);
  return {impl_->enqueued,  impl_->written,      impl_->dropped,
          impl_->failed,    impl_->queue.size(), impl_->settings.queue_capacity,
          impl_->last_error};
}

Result<std::vector<CycleRecord>> Store::list_cycles(const CycleQuery& q) {
  return impl_->with_db([&](sqlite::Database& db) {
    std::vector<CycleRecord> out;
    auto s = db.prepare(std::string("SELECT ") + kCycleColumns +
                        " FROM cycles WHERE (?1 = 0 OR run_id = ?1) AND (?2 = 0 OR id < ?2) ORDER "
                        "BY id DESC LIMIT ?3");
    s.bind_all(q.run_id, q.before_id, q.limit);
    while (s.step()) out.push_back(read_cycle(s, false));
    return out;
  });
}

Result<std::optional<CycleRecord>> Store::get_cycle(std::int64_t id) {
  return impl_->with_db([&](sqlite::Database& db) {
    auto s = db.prepare(std::string("SELECT ") + kCycleColumns + kTreeColumns +
                        " FROM cycles WHERE id = ?1");
    s.bind(1, id);
    return s.step() ? std::optional<CycleRecord>(read_cycle(s, true))
                    : std::optional<CycleRecord>();
  });
}

Result<OrderRecord> Store::create_order(const std::string& item, const std::string& client_role,
                                        const std::string& client) {
  return impl_->with_db([&](sqlite::Database& db) {
    const std::int64_t run = impl_->run_id.load();
    if (run == 0) throw std::runtime_error("no run started: call start_run() before taking orders");
    const std::int64_t t = now_ms();
    OrderRecord o{0, run, item, "accepted", "", t, t, client_role, client};
    sqlite::Transaction tx(db);
    db.prepare(
          "INSERT INTO orders(run_id, item, status, reason, created, updated, client_role, client) "
          "VALUES (?1, ?2, ?3, '', ?4, ?4, ?5, ?6)")
        .bind_all(run, item, o.status, t, client_role, client)
        .run();
    o.id = db.last_insert_rowid();
    tx.commit();  // synchronous=FULL: the WAL is fsynced before this returns
    return o;
  });
}

Result<std::optional<OrderRecord>> Store::get_order(std::int64_t id) {
  return impl_->with_db([&](sqlite::Database& db) {
    auto s = db.prepare(std::string("SELECT ") + kOrderColumns + " FROM orders WHERE id = ?1");
    s.bind(1, id);
    return s.step() ? std::optional<OrderRecord>(read_order(s)) : std::optional<OrderRecord>();
  });
}

Result<std::vector<OrderRecord>> Store::list_orders(const OrderQuery& q) {
  return impl_->with_db([&](sqlite::Database& db) {
    std::vector<OrderRecord> out;
    auto s = db.prepare(std::string("SELECT ") + kOrderColumns +
                        " FROM orders WHERE (?1 = 0 OR run_id = ?1) AND (?2 = '' OR status = ?2) "
                        "ORDER BY id DESC LIMIT ?3");
    s.bind_all(q.run_id, q.status, q.limit);
    while (s.step()) out.push_back(read_order(s));
    return out;
  });
}

Result<OrderRecord> Store::update_order(std::int64_t id, const std::string& status,
                                        const std::string& reason) {
  return impl_->with_db([&](sqlite::Database& db) {
    sqlite::Transaction tx(db);
    db.prepare("UPDATE orders SET status = ?2, reason = ?3, updated = ?4 WHERE id = ?1")
        .bind_all(id, status, reason, now_ms())
        .run();
    if (db.changes() == 0) throw std::runtime_error("no order " + std::to_string(id));
    auto s = db.prepare(std::string("SELECT ") + kOrderColumns + " FROM orders WHERE id = ?1");
    s.bind(1, id);
    s.step();
    OrderRecord o = read_order(s);
    s.reset();
    tx.commit();
    return o;
  });
}

Result<std::vector<OrderRecord>> Store::pending_orders() {
  return impl_->with_db([&](sqlite::Database& db) {
    std::vector<OrderRecord> out;
    auto s = db.prepare(std::string("SELECT ") + kOrderColumns +
                        " FROM orders WHERE status NOT IN ('delivered', 'failed') ORDER BY id");
    while (s.step()) out.push_back(read_order(s));
    return out;
  });
}

Result<std::vector<OrderRecord>> Store::fail_pending_orders(const std::string& reason) {
  return impl_->with_db([&](sqlite::Database& db) {
    std::vector<OrderRecord> out;
    sqlite::Transaction tx(db);
    auto s =
        db.prepare(std::string("UPDATE orders SET status = 'failed', reason = ?1, updated = ?2 "
                               "WHERE status NOT IN ('delivered', 'failed') RETURNING ") +
                   kOrderColumns);
    s.bind_all(reason, now_ms());
    while (s.step()) out.push_back(read_order(s));
    s.reset();
    tx.commit();
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    return out;
  });
}

Result<std::vector<HelpRecord>> Store::list_help(const std::string& status) {
  return impl_->with_db([&](sqlite::Database& db) {
    std::vector<HelpRecord> out;
    auto s = db.prepare(std::string("SELECT ") + kHelpColumns +
                        " FROM help_requests WHERE (?1 = '' OR status = ?1) ORDER BY id DESC");
    s.bind(1, status);
    while (s.step()) out.push_back(read_help(s));
    return out;
  });
}

Result<std::optional<HelpRecord>> Store::get_help(std::int64_t id) {
  return impl_->with_db([&](sqlite::Database& db) {
    auto s =
        db.prepare(std::string("SELECT ") + kHelpColumns + " FROM help_requests WHERE id = ?1");
    s.bind(1, id);
    return s.step() ? std::optional<HelpRecord>(read_help(s)) : std::optional<HelpRecord>();
  });
}

Result<HelpRecord> Store::answer_help(std::int64_t id, const std::string& answer) {
  return impl_->with_db([&](sqlite::Database& db) {
    sqlite::Transaction tx(db);
    auto s = db.prepare(
        std::string("UPDATE help_requests SET status = 'answered', answer = ?2, answered = ?3 "
                    "WHERE id = ?1 AND status = 'pending' RETURNING ") +
        kHelpColumns);
    s.bind_all(id, answer, now_ms());
    if (!s.step()) {
      s.reset();
      auto e = db.prepare("SELECT status FROM help_requests WHERE id = ?1");
      e.bind(1, id);
      if (!e.step()) throw std::runtime_error("no help request " + std::to_string(id));
      throw std::runtime_error("help request " + std::to_string(id) + " is " + e.text(0) +
                               ", not pending");
    }
    HelpRecord h = read_help(s);
    s.reset();
    tx.commit();
    return h;
  });
}

Result<bool> Store::expire_help(std::int64_t id) {
  return impl_->with_db([&](sqlite::Database& db) {
    auto s = db.prepare(
        "UPDATE help_requests SET status = 'expired', answer = 'give_up', answered = ?2 "
        "WHERE id = ?1 AND status = 'pending' RETURNING id");
    s.bind_all(id, now_ms());
    const bool expired = s.step();
    s.reset();
    return expired;
  });
}

Result<std::vector<EventRecord>> Store::events_since(std::int64_t after_id, int limit) {
  return impl_->with_db([&](sqlite::Database& db) {
    std::vector<EventRecord> out;
    auto s = db.prepare(std::string("SELECT ") + kEventColumns +
                        " FROM events WHERE id > ?1 ORDER BY id LIMIT ?2");
    s.bind_all(after_id, limit);
    while (s.step()) out.push_back(read_event(s));
    return out;
  });
}

Result<RetentionReport> Store::apply_retention() {
  return impl_->with_db([&](sqlite::Database& db) {
    sqlite::Transaction tx(db);
    RetentionReport r = retain(db, impl_->settings, impl_->run_id.load());
    tx.commit();
    return r;
  });
}

Result<json> Store::export_run(std::int64_t id) {
  return impl_->with_db([&](sqlite::Database& db) {
    // One read transaction: a consistent snapshot while the writer goes on.
    sqlite::Transaction tx(db, sqlite::Transaction::Mode::kDeferred);
    auto r = db.prepare(std::string("SELECT ") + kRunColumns + " FROM runs WHERE id = ?1");
    r.bind(1, id);
    if (!r.step()) throw std::runtime_error("no run " + std::to_string(id));
    json out = {{"format", "situate-run"},
                {"schema_version", storage::latest_schema_version()},
                {"run", to_json(read_run(r))}};
    json cycles = json::array(), events = json::array(), orders = json::array(),
         help = json::array();
    auto c = db.prepare(std::string("SELECT ") + kCycleColumns + kTreeColumns +
                        " FROM cycles WHERE run_id = ?1 ORDER BY id");
    c.bind(1, id);
    while (c.step()) cycles.push_back(to_json(read_cycle(c, true)));
    auto e = db.prepare(std::string("SELECT ") + kEventColumns +
                        " FROM events WHERE run_id = ?1 ORDER BY id");
    e.bind(1, id);
    while (e.step()) events.push_back(to_json(read_event(e)));
    auto o = db.prepare(std::string("SELECT ") + kOrderColumns +
                        " FROM orders WHERE run_id = ?1 ORDER BY id");
    o.bind(1, id);
    while (o.step()) orders.push_back(to_json(read_order(o)));
    auto h = db.prepare(std::string("SELECT ") + kHelpColumns +
                        " FROM help_requests WHERE run_id = ?1 ORDER BY id");
    h.bind(1, id);
    while (h.step()) help.push_back(to_json(read_help(h)));
    out["cycles"] = std::move(cycles);
    out["events"] = std::move(events);
    out["orders"] = std::move(orders);
    out["help_requests"] = std::move(help);
    tx.commit();
    return out;
  });
}

Result<std::string> Store::integrity_check() {
  return impl_->with_db([&](sqlite::Database& db) {
    std::string out;
    auto s = db.prepare("PRAGMA integrity_check");
    while (s.step()) out += (out.empty() ? "" : "; ") + s.text(0);
    return out;
  });
}

int Store::schema_version() {
  auto v = impl_->with_db(
      [&](sqlite::Database& db) { return static_cast<int>(db.query_int("PRAGMA user_version")); });
  return v ? *v : -1;
}

}  // namespace situate
