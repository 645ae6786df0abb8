// The emotion engine: the paper's mapping exactly, transitions, dynamic gestures.
#include <gtest/gtest.h>

#include "inference/task/emotion_engine.hpp"

namespace situate {
namespace {

TEST(EmotionEngine, ThePapersMapping) {
  EXPECT_EQ(emotion_for(Moment::kNoExpectationMet), Emotion::kSurprise);
  EXPECT_EQ(emotion_for(Moment::kDiagnosisStarts), Emotion::kSad);
  EXPECT_EQ(emotion_for(Moment::kCycleContinues), Emotion::kAngry);
  EXPECT_EQ(emotion_for(Moment::kHelpNeeded), Emotion::kFear);
  EXPECT_EQ(emotion_for(Moment::kGoalReached), Emotion::kHappy);
  EXPECT_EQ(emotion_for(Moment::kWorldAsHypothesized), Emotion::kHappy);
  EXPECT_EQ(emotion_for(Moment::kOrdinary), Emotion::kNeutral);
}

TEST(EmotionEngine, ChangesAreTransitionsWithRisingGestures) {
  EmotionEngine e;
  auto c = e.on(Moment::kNoExpectationMet, 0.9, "no soda");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->from, Emotion::kNeutral);
  EXPECT_EQ(c->to, Emotion::kSurprise);
  EXPECT_EQ(c->reason, "no soda");
  ASSERT_EQ(c->gesture.size(), 3u);
  EXPECT_LT(c->gesture[0], c->gesture[1]);
  EXPECT_LT(c->gesture[1], c->gesture[2]);
  EXPECT_DOUBLE_EQ(c->gesture.back(), 0.9);
  // The same face again is no change.
  EXPECT_FALSE(e.on(Moment::kNoExpectationMet, 0.9, "still no soda"));
  // Sad to angry: a transition.
  e.on(Moment::kDiagnosisStarts, 0.6, "diagnosis");
  c = e.on(Moment::kCycleContinues, 0.8, "again");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->from, Emotion::kSad);
  EXPECT_EQ(c->to, Emotion::kAngry);
  // Stronger anger rises from where it was.
  c = e.express(Emotion::kAngry, 1.0, "and again");
  ASSERT_TRUE(c);
  EXPECT_GT(c->gesture.front(), 0.8);
  EXPECT_DOUBLE_EQ(c->gesture.back(), 1.0);
  EXPECT_EQ(e.current(), Emotion::kAngry);
  EXPECT_DOUBLE_EQ(e.intensity(), 1.0);
}

}  // namespace
}  // namespace situate
