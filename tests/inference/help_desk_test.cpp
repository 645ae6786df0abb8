// The help desk on its own: ids, at most one request pending, answers and expiry reported,
// and the question a situation asks.
#include "inference/task/help_desk.hpp"

#include <gtest/gtest.h>

#include "schemas/task_io.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

TEST(HelpDesk, ARequestIsAnsweredOnceAndReported) {
  RecordingSink sink;
  HelpDesk desk(sink);
  EXPECT_FALSE(desk.pending());
  const HelpRequest& r = desk.ask("fetch", "find", Term("where", {Term("soda")}), "lost it");
  EXPECT_EQ(r.id, 1u);
  ASSERT_TRUE(desk.pending());
  EXPECT_EQ(desk.pending()->situation, "find");
  EXPECT_FALSE(desk.answer(2, Term("give_up")));  // no such request: nothing changes
  EXPECT_FALSE(desk.answer(1, Term("at", {Term("soda"), Term("X")})));  // not ground
  ASSERT_TRUE(desk.pending());
  const auto question = desk.answer(1, parse_term("at(soda,shelf3)").value());
  ASSERT_TRUE(question);
  EXPECT_EQ(*question, Term("where", {Term("soda")}));
  EXPECT_FALSE(desk.pending());
  EXPECT_FALSE(desk.answer(1, Term("give_up")));  // answered already
  const auto events = sink.all<HelpEvent>();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_FALSE(events[0].answered);
  EXPECT_TRUE(events[1].answered);
  EXPECT_EQ(events[1].answer.str(), "at(soda,shelf3)");
  EXPECT_FALSE(events[1].expired);
}

TEST(HelpDesk, AnExpiredRequestIsGivenUp) {
  RecordingSink sink;
  HelpDesk desk(sink);
  desk.ask("main", "a", Term("help", {Term("a")}), "first");
  ASSERT_TRUE(desk.expire(1));
  EXPECT_EQ(desk.ask("main", "b", Term("help", {Term("b")}), "second").id,
            2u);  // ids go on
  EXPECT_FALSE(desk.expire(1));
  const auto events = sink.all<HelpEvent>();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_TRUE(events[1].expired);
  EXPECT_EQ(events[1].answer, Term("give_up"));
  EXPECT_EQ(events[2].request.id, 2u);
}

TEST(HelpDesk, ASituationAboutAnItemAsksWhereItIs) {
  const Domain domain = testing::shipped_domain("supermarket");
  Situation s;
  s.id = "find";
  s.command = parse_term("search(X)").value();
  Bindings b;
  b.bind("X", Term("soda.2"));
  EXPECT_EQ(help_question(domain, s, b), Term("where", {Term("soda.2")}));
  b = Bindings{};
  b.bind("X", Term("shelf1"));
  EXPECT_EQ(help_question(domain, s, b), Term("help", {Term("find")}));
  s.command.reset();
  EXPECT_EQ(help_question(domain, s, b), Term("help", {Term("find")}));
}

}  // namespace
}  // namespace situate
