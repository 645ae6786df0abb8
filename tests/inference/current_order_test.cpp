// The order being served on its own: what each status change reports and when an order ends.
#include "inference/task/current_order.hpp"

#include <gtest/gtest.h>

namespace situate {
namespace {

TEST(CurrentOrder, DeliveredAndFailedEndIt) {
  RecordingSink sink;
  CurrentOrder order(sink);
  order.heard({Term("request", {Term("soda")}), "7"});
  order.update("in_progress", "on its way");
  EXPECT_EQ(order.current().order_id, "7");
  order.update("delivered", "handed over");
  EXPECT_TRUE(order.current().order_id.empty());
  const auto events = sink.all<OrderEvent>();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].order_id, "7");
  EXPECT_EQ(events[0].status, "in_progress");
  EXPECT_EQ(events[1].status, "delivered");
  EXPECT_EQ(events[1].content.str(), "request(soda)");
  EXPECT_EQ(events[1].reason, "handed over");
  order.heard({Term("request", {Term("beer")}), "9"});
  order.update("failed", "none left");
  EXPECT_TRUE(order.current().order_id.empty());
  EXPECT_EQ(sink.all<OrderEvent>().back().order_id, "9");
}

TEST(CurrentOrder, WhatNobodyExpectedFailsAnOrderOnly) {
  RecordingSink sink;
  CurrentOrder order(sink);
  order.heard({Term("hello"), ""});  // no order
  order.not_understood("nothing expected hello");
  EXPECT_TRUE(sink.all<OrderEvent>().empty());
  order.heard({Term("request", {Term("caviar")}), "8"});
  order.not_understood("nothing expected request(caviar)");
  EXPECT_TRUE(order.current().order_id.empty());
  const auto events = sink.all<OrderEvent>();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].order_id, "8");
  EXPECT_EQ(events[0].status, "failed");
}

}  // namespace
}  // namespace situate
