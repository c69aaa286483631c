// The planner's page-level tables: a ZeroedArray starts as zero bytes and clears to them; a MapTable
// (LargePageAllocator) holds what a std::vector holds, below and above the 2 MB of its own pages.
#include "planner/zeroed_array.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace mloco::planner {
namespace {

struct Record {
  double g;
  int parent;
  std::uint16_t stamp;
  std::uint16_t steps;
};

TEST(ZeroedArray, StartsAndClearsToZeroBytes) {
  ZeroedArray<Record> a;
  EXPECT_EQ(a.size(), 0u);
  const std::size_t n = 300000;  // 4.8 MB: huge pages asked for
  a.assignZero(n);
  ASSERT_EQ(a.size(), n);
  for (std::size_t i = 0; i < n; i += 997) {
    EXPECT_EQ(a[i].g, 0.0);
    EXPECT_EQ(a[i].parent, 0);
    EXPECT_EQ(a[i].stamp, 0);
  }
  a[n - 1] = {1.5, 7, 3, 9};
  a[12] = {2.5, 8, 4, 1};
  EXPECT_EQ(a[n - 1].parent, 7);
  a.clear();
  EXPECT_EQ(a[n - 1].parent, 0);
  EXPECT_EQ(a[12].g, 0.0);
  a.assignZero(5);  // smaller: a new block, zero again
  EXPECT_EQ(a.size(), 5u);
  EXPECT_EQ(a[4].stamp, 0);
}

TEST(MapTable, HoldsValuesBelowAndAboveTheHugePageSize) {
  for (std::size_t n : {std::size_t(1000), std::size_t(3) << 20}) {
    MapTable<float> t(n, 0.25f);
    t[n / 2] = 3.0f;
    t.push_back(7.0f);  // grows across the size, freeing the old block by its own kind
    EXPECT_EQ(t.size(), n + 1);
    EXPECT_EQ(t[0], 0.25f);
    EXPECT_EQ(t[n / 2], 3.0f);
    EXPECT_EQ(t[n], 7.0f);
    t.assign(10, 1.0f);
    EXPECT_EQ(t[9], 1.0f);
  }
}

}  // namespace
}  // namespace mloco::planner
