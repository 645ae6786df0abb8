#include "inference/task/emotion_engine.hpp"

#include <algorithm>
#include <cmath>

namespace situate {

Emotion emotion_for(Moment m) {
  switch (m) {
    case Moment::kNoExpectationMet:
      return Emotion::kSurprise;
    case Moment::kDiagnosisStarts:
      return Emotion::kSad;
    case Moment::kCycleContinues:
      return Emotion::kAngry;
    case Moment::kHelpNeeded:
      return Emotion::kFear;
    case Moment::kGoalReached:
    case Moment::kWorldAsHypothesized:
      return Emotion::kHappy;
    case Moment::kOrdinary:
      return Emotion::kNeutral;
  }
  return Emotion::kNeutral;
}

std::optional<EmotionChange> EmotionEngine::express(Emotion e, double intensity,
                                                    std::string reason) {
  intensity = std::clamp(intensity, 0.0, 1.0);
  if (e == current_ && std::abs(intensity - intensity_) < 1e-9) return std::nullopt;
  EmotionChange c;
  c.from = current_;
  c.to = e;
  c.intensity = intensity;
  c.reason = std::move(reason);
  const double start = (e == current_ && intensity > intensity_) ? intensity_ : 0.0;
  if (e == Emotion::kNeutral || intensity <= start) {
    c.gesture = {intensity};  // relaxing, or a weaker expression: one static frame
  } else {
    for (int i = 1; i <= kGestureFrames; ++i)
      c.gesture.push_back(start + (intensity - start) * static_cast<double>(i) / kGestureFrames);
  }
  current_ = e;
  intensity_ = intensity;
  return c;
}

}  // namespace situate
