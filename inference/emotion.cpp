#include "inference/emotion.hpp"

namespace situate {

std::string to_string(Emotion e) {
  switch (e) {
    case Emotion::kNeutral:
      return "neutral";
    case Emotion::kHappy:
      return "happy";
    case Emotion::kSurprise:
      return "surprise";
    case Emotion::kSad:
      return "sad";
    case Emotion::kAngry:
      return "angry";
    case Emotion::kFear:
      return "fear";
  }
  return "neutral";
}

std::optional<Emotion> parse_emotion(std::string_view s) {
  for (Emotion e : {Emotion::kNeutral, Emotion::kHappy, Emotion::kSurprise, Emotion::kSad,
                    Emotion::kAngry, Emotion::kFear})
    if (to_string(e) == s) return e;
  return std::nullopt;
}

}  // namespace situate
