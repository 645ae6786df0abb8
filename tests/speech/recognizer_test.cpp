// Speech recognition end to end: eSpeak NG says what a customer, an assistant or a nurse would
// say, resampled to 16 kHz; PocketSphinx with the domain's grammar must hear what it means
// (interpretation gives what was heard the meaning its text gives), and all but a few word for
// word. A store written for this test (its own words: hammers, paint brushes, aisles) shows that
// a domain nobody tuned for is heard from its own vocabulary.
#include "robot/speech/recognizer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot/interpretation.hpp"
#include "robot/speech/audio.hpp"
#include "tests/speech/espeak_speaker.hpp"
#include "tests/support/paths.hpp"

namespace situate::speech {
namespace {

std::vector<std::string> meaning_of(const Domain& d, const std::string& text) {
  std::vector<std::string> out;
  for (const auto& t : interpret(d, text).meaning) out.push_back(t.str());
  return out;
}

Domain hardware_store() {
  Domain d;
  d.locations = {
      {"counter", {}}, {"aisle1", {}}, {"aisle2", {}}, {"aisle3", {}}, {"storeroom", {}}};
  d.categories = {{"tools", "aisle1"}, {"paint", "aisle2"}, {"garden", "aisle3"}};
  d.items = {{"hammer", "tools", {}},
             {"wrench", "tools", {}},
             {"paint_brush", "paint", {}},
             {"garden_hose", "garden", {}},
             {"screwdriver", "tools", {}}};
  return d;
}

class Recognition : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto r = SpeechRecognizer::open();
    ASSERT_TRUE(r.ok()) << r.error().str();
    recognizer_ = std::move(r).value().release();
    speaker_ = new testing::EspeakSpeaker();
  }
  static void TearDownTestSuite() {
    delete recognizer_;
    delete speaker_;
  }

  // Each text said and heard. Every one must mean what its text means (the same orders,
  // reports, questions: interpretation of what was heard against interpretation of the text);
  // the ones not heard word for word come back, with what was heard.
  static std::vector<std::string> misheard(const Domain& d, const std::vector<std::string>& texts,
                                           const std::string& voice, int rate) {
    const auto loaded = recognizer_->use_domain(d);
    EXPECT_TRUE(loaded.ok()) << loaded.error().str();
    std::vector<std::string> wrong;
    for (const auto& said : texts) {
      const auto audio =
          resampled(speaker_->say(said, voice, rate), speaker_->rate(), kRecognizerRate);
      const Heard h = recognizer_->recognize(audio);
      const std::string written = as_written(recognizer_->grammar(), said);
      // An answer (yes, no thanks) has no meaning of interpretation's: its first word must be.
      const auto want = meaning_of(d, written);
      if (want.empty())
        EXPECT_EQ(h.text.substr(0, h.text.find(' ')), written.substr(0, written.find(' ')))
            << "'" << said << "' heard as '" << h.words << "'";
      else
        EXPECT_EQ(meaning_of(d, h.text), want) << "'" << said << "' heard as '" << h.words << "'";
      if (h.text != written) wrong.push_back("'" + said + "' heard as '" + h.words + "'");
      EXPECT_GT(h.confidence, 0.0) << said;
      EXPECT_LE(h.confidence, 1.0) << said;
    }
    return wrong;
  }

  static SpeechRecognizer* recognizer_;
  static testing::EspeakSpeaker* speaker_;
};
SpeechRecognizer* Recognition::recognizer_ = nullptr;
testing::EspeakSpeaker* Recognition::speaker_ = nullptr;

// One speaker at the kiosk of three domains in turn, heard as one session: the recognizer's
// live cepstral mean normalisation adapts to the voice over the session (a cold first
// utterance is heard worse: docs/speech.md), so the three corpora are one test, in this order.
TEST_F(Recognition, OneSpeakerAtThreeDomainsInTurn) {
  const Domain shop = testing::shipped_domain("supermarket");
  const std::vector<std::string> shop_texts = {"could i get two sodas and a beer please",
                                               "bring me the soup please",
                                               "i want three biscuits",
                                               "where is the cereal",
                                               "do you have any beer",
                                               "what is on shelf two",
                                               "i put the beer on shelf one",
                                               "the soup is on shelf three",
                                               "yes",
                                               "no thanks"};
  // Word for word: all but a few (eSpeak's "could I get" is often heard as "I get").
  auto wrong = misheard(shop, shop_texts, "en-us", 160);
  EXPECT_LE(wrong.size(), shop_texts.size() / 4) << ::testing::PrintToString(wrong);

  // The ward's rooms are heard by their numbers.
  const Domain ward = testing::shipped_domain("ward");
  const std::vector<std::string> ward_texts = {"i put the insulin in room one oh one",
                                               "could you bring me the lab results",
                                               "where is the ointment"};
  wrong = misheard(ward, ward_texts, "en", 150);
  EXPECT_LE(wrong.size(), 1u) << ::testing::PrintToString(wrong);
  EXPECT_EQ(meaning_of(ward, as_written(recognizer_->grammar(), ward_texts[0])),
            (std::vector<std::string>{"report(insulin,room101)"}));

  // A store written for this test is heard in its own words.
  const std::vector<std::string> store_texts = {
      "could i get two hammers and a wrench please", "where is the garden hose",
      "i put the paint brush on aisle two", "bring me three screwdrivers",
      "what is on the tools aisle"};
  wrong = misheard(hardware_store(), store_texts, "en-us", 170);
  EXPECT_LE(wrong.size(), 1u) << ::testing::PrintToString(wrong);
}

TEST_F(Recognition, SilenceIsNothingHeard) {
  ASSERT_TRUE(recognizer_->use_domain(testing::shipped_domain("supermarket")).ok());
  const Heard h =
      recognizer_->recognize(std::vector<std::int16_t>(std::size_t{2} * kRecognizerRate, 0));
  EXPECT_EQ(h.text, "") << h.words;
  EXPECT_EQ(recognizer_->recognize({}).text, "");
}

}  // namespace
}  // namespace situate::speech
