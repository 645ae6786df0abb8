// Interpretation of transcriptions into the task structure's terms: requests (one per unit),
// reports and questions in the domain's own words, and a clarification request (never a
// guess) for what it does not know. On the supermarket, the ward and the puddle, so that
// nothing is tuned to one domain.
#include "robot/interpretation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::Each;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;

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
  EXPECT_EQ(interpret(domain, "bring me a soda please").kind, Utterance::kRequest);
}

// One request term per unit: numbers in words and digits, "a couple of"; "a" is one.
TEST_F(InterpretationTest, QuantitiesAreOneRequestPerUnit) {
  EXPECT_THAT(meaning(interpret(domain, "could I get two sodas and a beer?")),
              ElementsAre("request(soda)", "request(soda)", "request(beer)"));
  EXPECT_THAT(meaning(interpret(domain, "2 sodas")), ElementsAre("request(soda)", "request(soda)"));
  EXPECT_THAT(meaning(interpret(domain, "bring me three beers and one soup")),
              ElementsAre("request(beer)", "request(beer)", "request(beer)", "request(soup)"));
  EXPECT_THAT(meaning(interpret(domain, "a couple of biscuits please")),
              ElementsAre("request(biscuits)", "request(biscuits)"));
  EXPECT_EQ(interpret(domain, "ten sodas").meaning.size(), 10u);
  EXPECT_EQ(interpret(domain, "I want 4 beers and 6 sodas").meaning.size(), 10u);
  // A place's number is the place's, not a quantity.
  EXPECT_THAT(meaning(interpret(domain, "bring me the soup from shelf two")),
              ElementsAre("request(soup)"));
}

TEST_F(InterpretationTest, TooManyOrHowManyIsAskedBack) {
  for (const char* s : {"eleven sodas", "bring me 11 beers", "six sodas and five beers",
                        "a dozen beers", "99999999999999999999 sodas"}) {
    const auto r = interpret(domain, s);
    EXPECT_FALSE(r.understood()) << s;
    EXPECT_EQ(r.kind, Utterance::kRequest) << s;
    EXPECT_THAT(r.clarification, HasSubstr("at most " + std::to_string(kMaxUnits))) << s;
  }
  EXPECT_THAT(interpret(domain, "bring me two").clarification, HasSubstr("Two of what?"));
  EXPECT_THAT(interpret(domain, "zero sodas").clarification, HasSubstr("How many"));
  // Named twice: asked, neither added up nor dropped.
  EXPECT_THAT(interpret(domain, "a soda and a soda").clarification, HasSubstr("more than once"));
}

// Saying where something is is a report, never an order.
TEST_F(InterpretationTest, StatementsOfWhereSomethingIsAreReports) {
  const auto r = interpret(domain, "the cereal is on shelf two");
  EXPECT_EQ(r.kind, Utterance::kReport);
  EXPECT_THAT(meaning(r), ElementsAre("report(cereal,shelf2)"));
  EXPECT_THAT(meaning(interpret(domain, "soup's on shelf 2")), ElementsAre("report(soup,shelf2)"));
  EXPECT_THAT(meaning(interpret(domain, "there are two beers and a soda on the drinks shelf")),
              ElementsAre("report(beer,shelf1)", "report(soda,shelf1)"));
  EXPECT_THAT(meaning(interpret(domain, "the biscuits are kept in the warehouse")),
              ElementsAre("report(biscuits,warehouse)"));
  // Where it is, unsaid: asked, not made an order.
  const auto where = interpret(domain, "the soda is here");
  EXPECT_FALSE(where.understood());
  EXPECT_EQ(where.kind, Utterance::kReport);
  EXPECT_THAT(where.clarification, HasSubstr("where is the soda"));
  // An item and a place and no verb: to bring, or there? Asked.
  const auto bare = interpret(domain, "the cereal on shelf two");
  EXPECT_FALSE(bare.understood());
  EXPECT_THAT(bare.clarification, HasSubstr("bring the cereal, or are you telling me where it is"));
}

