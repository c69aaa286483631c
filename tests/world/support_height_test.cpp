// world::supportHeight: the highest solid surface below a point.
#include <gtest/gtest.h>

#include "world/support_height.hpp"
#include "world/world_file.hpp"

namespace mloco::world {
namespace {

TEST(SupportHeight, GroundWaterBedPatchesAndNothing) {
  const WorldSpec w = parseWorld(
      "name: s\nbounds: {min: [-4, -4], max: [4, 4]}\nground: {enabled: true, height: 0.1}\n"
      "water:\n  - {name: r, area: {min: [1, -4], max: [2, 4]}, depth: 0.8}\n"
      "patches:\n  - {name: p, area: {min: [-2, -1], max: [-1, 1]}, top: 0.3}\n",
      "<test>");
  EXPECT_DOUBLE_EQ(*supportHeight(w, {0.0, 0.0}), 0.1);
  EXPECT_NEAR(*supportHeight(w, {1.5, 0.0}), -0.7, 1e-12);  // the river's bed
  EXPECT_DOUBLE_EQ(*supportHeight(w, {-1.5, 0.0}), 0.3);
  EXPECT_NEAR(*highestSupportNear(w, {1.5, 0.0}, 0.6), 0.1, 1e-12);  // the banks within reach
  const WorldSpec none =
      parseWorld("name: n\nbounds: {min: [-4, -4], max: [4, 4]}\nground: {enabled: false}\n", "<test>");
  EXPECT_FALSE(supportHeight(none, {0.0, 0.0}).has_value());
}

}  // namespace
}  // namespace mloco::world
