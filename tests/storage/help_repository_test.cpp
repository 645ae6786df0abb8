// The help requests: one row however often a request is told, answered once, expired when
// nobody answered; written by the request connection or by the writer, whichever is first.
#include "storage/help_repository.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/storage/store_support.hpp"

namespace situate {
namespace {

using ::testing::HasSubstr;
using testing::ok;

HelpEvent where_soda(std::uint64_t id = 1) {
  return {{id, "serve", "find_item", Term("where", {Term("soda")}), "soda is nowhere"}, false, {}};
}

TEST(Help, RequestsAndAnswersThroughTheStore) {
  testing::TempDb tmp("help");
  auto store = testing::open_store({.path = tmp.path()});
  ok(store->runs().start("supermarket", "paper"));
  const HelpEvent asked = where_soda();
  store->on_help(asked);
  store->on_help(asked);  // the same request twice is one row
  ASSERT_TRUE(store->flush());
  auto pending = ok(store->help().list({.status = "pending"}));
  ASSERT_EQ(pending.size(), 1u);
  EXPECT_EQ(pending[0].question, "where(soda)");
  EXPECT_EQ(pending[0].request_id, 1);
  EXPECT_FALSE(pending[0].answer.has_value());
  const HelpRecord h = ok(store->help().answer(pending[0].id, "at(soda,shelf3)"));
  EXPECT_EQ(h.status, "answered");
  EXPECT_EQ(h.answer, "at(soda,shelf3)");
  EXPECT_TRUE(h.answered_ms.has_value());
  EXPECT_THAT(store->help().answer(pending[0].id, "give_up").error().str(),
              HasSubstr("not pending"));
  EXPECT_THAT(store->help().answer(77, "give_up").error().str(), HasSubstr("no help request 77"));
  // The dialogue manager then reports the answer it took; the row keeps its first answer time.
  HelpEvent answered = asked;
  answered.answered = true;
  answered.answer = *parse_term("at(soda,shelf3)");
  store->on_help(answered);
  ASSERT_TRUE(store->flush());
  const auto got = ok(store->help().get(h.id));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->answered_ms, h.answered_ms);
  EXPECT_TRUE(ok(store->help().list({.status = "pending"})).empty());
  const auto events = ok(store->log().events_since(0));
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[2].payload["help_id"], h.id);
}

// On the request connection alone, no store and no writer thread.
TEST(Help, TheRepositoryOnItsOwn) {
  {
    testing::BareDb no_run("help_no_run", /*with_run=*/false);
    HelpRepository help(no_run.db());
    EXPECT_THAT(help.record(where_soda()).error().str(), HasSubstr("no run started"));
  }
  testing::BareDb bare("help_alone");
  HelpRepository help(bare.db());
  // record() writes at once and answers the row's id; told again (or by the writer's
  // connection), it is the same row.
  const std::int64_t first = ok(help.record(where_soda(1)));
  EXPECT_EQ(ok(help.record(where_soda(1))), first);
  {
    auto writer = bare.writer();
    EXPECT_EQ(storage::upsert_help(writer, 1, where_soda(1), 5), first);
  }
  const std::int64_t second = ok(help.record(where_soda(2)));
  EXPECT_NE(second, first);
  EXPECT_EQ(ok(help.list()).size(), 2u);
  EXPECT_EQ(ok(help.list())[0].id, second);  // newest first
  // Expired once, only while pending; an expired request takes no answer.
  EXPECT_TRUE(ok(help.expire(first)));
  EXPECT_FALSE(ok(help.expire(first)));
  const HelpRecord expired = *ok(help.get(first));
  EXPECT_EQ(expired.status, "expired");
  EXPECT_EQ(expired.answer, "give_up");
  EXPECT_THAT(help.answer(first, "at(soda,shelf3)").error().str(), HasSubstr("is expired"));
  EXPECT_EQ(ok(help.list({.status = "pending"})).size(), 1u);
  EXPECT_FALSE(ok(help.get(999)).has_value());
}

}  // namespace
}  // namespace situate