TEST_F(InterpretationTest, QuestionsAskWhereThingsAre) {
  for (const auto& [said, term] : std::vector<std::pair<std::string, std::string>>{
           {"where is the soup?", "where(soup)"},
           {"do you have beer?", "where(beer)"},
           {"is there any soda?", "where(soda)"},
           {"Where's the cereal", "where(cereal)"},
           {"excuse me, are there biscuits", "where(biscuits)"},
           {"which shelf is the soup on", "where(soup)"},
           {"where can I get a soda?", "where(soda)"},
           {"have you got any sodas?", "where(soda)"},
           {"how many beers do you have", "where(beer)"},
           {"I'm looking for the soup", "where(soup)"},
           {"the cereal is on shelf two?", "where(cereal)"},
           {"soup?", "where(soup)"},
           {"did you put the beer on shelf one?", "where(beer)"},
           {"what is on shelf two?", "what_at(shelf2)"}}) {
    const auto r = interpret(domain, said);
    EXPECT_EQ(r.kind, Utterance::kQuestion) << said;
    EXPECT_THAT(meaning(r), ElementsAre(term)) << said;
  }
  EXPECT_THAT(meaning(interpret(domain, "where are the soup and the beer?")),
              ElementsAre("where(soup)", "where(beer)"));
  const auto what = interpret(domain, "what?");
  EXPECT_FALSE(what.understood());
  EXPECT_EQ(what.kind, Utterance::kQuestion);
  EXPECT_THAT(what.clarification, HasSubstr("where something is"));
  // A polite request is not a question.
  EXPECT_EQ(interpret(domain, "can you bring me a soda?").kind, Utterance::kRequest);
  EXPECT_EQ(interpret(domain, "would you get me the soup?").kind, Utterance::kRequest);
  EXPECT_EQ(interpret(domain, "bring me the soda which is on shelf one").kind, Utterance::kRequest);
}

// Whatever a statement or a question says, it has no request term.
TEST_F(InterpretationTest, StatementsAndQuestionsNeverOrder) {
  for (const char* s :
       {"the cereal is on shelf two", "two sodas are on shelf one", "where is the soup?",
        "do you have beer?", "is there any soda?", "is there soda on shelf one?",
        "do you have two sodas?", "I put three beers on shelf one", "what's on the drinks shelf",
        "where do I get two sodas", "soda on shelf one", "the soda is for me"}) {
    const auto r = interpret(domain, s);
    EXPECT_NE(r.kind, Utterance::kRequest) << s;
    EXPECT_THAT(meaning(r), Each(Not(StartsWith("request(")))) << s;
  }
}

TEST_F(InterpretationTest, ReportsNameTheirPlaceInAnyOfItsSpokenForms) {
  EXPECT_THAT(meaning(interpret(domain, "I put the beer on shelf one")),
              ElementsAre("report(beer,shelf1)"));
  EXPECT_THAT(meaning(interpret(domain, "i placed soup on shelf 2")),
              ElementsAre("report(soup,shelf2)"));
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
  EXPECT_THAT(interpret(domain, "caviar and truffles").clarification,
              HasSubstr("'caviar' and 'truffles'"));
}

TEST_F(InterpretationTest, WhatCannotBeARequestOrAReportIsAskedAbout) {
  EXPECT_THAT(interpret(domain, "bring me").clarification, HasSubstr("What would you like"));
  EXPECT_THAT(interpret(domain, "I put the soda").clarification, HasSubstr("Where did you put it"));
  EXPECT_THAT(interpret(domain, "I put it on shelf one").clarification,
              HasSubstr("What did you put"));
  EXPECT_THAT(interpret(domain, "I put soda on shelf one and shelf two").clarification,
              HasSubstr("Which place"));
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
  EXPECT_THAT(meaning(interpret(d, "get me an orange juice")),
              ElementsAre("request(orange_juice)"));
  EXPECT_THAT(meaning(interpret(d, "an orange")), ElementsAre("request(orange)"));
  EXPECT_THAT(meaning(interpret(d, "I put two oranges on aisle four")),
              ElementsAre("report(orange,aisle4)"));
  EXPECT_THAT(meaning(interpret(d, "I stocked orange juice in the dairy aisle")),
              ElementsAre("report(orange_juice,aisle4)"));
  EXPECT_THAT(
      meaning(interpret(d, "three orange juices")),
      ElementsAre("request(orange_juice)", "request(orange_juice)", "request(orange_juice)"));
  EXPECT_THAT(meaning(interpret(d, "where are the oranges")), ElementsAre("where(orange)"));
}

TEST(InterpretationOfAnyDomain, PluralsOfTheDomainsNouns) {
  Domain d;
  d.items = {{"battery", "", {}}, {"glass", "", {}}, {"knife", "", {}}, {"key", "", {}}};
  EXPECT_THAT(meaning(interpret(d, "two batteries")),
              ElementsAre("request(battery)", "request(battery)"));
  EXPECT_THAT(meaning(interpret(d, "2 glasses")), ElementsAre("request(glass)", "request(glass)"));
  EXPECT_THAT(meaning(interpret(d, "bring me a knife and two knives")),
              IsEmpty());  // named twice: asked
  EXPECT_THAT(meaning(interpret(d, "two knives and two keys")),
              ElementsAre("request(knife)", "request(knife)", "request(key)", "request(key)"));
}

