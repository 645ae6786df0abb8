// situate-bench-storage: how many cycle records the store's background writer commits per
// second (SQLite WAL, synchronous=NORMAL on the writer connection), with the paper's first
// cycle (its three trees) as the record. Each iteration queues a batch of cycles with
// on_cycle() and waits with flush() until every one is committed, so the time is the writer's,
// not the queue's. The database is a temporary file on the same disk as /tmp.
// Figures and the command are in BENCHMARKS.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "inference/cycle.hpp"
#include "schemas/cycle_json.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/state_io.hpp"
#include "storage/store.hpp"

namespace situate {
namespace {

const CycleResult& paper_cycle() {
  static const CycleResult r = [] {
    const std::string dir = std::string(SITUATE_SOURCE_DIR) + "/inference/domains/supermarket/";
    auto d = load_domain_file(dir + "domain.json");
    if (!d) throw std::runtime_error(d.error().str());
    auto s = load_state_file(dir + "paper-state.json", *d);
    if (!s) throw std::runtime_error(s.error().str());
    return run_cycle(*d, *s);
  }();
  return r;
}

// The size of one cycle's JSON as the writer stores it (its three trees and the rest).
std::size_t record_bytes() {
  return cycle_to_json(paper_cycle(), StoreSettings{}.tree_limit).dump().size();
}

// A fresh database per benchmark run; removed with its WAL and shared-memory files.
class TempStore {
 public:
  explicit TempStore(const StoreSettings& base) {
    path_ = (std::filesystem::temp_directory_path() /
             ("situate-bench-storage-" + std::to_string(::getpid()) + ".db"))
                .string();
    remove_files();
    StoreSettings s = base;
    s.path = path_;
    auto opened = Store::open(s);
    if (!opened) throw std::runtime_error(opened.error().str());
    store_ = std::move(opened).value();
    if (!store_->runs().start("supermarket", "paper")) throw std::runtime_error("start_run failed");
  }
  ~TempStore() {
    store_.reset();
    remove_files();
  }
  TempStore(const TempStore&) = delete;
  TempStore& operator=(const TempStore&) = delete;
  Store& operator*() { return *store_; }

 private:
  void remove_files() {
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path_ + suffix).c_str());
  }
  std::string path_;
  std::unique_ptr<Store> store_;
};

// range(0): cycles queued per flush. items/s is cycles committed per second.
void BM_CyclesWritten(benchmark::State& st) {
  const CycleEvent event{1, "fetch_item", "look", "not_seen(soda,shelf1)", paper_cycle()};
  StoreSettings settings;
  settings.max_cycles = 0;  // retention off: measure the writes, not the deletes
  settings.max_events = 0;
  TempStore store(settings);
  const auto batch = static_cast<int>(st.range(0));
  // The process's CPU time (every thread, so the writer's too): on a shared machine the wall
  // time waits for a core, the CPU time is the work.
  const std::clock_t cpu0 = std::clock();
  for (auto _ : st) {
    for (int i = 0; i < batch; ++i) (*store).on_cycle(event);
    if (!(*store).flush()) st.SkipWithError("flush failed");
  }
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  st.counters["cycles_per_cpu_s"] = static_cast<double>(st.iterations()) * batch / cpu_s;
  const WriterStats w = (*store).writer_stats();
  if (w.dropped != 0 || w.failed != 0)
    st.SkipWithError(("dropped or failed: " + w.last_error).c_str());
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * batch);
  st.counters["written"] = static_cast<double>(w.written);
  st.counters["record_bytes"] = static_cast<double>(record_bytes());
}
BENCHMARK(BM_CyclesWritten)
    ->Arg(1)
    ->Arg(16)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same with the default retention (max_cycles 20000) on, past the limit: the steady state
// of a long-running robot, where every batch also deletes the oldest cycles.
void BM_CyclesWrittenWithRetention(benchmark::State& st) {
  const CycleEvent event{1, "fetch_item", "look", "not_seen(soda,shelf1)", paper_cycle()};
  StoreSettings settings;
  settings.max_cycles = static_cast<std::size_t>(st.range(1));
  TempStore store(settings);
  const auto batch = static_cast<int>(st.range(0));
  for (int i = 0; i < st.range(1); ++i) (*store).on_cycle(event);  // fill to the limit first
  (*store).flush();
  for (auto _ : st) {
    for (int i = 0; i < batch; ++i) (*store).on_cycle(event);
    if (!(*store).flush()) st.SkipWithError("flush failed");
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * batch);
}
BENCHMARK(BM_CyclesWrittenWithRetention)
    ->Args({256, 2000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace situate

BENCHMARK_MAIN();
