// The SQLite wrapper reports errors with the SQL and SQLite's message; the schema is created
// at the latest version and an older database is migrated in place, keeping its rows.
#include "storage/schema.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "storage/sqlite.hpp"
#include "storage/store.hpp"
#include "tests/storage/temp_db.hpp"

namespace situate {
namespace {

using ::testing::HasSubstr;

TEST(Sqlite, ErrorsCarryTheSqlAndSqlitesMessage) {
  testing::TempDb tmp("errors");
  auto db = sqlite::Database::open(tmp.path(), 100);
  try {
    db.exec("CREATE TABLE t(x INTEGER NOT NULL)");
    db.prepare("INSERT INTO t(x) VALUES (NULL)").run();
    FAIL() << "expected a constraint error";
  } catch (const sqlite::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("NOT NULL constraint failed: t.x"));
    EXPECT_THAT(e.sql(), HasSubstr("INSERT INTO t(x)"));
    EXPECT_FALSE(e.is_full());
  }
  try {
    db.prepare("SELEKT 1");
    FAIL() << "expected a syntax error";
  } catch (const sqlite::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("syntax error"));
    EXPECT_EQ(e.sql(), "SELEKT 1");
  }
}

TEST(Sqlite, TransactionRollsBackWhenNotCommitted) {
  testing::TempDb tmp("rollback");
  auto db = sqlite::Database::open(tmp.path(), 100);
  db.exec("CREATE TABLE t(x)");
  {
    sqlite::Transaction tx(db);
    db.prepare("INSERT INTO t VALUES (?1)").bind(1, 7).run();
  }
  EXPECT_FALSE(db.in_transaction());
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM t"), 0);
  {
    sqlite::Transaction tx(db);
    db.prepare("INSERT INTO t VALUES (?1)").bind(1, std::string("x")).run();
    tx.commit();
  }
  EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM t"), 1);
}

TEST(Schema, FreshDatabaseGetsTheLatestVersionInWalMode) {
  testing::TempDb tmp("fresh");
  auto store = Store::open({.path = tmp.path()});
  ASSERT_TRUE(store.ok()) << store.error().str();
  EXPECT_EQ((*store)->schema_version(), storage::latest_schema_version());
  auto db = sqlite::Database::open(tmp.path(), 1000);
  EXPECT_EQ(db.query_text("PRAGMA journal_mode"), "wal");
  for (const char* table : {"runs", "cycles", "events", "orders", "help_requests"})
    EXPECT_EQ(
        db.prepare(std::string("SELECT COUNT(*) FROM sqlite_master WHERE name = '") + table + "'")
            .step(),
        true);
  EXPECT_EQ(
      db.query_int(
          "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'help_requests'"),
      1);
}

TEST(Schema, VersionOneDatabaseIsMigratedKeepingItsRows) {
  testing::TempDb tmp("v1");
  {
    auto db = sqlite::Database::open(tmp.path(), 1000);
    EXPECT_EQ(storage::migrate(db, 1), 0);
    ASSERT_EQ(db.query_int("PRAGMA user_version"), 1);
    EXPECT_EQ(db.query_int("SELECT COUNT(*) FROM sqlite_master WHERE name = 'help_requests'"), 0);
    db.exec(
        "INSERT INTO runs(started, domain, world, config) VALUES (1, 'supermarket', 'paper', "
        "'{}')");
    db.exec(
        "INSERT INTO orders(run_id, item, status, created, updated) VALUES (1, 'soda', 'accepted', "
        "2, 2)");
  }
  auto store = Store::open({.path = tmp.path()});
  ASSERT_TRUE(store.ok()) << store.error().str();
  EXPECT_EQ((*store)->schema_version(), storage::latest_schema_version());
  auto order = (*store)->orders().get(1);
  ASSERT_TRUE(order.ok()) << order.error().str();
  ASSERT_TRUE(order->has_value());
  EXPECT_EQ((*order)->item, "soda");
  EXPECT_EQ((*order)->client_role, "");  // the column v2 added, with its default
  EXPECT_EQ((*order)->client, "");       // and v3's
  auto help = (*store)->help().list();
  ASSERT_TRUE(help.ok()) << help.error().str();
  EXPECT_TRUE(help->empty());
  // The newest run stays current, so a restarted server logs on under it.
  EXPECT_EQ((*store)->runs().current(), 1);
}

TEST(Schema, MigratingTwiceIsANoOp) {
  testing::TempDb tmp("twice");
  auto db = sqlite::Database::open(tmp.path(), 1000);
  EXPECT_EQ(storage::migrate(db), 0);
  EXPECT_EQ(storage::migrate(db), storage::latest_schema_version());
  EXPECT_EQ(db.query_int("PRAGMA user_version"), storage::latest_schema_version());
}

TEST(Schema, NewerDatabaseIsRefusedNotDowngraded) {
  testing::TempDb tmp("newer");
  {
    auto db = sqlite::Database::open(tmp.path(), 1000);
    db.exec("PRAGMA user_version = 99");
  }
  auto store = Store::open({.path = tmp.path()});
  ASSERT_FALSE(store.ok());
  EXPECT_THAT(store.error().str(), HasSubstr("newer than this program"));
}

TEST(Schema, NotADatabaseIsAnError) {
  testing::TempDb tmp("garbage");
  { std::ofstream(tmp.path()) << std::string(8192, 'x'); }
  auto store = Store::open({.path = tmp.path()});
  ASSERT_FALSE(store.ok());
  EXPECT_THAT(store.error().str(), HasSubstr("not a database"));
}

}  // namespace
}  // namespace situate
