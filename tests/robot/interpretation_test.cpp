// Interpretation of transcriptions into the task structure's terms: requests and reports in
// the domain's own words, and a clarification request (never a guess) for what it does not know.
#include "robot/interpretation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> meaning(const Interpretation& r) {
  std::vector<std::string> out;
  for (const auto& t : r.meaning) out.push_back(t.str());
  return out;
}

class InterpretationTest : public ::testing::Test {
 protected:
  Domain domain = testing::shipped_domain("supermarket");
};

TEST_F(InterpretationTest, RequestsInEverydayWords) {
  EXPECT_THAT(meaning(interpret(domain, "bring me a soda please")), ElementsAre("request(soda)"));
  EXPECT_THAT(meaning(interpret(domain, "Could I have some SOUP?")), ElementsAre("request(soup)"));
  EXPECT_THAT(meaning(interpret(domain, "sodas")), ElementsAre("request(soda)"));
  EXPECT_THAT(meaning(interpret(domain, "I'd like a beer and the biscuits")),
              ElementsAre("request(beer)", "request(biscuits)"));
}

TEST_F(InterpretationTest, ReportsNameTheirPlaceInAnyOfItsSpokenForms) {
  EXPECT_THAT(meaning(interpret(domain, "I put the beer on shelf one")), ElementsAre("report(beer,shelf1)"));
  EXPECT_THAT(meaning(interpret(domain, "i placed soup on shelf 2")), ElementsAre("report(soup,shelf2)"));
  EXPECT_THAT(meaning(interpret(domain, "I left the biscuits on the third shelf")),
              ElementsAre("report(biscuits,shelf3)"));
  EXPECT_THAT(meaning(interpret(domain, "I have put soup and beer on the drinks shelf")),
              ElementsAre("report(soup,shelf1)", "report(beer,shelf1)"));
}

TEST_F(InterpretationTest, UnknownWordsGetAClarificationNotAGuess) {
  const auto r = interpret(domain, "bring me a sodaa");
  EXPECT_FALSE(r.understood());
  EXPECT_THAT(r.unknown, ElementsAre("sodaa"));
  EXPECT_THAT(r.clarification, HasSubstr("'sodaa'"));
  // Even beside a known item: the unknown word might change what is meant.
  const auto two = interpret(domain, "bring me a diet soda");
  EXPECT_FALSE(two.understood());
  EXPECT_THAT(two.unknown, ElementsAre("diet"));
  EXPECT_THAT(interpret(domain, "caviar and truffles").clarification, HasSubstr("'caviar' and 'truffles'"));
}

TEST_F(InterpretationTest, WhatCannotBeARequestOrAReportIsAskedAbout) {
  EXPECT_THAT(interpret(domain, "bring me").clarification, HasSubstr("What would you like"));
  EXPECT_THAT(interpret(domain, "I put the soda").clarification, HasSubstr("Where did you put it"));
  EXPECT_THAT(interpret(domain, "I put it on shelf one").clarification, HasSubstr("What did you put"));
  EXPECT_THAT(interpret(domain, "I put soda on shelf one and shelf two").clarification, HasSubstr("Which place"));
  EXPECT_FALSE(interpret(domain, "").understood());
  EXPECT_FALSE(interpret(domain, "?!  ...").understood());
  EXPECT_FALSE(interpret(domain, std::string(kMaxTranscriptBytes + 1, 'a')).understood());
}

// The vocabulary is the domain's: another domain's items and places, with multi-word names.
TEST(InterpretationOfAnyDomain, MultiWordItemsAndNumberedPlaces) {
  Domain d;
  d.locations = {{"aisle4"}, {"counter"}};
  d.categories = {{"dairy", "aisle4"}};
  d.items = {{"orange_juice", "dairy", {}}, {"orange", "dairy", {}}};
  EXPECT_THAT(meaning(interpret(d, "get me an orange juice")), ElementsAre("request(orange_juice)"));
  EXPECT_THAT(meaning(interpret(d, "an orange")), ElementsAre("request(orange)"));
  EXPECT_THAT(meaning(interpret(d, "I put two oranges on aisle four")), ElementsAre("report(orange,aisle4)"));
  EXPECT_THAT(meaning(interpret(d, "I stocked orange juice in the dairy aisle")),
              ElementsAre("report(orange_juice,aisle4)"));
}

}  // namespace
}  // namespace situate
