// The recognizer's grammar from the domain: its words are the domain's and interpretation's,
// what cannot be pronounced is left out, numbers of several digits are said digit by digit and
// written back as interpretation reads them.
#include "robot/speech/grammar.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/paths.hpp"

namespace situate::speech {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(SpeechGrammar, TheSupermarketsWordsAndShapes) {
  const SpeechGrammar g = speech_grammar(testing::shipped_domain("supermarket"));
  EXPECT_THAT(g.jsgf, HasSubstr("#JSGF V1.0;"));
  EXPECT_THAT(g.jsgf, HasSubstr("public <utterance> ="));
  for (const auto* w : {"soda", "sodas", "biscuits", "cereal", "shelf", "one", "three", "first",
                        "drinks", "warehouse", "bring", "put", "where", "yes", "no", "couple"})
    EXPECT_THAT(g.words, Contains(w)) << w;
  EXPECT_THAT(g.jsgf, HasSubstr("shelf two"));
  EXPECT_THAT(g.jsgf, HasSubstr("drinks shelf"));
  EXPECT_THAT(g.words, Not(Contains("1")));  // digits are said as words
  EXPECT_TRUE(g.left_out.empty()) << ::testing::PrintToString(g.left_out);
  EXPECT_TRUE(std::is_sorted(g.words.begin(), g.words.end()));
}

TEST(SpeechGrammar, ADomainItHasNeverSeenIsHeardInItsOwnWords) {
  Domain d;
  d.locations = {{"counter", {}}, {"aisle1", {}}, {"aisle2", {}}};
  d.categories = {{"tools", "aisle1"}, {"paint", "aisle2"}};
  d.items = {{"hammer", "tools", {}}, {"paint_brush", "paint", {}}, {"zqxjk", "tools", {}}};
  const auto dictionary = [](const std::string& w) { return !w.starts_with("zqxjk"); };
  const SpeechGrammar g = speech_grammar(d, dictionary);
  EXPECT_THAT(g.words, Contains("hammers"));
  EXPECT_THAT(g.jsgf, HasSubstr("paint brushes"));
  EXPECT_THAT(g.jsgf, HasSubstr("aisle two"));
  EXPECT_THAT(g.jsgf, HasSubstr("tools aisle"));
  EXPECT_THAT(g.words, Not(Contains("soda")));
  EXPECT_THAT(g.words, Not(Contains("zqxjk")));
  EXPECT_THAT(g.left_out, Contains("zqxjk"));
  EXPECT_THAT(g.jsgf, Not(HasSubstr("zqxjk")));
}

TEST(SpeechGrammar, RoomNumbersAreSaidDigitByDigit) {
  const SpeechGrammar g = speech_grammar(testing::shipped_domain("ward"));
  EXPECT_THAT(g.jsgf, HasSubstr("room one zero one"));
  EXPECT_THAT(g.jsgf, HasSubstr("room one oh two"));
  EXPECT_EQ(as_written(g, "i put the insulin in room one oh one"), "i put the insulin in room 101");
  EXPECT_EQ(as_written(g, "room one zero three"), "room 103");
  EXPECT_EQ(as_written(g, "bring me the gauze"), "bring me the gauze");
}

TEST(SpeechGrammar, NothingToSayIsStillAGrammar) {
  Domain d;
  d.locations = {{"here", {}}};
  const SpeechGrammar g = speech_grammar(d);
  EXPECT_THAT(g.jsgf, HasSubstr("<item> = <VOID>;"));
  EXPECT_THAT(g.jsgf, HasSubstr("<answer> = ( yes | no"));
}

}  // namespace
}  // namespace situate::speech