// The ward: medicines for patients' rooms, places with three-digit numbers.
TEST(InterpretationOfTheWard, TheThreeKindsInTheWardsWords) {
  const Domain d = testing::shipped_domain("ward");
  EXPECT_THAT(meaning(interpret(d, "could you bring two lab results and the ointment?")),
              ElementsAre("request(lab_results)", "request(lab_results)", "request(ointment)"));
  EXPECT_THAT(meaning(interpret(d, "I need 3 insulins")),
              ElementsAre("request(insulin)", "request(insulin)", "request(insulin)"));
  EXPECT_THAT(interpret(d, "fetch eleven gauzes").clarification, HasSubstr("at most"));
  EXPECT_THAT(meaning(interpret(d, "the insulin is in room 101")),
              ElementsAre("report(insulin,room101)"));
  EXPECT_THAT(meaning(interpret(d, "the gauze is at the station")),
              ElementsAre("report(gauze,station)"));
  EXPECT_THAT(meaning(interpret(d, "I left the antibiotics in room102")),
              ElementsAre("report(antibiotics,room102)"));
  EXPECT_THAT(meaning(interpret(d, "where are the lab results?")),
              ElementsAre("where(lab_results)"));
  EXPECT_THAT(meaning(interpret(d, "do you have ointment?")), ElementsAre("where(ointment)"));
  EXPECT_THAT(meaning(interpret(d, "what is in room 103?")), ElementsAre("what_at(room103)"));
  for (const char* s :
       {"the insulin is in room 101", "where is the insulin", "is there gauze at the station?"})
    EXPECT_THAT(meaning(interpret(d, s)), Each(Not(StartsWith("request(")))) << s;
}

// The puddle: one item, places without numbers.
TEST(InterpretationOfThePuddle, TheThreeKindsInThePuddlesWords) {
  const Domain d = testing::shipped_domain("puddle");
  EXPECT_THAT(meaning(interpret(d, "get me two brooms")),
              ElementsAre("request(broom)", "request(broom)"));
  EXPECT_EQ(interpret(d, "get me two brooms").kind, Utterance::kRequest);
  const auto told = interpret(d, "the broom is in the closet");
  EXPECT_EQ(told.kind, Utterance::kReport);
  EXPECT_THAT(meaning(told), ElementsAre("report(broom,closet)"));
  const auto asked = interpret(d, "is the broom in the kitchen?");
  EXPECT_EQ(asked.kind, Utterance::kQuestion);
  EXPECT_THAT(meaning(asked), ElementsAre("where(broom)"));
  EXPECT_THAT(meaning(interpret(d, "what is at the door")), ElementsAre("what_at(door)"));
}

// Answers in plain words from what the robot believes, never more than it believes.
TEST(AnswerTest, WhereTheRobotBelievesThingsAre) {
  const Domain d = testing::shipped_domain("supermarket");
  const std::vector<Placement> beliefs = {{"soup", "shelf2"},
                                          {"biscuits", "shelf3"},
                                          {"cereal", "shelf2"},
                                          {"soda", "shelf1"},
                                          {"soda", "warehouse"}};
  EXPECT_EQ(answer(interpret(d, "where is the soup?"), beliefs),
            "I believe the soup is at shelf2.");
  EXPECT_EQ(answer(interpret(d, "are there biscuits?"), beliefs),
            "I believe the biscuits are at shelf3.");
  EXPECT_EQ(answer(interpret(d, "do you have soda?"), beliefs),
            "I believe the soda is at shelf1 and warehouse.");
  EXPECT_EQ(answer(interpret(d, "do you have beer?"), beliefs), "I do not know where the beer is.");
  EXPECT_EQ(answer(interpret(d, "what is on shelf two?"), beliefs),
            "I believe the soup and the cereal are at shelf2.");
  EXPECT_EQ(answer(interpret(d, "what is on shelf one?"), beliefs),
            "I believe the soda is at shelf1.");
  EXPECT_EQ(answer(interpret(d, "what is in the warehouse?"), {}),
            "I do not know of anything at warehouse.");
  EXPECT_EQ(answer(interpret(d, "where is the beer?"), beliefs, {{"right", "beer"}}),
            "I am holding the beer.");
  EXPECT_EQ(answer(interpret(d, "where are the soup and the beer?"), beliefs),
            "I believe the soup is at shelf2. I do not know where the beer is.");
  const Domain ward = testing::shipped_domain("ward");
  EXPECT_EQ(answer(interpret(ward, "where are the lab results?"), {{"lab_results", "room101"}}),
            "I believe the lab results are at room101.");
}

}  // namespace
}  // namespace situate
