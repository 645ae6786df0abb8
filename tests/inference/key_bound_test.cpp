// The key bound against every completion: on random partial assignments, whenever it says no
// completion can have a smaller key than the incumbent's, none has; and it does cut.
#include "inference/diagnosis/key_bound.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace situate::diagnosis {
namespace {

struct Choice {
  std::size_t rank = 0;
  std::vector<std::pair<int, std::string>> options;  // (context, token); none also possible
};

// The key: per context in order, its visit token and its tokens by rank.
std::string key_of(const std::vector<int>& order, const std::vector<std::string>& visit,
                   std::vector<KeyBound::Token> tokens) {
  std::sort(tokens.begin(), tokens.end(),
            [](const auto& a, const auto& b) { return a.rank < b.rank; });
  std::string key;
  for (const int c : order) {
    key += visit[static_cast<std::size_t>(c)];
    for (const auto& t : tokens)
      if (t.context == c) key += *t.text;
  }
  return key;
}

// Tokens from a small alphabet, so that they share prefixes and tie often.
std::string random_token(std::mt19937_64& rng) {
  static const std::vector<std::string> parts = {"a", "ab", "b", "ba", "m", "mi", "p"};
  std::uniform_int_distribution<std::size_t> pick(0, parts.size() - 1), len(1, 3);
  std::string t;
  for (std::size_t i = len(rng); i > 0; --i) t += parts[pick(rng)];
  return t + " ";
}

TEST(KeyBound, NeverCutsACompletionThatWins) {
  std::mt19937_64 rng(17);
  int cut = 0, checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int contexts = 2 + trial % 3;
    std::vector<std::string> visit;
    visit.reserve(static_cast<std::size_t>(contexts));
    for (int c = 0; c < contexts; ++c) visit.push_back("v" + std::to_string(c) + " ");
    std::vector<int> order(static_cast<std::size_t>(contexts));
    for (int c = 0; c < contexts; ++c) order[static_cast<std::size_t>(c)] = c;
    std::shuffle(order.begin(), order.end(), rng);
    // Choices with shuffled ranks: the first `made` are made, the others remain.
    const std::size_t m = 3 + static_cast<std::size_t>(trial % 3);
    std::vector<std::size_t> ranks(m);
    for (std::size_t i = 0; i < m; ++i) ranks[i] = i;
    std::shuffle(ranks.begin(), ranks.end(), rng);
    std::vector<Choice> choices(m);
    std::uniform_int_distribution<int> ctx(0, contexts - 1);
    for (std::size_t i = 0; i < m; ++i) {
      choices[i].rank = ranks[i];
      const std::string token = random_token(rng);  // one action, at several contexts
      for (int c = 0; c < contexts; ++c)
        if (rng() % 3 != 0) choices[i].options.emplace_back(c, token);
      if (choices[i].options.empty()) choices[i].options.emplace_back(ctx(rng), token);
    }
    const std::size_t made = 1 + static_cast<std::size_t>(trial) % (m - 1);
    // Keys of every assignment from choice i on (an option or none per choice), given `tokens`.
    std::vector<KeyBound::Token> tokens;
    std::vector<std::string> keys;
    std::function<void(std::size_t)> each = [&](std::size_t i) {
      if (i == m) return keys.push_back(key_of(order, visit, tokens));
      each(i + 1);  // none
      for (const auto& [c, t] : choices[i].options) {
        tokens.push_back({c, choices[i].rank, &t});
        each(i + 1);
        tokens.pop_back();
      }
    };
    // The incumbent: the key of a random full assignment.
    each(0);
    const std::string incumbent = keys[rng() % keys.size()];
    // The partial assignment: the first option of each choice made; its completions.
    std::vector<KeyBound::Token> placed, possible;
    for (std::size_t i = 0; i < made; ++i)
      placed.push_back(
          {choices[i].options[0].first, choices[i].rank, &choices[i].options[0].second});
    for (std::size_t i = made; i < m; ++i)
      for (const auto& [c, t] : choices[i].options) possible.push_back({c, choices[i].rank, &t});
    tokens = placed;
    keys.clear();
    each(made);
    const std::vector<std::string> all = keys;
    KeyBound bound;
    const bool may = bound.may_beat(incumbent, order, visit, placed, possible);
    const bool wins =
        std::any_of(all.begin(), all.end(), [&](const std::string& k) { return k <= incumbent; });
    if (!may) {
      ++cut;
      EXPECT_FALSE(wins) << "trial " << trial << ": cut, but a completion's key is not larger";
    }
    ++checked;
  }
  RecordProperty("cut", cut);
  EXPECT_EQ(checked, 3000);
  EXPECT_GT(cut, 300);  // and it does cut
}

TEST(KeyBound, ATokenAtAContextNotVisitedIsUndecided) {
  const std::vector<std::string> visit = {"v0 ", "v1 ", "v2 "};
  const std::string big = "z ", small = "a ";
  KeyBound bound;
  // The partial key "v0 z " is larger than the incumbent "v0 a ", and nothing can be inserted.
  EXPECT_FALSE(bound.may_beat("v0 a ", {0}, visit, {{0, 0, &big}}, {}));
  // A token that would go before the difference and is smaller there: it may win.
  const std::vector<KeyBound::Token> small_first = {{0, 0, &small}};
  EXPECT_TRUE(bound.may_beat("v0 a ", {0}, visit, {{0, 1, &big}}, small_first));
  // One at a context the incumbent does not visit would change the order: undecided.
  const std::vector<KeyBound::Token> elsewhere = {{2, 1, &big}};
  EXPECT_TRUE(bound.may_beat("v0 a ", {0}, visit, {{0, 0, &big}}, elsewhere));
}

}  // namespace
}  // namespace situate::diagnosis
