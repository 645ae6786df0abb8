// The orders table: written durably before the 202, its status from the server and from the
// dialogue manager (through the writer), the pending ones found and failed on restart.
#include "storage/order_repository.hpp"

#include <gtest/gtest.h>

#include <string>

#include "tests/storage/store_support.hpp"

namespace situate {
namespace {

using testing::ok;

TEST(Orders, RoundTripAndPendingOnRestart) {
  testing::TempDb tmp("orders");
  std::int64_t soda = 0, beer = 0, soup = 0;
  {
    auto store = testing::open_store({.path = tmp.path()});
    EXPECT_FALSE(store->orders().create("soda", "kiosk").ok()) << "no run yet";
    ok(store->runs().start("supermarket", "paper"));
    soda = ok(store->orders().create("soda", "kiosk")).id;
    beer = ok(store->orders().create("beer", "operator")).id;
    soup = ok(store->orders().create("soup", "kiosk")).id;
    EXPECT_EQ(ok(store->orders().get(soda))->status, "accepted");
    EXPECT_EQ(ok(store->orders().get(beer))->client_role, "operator");
    const OrderRecord o = ok(store->orders().update(beer, "in_progress"));
    EXPECT_EQ(o.status, "in_progress");
    EXPECT_GE(o.updated_ms, o.created_ms);
    EXPECT_FALSE(store->orders().update(999, "failed").ok());
    // The dialogue manager's status goes through the writer.
    store->on_order({OrderId::stored(soup), Term("request", {Term("soup")}), "delivered",
                     "handed to the customer"});
    ASSERT_TRUE(store->flush());
    EXPECT_EQ(ok(store->orders().get(soup))->status, "delivered");
    EXPECT_EQ(ok(store->orders().get(soup))->reason, "handed to the customer");
    EXPECT_EQ(ok(store->orders().list({.status = "delivered"})).size(), 1u);
    EXPECT_EQ(ok(store->orders().list()).size(), 3u);
  }
  auto store = testing::open_store({.path = tmp.path()});
  const auto pending = ok(store->orders().pending());
  ASSERT_EQ(pending.size(), 2u);
  EXPECT_EQ(pending[0].id, soda);
  EXPECT_EQ(pending[1].id, beer);
  const auto failed = ok(store->orders().fail_pending("the server restarted before delivery"));
  ASSERT_EQ(failed.size(), 2u);
  EXPECT_EQ(failed[0].status, "failed");
  EXPECT_EQ(failed[0].reason, "the server restarted before delivery");
  EXPECT_TRUE(ok(store->orders().pending()).empty());
  // Ids are never reused.
  EXPECT_GT(ok(store->orders().create("biscuits", "kiosk")).id, soup);
}

// On the request connection alone, no store and no writer thread: the repository's own SQL,
// and the writer's status update on a second connection.
TEST(Orders, TheRepositoryOnItsOwn) {
  testing::BareDb bare("orders_alone");
  OrderRepository orders(bare.db());
  const OrderRecord soda = ok(orders.create("soda", "kiosk", "kiosk-1"));
  EXPECT_EQ(soda.run_id, 1);
  EXPECT_EQ(soda.client, "kiosk-1");
  const OrderRecord beer = ok(orders.create("beer", "operator"));
  EXPECT_GT(beer.id, soda.id);
  // Newest first; filtered by run and status; bounded by the limit.
  const auto all = ok(orders.list());
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, beer.id);
  EXPECT_EQ(ok(orders.list({.run_id = 2, .status = ""})).size(), 0u);
  EXPECT_EQ(ok(orders.list({.status = "", .limit = 1})).size(), 1u);
  {
    auto writer = bare.writer();
    storage::set_order_status(writer, soda.id, "delivered", "handed over", 42);
    storage::set_order_status(writer, 999, "failed", "no such order", 42);  // changes nothing
  }
  const OrderRecord got = *ok(orders.get(soda.id));
  EXPECT_EQ(got.status, "delivered");
  EXPECT_EQ(got.reason, "handed over");
  EXPECT_EQ(got.updated_ms, 42);
  EXPECT_EQ(ok(orders.list({.status = "delivered"})).size(), 1u);
  // Only beer is pending: failing the pending ones leaves a delivered order as it was.
  const auto failed = ok(orders.fail_pending("reset"));
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].id, beer.id);
  EXPECT_EQ(ok(orders.get(soda.id))->status, "delivered");
  auto reader = bare.writer();
  const auto exported = storage::orders_of_run(reader, 1);
  ASSERT_EQ(exported.size(), 2u);
  EXPECT_EQ(exported[0]["id"], soda.id);  // oldest first
  EXPECT_EQ(exported[1]["status"], "failed");
}

}  // namespace
}  // namespace situate
