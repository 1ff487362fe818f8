#include "tankside/core/slam/persistent_landmark_map.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

PersistentLandmarkMap<double> filled(int n) {
  PersistentLandmarkMap<double> map;
  for (int i = 0; i < n; ++i) map.set(i, 10.0 * i);
  return map;
}

TEST(PersistentLandmarkMap, StoresFindsAndErasesBySlot) {
  PersistentLandmarkMap<double> map;
  EXPECT_EQ(map.find(0), nullptr);
  map.set(5, 1.5);
  map.set(0, 0.5);
  map.set(37, 3.7);  // beyond the capacity: the tree grows
  ASSERT_NE(map.find(5), nullptr);
  EXPECT_EQ(*map.find(5), 1.5);
  EXPECT_EQ(*map.find(0), 0.5);
  EXPECT_EQ(*map.find(37), 3.7);
  EXPECT_EQ(map.find(6), nullptr);
  EXPECT_EQ(map.find(-1), nullptr);
  EXPECT_EQ(map.find(1000), nullptr);
  EXPECT_EQ(map.size(), 3);
  map.set(5, 2.5);  // replace, not insert
  EXPECT_EQ(map.size(), 3);
  EXPECT_EQ(*map.find(5), 2.5);
  EXPECT_TRUE(map.erase(5));
  EXPECT_FALSE(map.erase(5));
  EXPECT_EQ(map.find(5), nullptr);
  EXPECT_EQ(map.size(), 2);
  std::vector<int> slots;
  map.forEach([&](int slot, double) { slots.push_back(slot); });
  EXPECT_EQ(slots, (std::vector<int>{0, 37}));
}

TEST(PersistentLandmarkMap, FindSortedAgreesWithFindSlotBySlot) {
  PersistentLandmarkMap<double> map;
  for (const int slot : {0, 3, 4, 17, 18, 63, 64, 200}) map.set(slot, 0.5 * slot);
  // Present and absent slots, out of range on both sides.
  const std::vector<int> query = {-3, 0, 1, 3, 4, 16, 17, 63, 64, 65, 199, 200, 5000};
  std::vector<std::pair<std::size_t, double>> found;
  map.findSorted(query.data(), query.size(), [&](std::size_t i, const double& v) { found.emplace_back(i, v); });
  std::vector<std::pair<std::size_t, double>> expected;
  for (std::size_t i = 0; i < query.size(); ++i) {
    if (const double* v = map.find(query[i])) expected.emplace_back(i, *v);
  }
  EXPECT_EQ(found, expected);
  EXPECT_EQ(found.size(), 7u);
  found.clear();
  map.findSorted(query.data(), 0, [&](std::size_t i, const double& v) { found.emplace_back(i, v); });
  EXPECT_TRUE(found.empty());
}

TEST(PersistentLandmarkMap, UpdatingACopyLeavesTheOriginalUnchanged) {
  const PersistentLandmarkMap<double> original = filled(100);
  PersistentLandmarkMap<double> copy = original;
  EXPECT_TRUE(copy.sharesRootWith(original));
  copy.set(42, -1.0);
  copy.erase(7);
  copy.set(150, 9.0);
  EXPECT_FALSE(copy.sharesRootWith(original));
  EXPECT_EQ(*original.find(42), 420.0);
  EXPECT_EQ(*original.find(7), 70.0);
  EXPECT_EQ(original.find(150), nullptr);
  EXPECT_EQ(original.size(), 100);
  EXPECT_EQ(*copy.find(42), -1.0);
  EXPECT_EQ(copy.find(7), nullptr);
  EXPECT_EQ(copy.size(), 100);
  // Untouched slots are the very same objects in both: shared, not copied.
  EXPECT_EQ(original.find(3), copy.find(3));
  EXPECT_EQ(original.find(99), copy.find(99));
  EXPECT_NE(original.find(42), copy.find(42));
}

TEST(PersistentLandmarkMap, AnUpdateCopiesOneRootToLeafPath) {
  for (const int n : {100, 1000, 10000, 100000}) {
    PersistentLandmarkMap<double> map = filled(n);
    const int expected_depth = static_cast<int>(std::ceil(std::log2(n)));
    EXPECT_EQ(map.depth(), expected_depth) << n;
    PersistentLandmarkMap<double> copy = map;
    EXPECT_EQ(copy.set(n / 3, 1.0), expected_depth + 1) << n;  // log2 N inner nodes + the leaf
    EXPECT_EQ(copy.set(n - 1, 2.0), expected_depth + 1) << n;
  }
}

TEST(PersistentLandmarkMap, ErasingEverythingLeavesAnEmptyMap) {
  PersistentLandmarkMap<double> map = filled(9);
  for (int i = 0; i < 9; ++i) EXPECT_TRUE(map.erase(i));
  EXPECT_TRUE(map.empty());
  int visited = 0;
  map.forEach([&](int, double) { ++visited; });
  EXPECT_EQ(visited, 0);
  map.set(3, 1.0);
  EXPECT_EQ(*map.find(3), 1.0);
}

TEST(PersistentLandmarkMap, RefusesANegativeSlot) {
  PersistentLandmarkMap<double> map;
  EXPECT_THROW(map.set(-1, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
