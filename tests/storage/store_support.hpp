#pragma once
// What the store's tests share: the paper's first cycle as an event, a store opened or failed
// loudly, a Result unwrapped, and a bare migrated database for a repository tested on its own
// (no store, no writer thread).
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "inference/cycle.hpp"
#include "storage/request_db.hpp"
#include "storage/schema.hpp"
#include "storage/store.hpp"
#include "tests/storage/temp_db.hpp"
#include "tests/support/paths.hpp"

namespace situate::testing {

inline const CycleResult& paper_cycle() {
  static const CycleResult r = [] {
    const Domain d = shipped_domain("supermarket");
    const WorldState s = shipped_state("supermarket", "paper-state.json", d);
    return run_cycle(d, s);
  }();
  return r;
}

inline CycleEvent cycle_event(int number = 1) {
  return {number, "serve", "find_item", "not_seen(soda,shelf1)", paper_cycle()};
}

inline std::unique_ptr<Store> open_store(StoreSettings s) {
  auto store = Store::open(std::move(s));
  if (!store) throw std::runtime_error(store.error().str());
  return std::move(store).value();
}

template <class T>
T ok(Result<T> r) {
  if (!r) throw std::runtime_error(r.error().str());
  return std::move(r).value();
}

// The request connection alone, on a fresh migrated database, with one run started by hand
// (unless `with_run` is false): what a repository needs and nothing more.
class BareDb {
 public:
  explicit BareDb(const std::string& name, bool with_run = true) : tmp_(name) {
    StoreSettings s{.path = tmp_.path()};
    auto db = storage::open_connection(s, /*durable=*/true);
    storage::migrate(db);
    if (with_run)
      db.exec("INSERT INTO runs(started, domain, world) VALUES (1, 'supermarket', 'paper')");
    db_ = std::make_unique<storage::RequestDb>(std::move(s), std::move(db));
  }
  storage::RequestDb& db() { return *db_; }
  const std::string& path() const { return tmp_.path(); }
  // A second connection to the same file, as the event writer has: for the writer-side SQL.
  sqlite::Database writer() const {
    return storage::open_connection({.path = tmp_.path()}, /*durable=*/false);
  }

 private:
  TempDb tmp_;
  std::unique_ptr<storage::RequestDb> db_;
};

}  // namespace situate::testing
