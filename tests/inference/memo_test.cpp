// The searches' memo (inference/memo.hpp) against std::unordered_map on random questions: it
// finds what was put and nothing else, whatever the keys' lengths; it empties itself at its
// capacity and fills again; and it counts its memory.
#include "inference/memo.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <unordered_map>

namespace situate {
namespace {

std::string random_key(std::mt19937_64& rng) {
  std::string k(rng() % 12, '\0');  // short keys, so that many repeat; the empty key too
  for (char& c : k) c = static_cast<char>(rng() % 3);
  return k;
}

TEST(Memo, FindsWhatWasPutAndNothingElse) {
  std::mt19937_64 rng(7);
  constexpr std::size_t kCapacity = 5000;
  Memo<int> memo(kCapacity);
  std::unordered_map<std::string, int> same;
  int emptied = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::string k = random_key(rng);
    int* v = memo.find(k);
    const auto it = same.find(k);
    ASSERT_EQ(v != nullptr, it != same.end()) << "question " << i;
    if (v) {
      ASSERT_EQ(*v, it->second);
      *v += 1;  // a value found can be changed in place
      it->second += 1;
      continue;
    }
    if (same.size() >= kCapacity) {
      same.clear();  // the memo empties itself at its capacity
      ++emptied;
    }
    EXPECT_EQ(memo.insert(k, i), i);
    same.emplace(k, i);
    ASSERT_EQ(memo.size(), same.size());
  }
  EXPECT_GT(emptied, 0);
  memo.clear();
  EXPECT_EQ(memo.size(), 0U);
  EXPECT_EQ(memo.find(random_key(rng)), nullptr);
}

TEST(Memo, KeysAreBytesOfAStructAndMemoryIsCounted) {
  struct Key {
    std::uint64_t a, b;
  };
  Memo<double> memo(1U << 20);
  const std::size_t empty = memo.memory_bytes();
  for (std::uint64_t i = 0; i < 1000; ++i)
    memo.insert(key_bytes(Key{i, i * i}), 0.5 * static_cast<double>(i));
  for (std::uint64_t i = 0; i < 1000; ++i) {
    const double* v = memo.find(key_bytes(Key{i, i * i}));
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(*v, 0.5 * static_cast<double>(i));
    EXPECT_EQ(memo.find(key_bytes(Key{i, i * i + 1})), nullptr);
  }
  // Each entry holds its key's 16 bytes, its place and its value.
  EXPECT_GE(memo.memory_bytes(), empty + 1000 * (16 + sizeof(double)));
}

}  // namespace
}  // namespace situate
