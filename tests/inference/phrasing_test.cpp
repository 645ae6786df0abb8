// The specification module's words: the shipped domains' phrases for every say(T) of their
// tasks, the defaults for a term with no phrase, the faults a template can have, and an
// order's outcome as its customer reads it (never the dialogue manager's trace).
#include "inference/phrasing.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

Term t(std::string_view s) {
  return parse_term(s).value();
}

Domain small_store() {
  Domain d;
  d.locations = {{"counter", {}}, {"aisle7", {}}};
  d.items = {{"orange_juice", "drinks", {}}, {"soda", "drinks", {}}};
  return d;
}

TEST(Phrasing, TheSupermarketSaysItsPhrases) {
  const Domain d = testing::shipped_domain("supermarket");
  EXPECT_EQ(sentence(d, t("i_will_bring_you(soda.2)")), "I will bring you the soda.");
  EXPECT_EQ(sentence(d, t("sorry_we_are_out_of(biscuits)")), "Sorry, we are out of biscuits.");
  EXPECT_EQ(sentence(d, t("noted(beer,shelf1)")), "Thank you: the beer is on shelf 1.");
  // The closer pattern wins over noted(I,L).
  EXPECT_EQ(sentence(d, t("noted(soup,warehouse)")), "Thank you: the soup is in the warehouse.");
}

TEST(Phrasing, ATermWithNoPhraseIsSaidInPlainWords) {
  Domain d = small_store();
  EXPECT_EQ(sentence(d, t("looking_for(orange_juice)")), "Looking for orange juice.");
  EXPECT_EQ(sentence(d, t("going_to(aisle7)")), "Going to aisle 7.");
  EXPECT_EQ(sentence(d, t("please_help_me(where(soda))")), "Please help me where soda.");
  d.phrases = {{t("ready(I)"), "{I} is ready at the counter."}};
  EXPECT_EQ(sentence(d, t("ready(orange_juice)")), "Orange juice is ready at the counter.");
}

TEST(Phrasing, EverySayOfTheShippedTasksHasAPhrase) {
  const std::regex say(R"(say\(([^"]*)\))");
  for (const std::string name : {"supermarket", "ward", "puddle"}) {
    const Domain d = testing::shipped_domain(name);
    std::ifstream in(testing::source_path("inference/domains/" + name + "/task.json"));
    std::ostringstream read;
    read << in.rdbuf();
    const std::string text = read.str();
    std::set<std::string> said;
    for (auto m = std::sregex_iterator(text.begin(), text.end(), say); m != std::sregex_iterator();
         ++m)
      said.insert((*m)[1]);
    ASSERT_GE(said.size(), 5u) << name;
    for (const auto& s : said) {
      // Ground it as the task would: each variable an item of the domain, a room for Room.
      Term term = t(s);
      Bindings b;
      for (const auto& v : variables_of(term))
        b.bind(v, Term(v == "Room" || v == "L" ? d.locations.back().id : d.items.front().id));
      term = substitute(term, b);
      const std::string out = sentence(d, term);
      EXPECT_NE(out, "") << name << ": " << s;
      bool phrased = false;
      for (const auto& p : d.phrases) {
        Bindings m;
        phrased = phrased || match(p.pattern, term, m);
      }
      EXPECT_TRUE(phrased) << name << ": no phrase for " << term.str() << ", said as " << out;
      EXPECT_THAT(out, Not(HasSubstr("_"))) << out;
      EXPECT_THAT(out, Not(HasSubstr("{"))) << out;
    }
  }
}

TEST(Phrasing, ATemplateNamesOnlyThePatternsVariables) {
  EXPECT_EQ(phrase_fault({t("noted(I,L)"), "Noted the {I} at {L}."}), "");
  EXPECT_THAT(phrase_fault({t("i_will_bring_you(I)"), "I will bring you the {Item}."}),
              HasSubstr("'{Item}' names no variable of 'i_will_bring_you(I)' (its variables: I)"));
  EXPECT_THAT(phrase_fault({t("goodbye"), "Bye {I}."}), HasSubstr("it has none"));
  EXPECT_THAT(phrase_fault({t("f(I)"), "the {i}"}), HasSubstr("'{i}' names no variable"));
  EXPECT_THAT(phrase_fault({t("f(_)"), "the {_}"}), HasSubstr("'{_}' names no variable"));
  EXPECT_THAT(phrase_fault({t("f(I)"), "the {I"}), HasSubstr("column 5 is never closed"));
  EXPECT_THAT(phrase_fault({t("f(I)"), "the I}"}), HasSubstr("'}' at column 6 closes no '{'"));
}

TEST(Phrasing, WhatEndedAnOrderIsReadFromTheTrace) {
  EXPECT_EQ(order_end("expectation lost(Item) met by lost(biscuits) in fetch: no hypothesis left: "
                      "biscuits is nowhere it could be"),
            t("lost(biscuits)"));
  EXPECT_EQ(order_end("expectation gave_up met by gave_up in fetch"), t("gave_up"));
  EXPECT_EQ(order_end("cancelled by the operator while it waited"), t("cancelled"));
  EXPECT_EQ(order_end("the operator reset the world to paper"), t("reset"));
  EXPECT_EQ(order_end("no expectation is met by request(soda.2), in wait"), t("request(soda.2)"));
  EXPECT_EQ(order_end("the robot stopped"), std::nullopt);
  EXPECT_EQ(order_end("expectation X met by Bad( in s"), std::nullopt);
}

TEST(Phrasing, AnOrdersOutcomeIsASentenceForItsCustomer) {
  const Domain shop = testing::shipped_domain("supermarket");
  const std::string lost =
      "expectation lost(Item) met by lost(biscuits) in fetch: no hypothesis left: biscuits is "
      "nowhere it could be";
  EXPECT_EQ(order_sentence(shop, "biscuits", "failed", lost), "Sorry, we are out of biscuits.");
  EXPECT_EQ(order_sentence(shop, "soda", "failed", "expectation gave_up met by gave_up in fetch"),
            "Sorry, I could not bring you the soda.");
  EXPECT_EQ(order_sentence(shop, "soda", "failed", "cancelled by the operator while it waited"),
            "Your order for the soda was cancelled.");
  EXPECT_EQ(order_sentence(shop, "soda", "delivered", "expectation delivered(Item) met by ..."),
            "Here is your soda. Enjoy!");
  EXPECT_EQ(order_sentence(shop, "soda", "accepted", ""),
            "Your order for the soda is in the queue.");
  // The ward's own failure phrase for any end, yet a cancellation said as one.
  const Domain ward = testing::shipped_domain("ward");
  EXPECT_EQ(order_sentence(ward, "lab_results", "failed", "expectation gave_up met by gave_up"),
            "Sorry, I could not deliver the lab results.");
  EXPECT_EQ(order_sentence(ward, "insulin", "failed", "cancelled by the operator"),
            "Your order for the insulin was cancelled.");
  // A domain with no phrases at all: the defaults, never the trace.
  const Domain bare = small_store();
  EXPECT_EQ(order_sentence(bare, "orange_juice", "failed", lost),
            "Sorry, I could not bring you the orange juice.");
  EXPECT_EQ(order_sentence(bare, "soda", "on_hold", ""), "Your order for the soda is on hold.");
}

}  // namespace
}  // namespace situate
