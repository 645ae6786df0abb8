// The store as a whole, both connections at once: a full or locked database is a clear error
// from a repository and from the writer, never a crash, and the file stays sound. (Each part
// has its own test: run_repository, order_repository, help_repository, event_log, retention,
// event_writer.)
#include "storage/store.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "storage/sqlite.hpp"
#include "tests/storage/store_support.hpp"

namespace situate {
namespace {

using testing::cycle_event;
using ::testing::HasSubstr;
using testing::ok;

TEST(Errors, AFullDatabaseIsAClearErrorNotACrash) {
  testing::TempDb tmp("disk_full");
  // A cap on the file's pages stands in for a full disk: SQLite reports SQLITE_FULL either way.
  auto store = testing::open_store({.path = tmp.path(), .max_page_count = 40});
  ok(store->runs().start("supermarket", "paper"));
  const std::string big(3000, 'x');
  Result<OrderRecord> r = store->orders().create(big, "kiosk");
  for (int i = 0; i < 200 && r.ok(); ++i) r = store->orders().create(big, "kiosk");
  ASSERT_FALSE(r.ok()) << "the cap was never reached";
  EXPECT_THAT(r.error().str(), HasSubstr("full"));
  EXPECT_THAT(r.error().str(), HasSubstr("INSERT INTO orders"));
  // The writer reports it too, and goes on.
  for (int i = 0; i < 20; ++i) store->on_cycle(cycle_event());
  store->flush();
  const WriterStats s = store->writer_stats();
  EXPECT_GT(s.failed, 0u);
  EXPECT_THAT(s.last_error, HasSubstr("full"));
  // Reads still work, and the file is sound.
  EXPECT_TRUE(store->orders().list().ok());
  EXPECT_EQ(ok(store->integrity_check()), "ok");
}

TEST(Errors, ALockedDatabaseIsReportedAfterTheBusyTimeout) {
  testing::TempDb tmp("locked");
  auto store = testing::open_store({.path = tmp.path(), .busy_timeout_ms = 50});
  ok(store->runs().start("supermarket", "paper"));
  auto other = sqlite::Database::open(tmp.path(), 50);
  sqlite::Transaction hold(other,
                           sqlite::Transaction::Mode::kImmediate);  // another writer holds the lock
  const auto r = store->orders().create("soda", "kiosk");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().str(), HasSubstr("locked"));
  // Readers are not blocked by a writer in WAL mode.
  EXPECT_TRUE(store->orders().list().ok());
}

}  // namespace
}  // namespace situate
