#pragma once
// The robot's emotions over time (the paper, section 4): which emotion each moment of the
// task or the inference cycle calls for, the transitions between emotions, and dynamic
// gestures, a sequence of expressions of increasing intensity.
#include <optional>
#include <string>
#include <vector>

#include "inference/emotion.hpp"

namespace situate {

// The moments the paper ties to an emotion.
enum class Moment {
  kNoExpectationMet,     // surprise: the world is not as expected in the situation
  kDiagnosisStarts,      // sadness: expectations to complete the goal are low; diagnosis starts
  kCycleContinues,       // anger: an adverse condition persists; the inference cycle goes on
  kHelpNeeded,           // fear: the task cannot be completed; the help-recovery protocol runs
  kGoalReached,          // happiness: the objective was completed
  kWorldAsHypothesized,  // happiness: the conditions are consistent with the hypothesized world
  kOrdinary,             // neutral, unless an expectation's emotive value says otherwise
};

// Exactly the paper's mapping.
Emotion emotion_for(Moment m);

// One change of the face: every change is an event with the emotion, its intensity and why.
struct EmotionChange {
  Emotion from = Emotion::kNeutral;
  Emotion to = Emotion::kNeutral;
  double intensity = 0.0;  // the final intensity, 0..1
  std::string reason;
  std::vector<double> gesture;  // the dynamic gesture: increasing intensities ending at `intensity`
};

class EmotionEngine {
 public:
  // Frames of a dynamic gesture; a change of emotion rises from 0, a stronger expression of
  // the same emotion rises from the current intensity.
  static constexpr int kGestureFrames = 3;

  // Expresses `e` at `intensity` (clamped to 0..1). Returns the change, or nothing when the
  // face already shows exactly that.
  std::optional<EmotionChange> express(Emotion e, double intensity, std::string reason);
  // The emotion the paper ties to `m`.
  std::optional<EmotionChange> on(Moment m, double intensity, std::string reason) {
    return express(emotion_for(m), intensity, std::move(reason));
  }

  Emotion current() const { return current_; }
  double intensity() const { return intensity_; }

 private:
  Emotion current_ = Emotion::kNeutral;
  double intensity_ = 0.0;
};

}  // namespace situate
