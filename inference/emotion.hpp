#pragma once
// The robot's emotions, after the paper (section 4): five of Ekman's six (all but disgust)
// and neutral, each tied to a moment of the task or the inference cycle.
#include <optional>
#include <string>
#include <string_view>

namespace situate {

enum class Emotion { kNeutral, kHappy, kSurprise, kSad, kAngry, kFear };

std::string to_string(Emotion e);
std::optional<Emotion> parse_emotion(std::string_view s);

struct EmotionEvent {
  Emotion emotion = Emotion::kNeutral;
  double intensity = 0.0;  // 0..1
  std::string reason;      // why, in plain words
};

}  // namespace situate
