// The planner's typed indices (inference/planning/ids.hpp): one kind of id is never taken for
// another, "none" is a value of the type, and an IdVector is indexed only by its own id.
#include <gtest/gtest.h>

#include <type_traits>

#include "inference/planning/ids.hpp"

namespace situate::planning {
namespace {

static_assert(!std::is_convertible_v<EntryId, OpId>, "an entry is not an operator");
static_assert(!std::is_convertible_v<int, FactId>, "a raw int is not a fact");
static_assert(!std::is_convertible_v<PlaceId, std::size_t>, "a place is not a number");
template <class V, class I>
concept IndexableBy = requires(const V& v, I i) {
  v[i];
};
static_assert(IndexableBy<IdVector<OpId, int>, OpId>);
static_assert(!IndexableBy<IdVector<OpId, int>, EntryId>, "indexed only by its own id");
static_assert(!IndexableBy<IdVector<OpId, int>, std::size_t>, "not by a raw number");

TEST(PlanningIds, NoneIsInvalidAndOrdersFirst) {
  EXPECT_FALSE(NodeId::none().valid());
  EXPECT_FALSE(NodeId{}.valid());
  EXPECT_EQ(NodeId{}, NodeId::none());
  EXPECT_TRUE(NodeId(0).valid());
  EXPECT_LT(NodeId::none(), NodeId(0));
  EXPECT_LT(NodeId(3), NodeId(4));
  EXPECT_EQ(NodeId(7).index(), 7U);
  EXPECT_EQ(NodeId::none().raw(), -1);
}

TEST(PlanningIds, AnIdVectorHandsOutTheIdsOfWhatItHolds) {
  IdVector<PlaceId, const char*> places;
  const PlaceId a = places.push_back("shelf1");
  const PlaceId b = places.push_back("shelf2");
  EXPECT_EQ(a.index(), 0U);
  EXPECT_EQ(b.index(), 1U);
  EXPECT_STREQ(places[b], "shelf2");
  std::size_t seen = 0;
  for (const PlaceId p : places.ids()) {
    EXPECT_EQ(p.index(), seen);
    ++seen;
  }
  EXPECT_EQ(seen, places.size());
  IdVector<FactId, bool> flags(3, false);
  flags[FactId(2)] = true;  // std::vector<bool>'s proxy works through the id
  EXPECT_TRUE(flags[FactId(2)]);
  EXPECT_FALSE(flags[FactId(0)]);
}

}  // namespace
}  // namespace situate::planning
