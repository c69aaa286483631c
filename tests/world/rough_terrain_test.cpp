#include "world/rough_terrain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace mloco::world {
namespace {

RoughSpec spec(std::uint32_t seed = 7) {
  RoughSpec s;
  s.name = "r";
  s.area = {{3.5, -2.0}, {6.5, 2.0}};
  s.amplitude = 0.06;
  s.cell = 0.1;
  s.seed = seed;
  return s;
}

TEST(RoughTerrain, GridCoversAreaAtCellSpacing) {
  const HeightGrid grid = makeRoughHeights(spec());
  EXPECT_EQ(grid.nx, 31);
  EXPECT_EQ(grid.ny, 41);
  EXPECT_EQ(grid.heights.size(), 31u * 41u);
  EXPECT_EQ(grid.origin, Eigen::Vector2d(3.5, -2.0));
  EXPECT_NEAR((grid.extent() - Eigen::Vector2d(3.0, 4.0)).norm(), 0.0, 1e-12);
}

TEST(RoughTerrain, DeterministicInSeed) {
  const HeightGrid a = makeRoughHeights(spec(7));
  const HeightGrid b = makeRoughHeights(spec(7));
  const HeightGrid c = makeRoughHeights(spec(8));
  EXPECT_EQ(a.heights, b.heights);  // bit-identical
  EXPECT_NE(a.heights, c.heights);
}

TEST(RoughTerrain, BorderIsZeroAndInteriorIsNot) {
  const HeightGrid grid = makeRoughHeights(spec());
  for (int ix = 0; ix < grid.nx; ++ix) {
    EXPECT_EQ(grid.sample(ix, 0), 0.0);
    EXPECT_EQ(grid.sample(ix, grid.ny - 1), 0.0);
  }
  for (int iy = 0; iy < grid.ny; ++iy) {
    EXPECT_EQ(grid.sample(0, iy), 0.0);
    EXPECT_EQ(grid.sample(grid.nx - 1, iy), 0.0);
  }
  int raised = 0;
  for (double h : grid.heights) raised += h > 0.01 ? 1 : 0;
  EXPECT_GT(raised, static_cast<int>(grid.heights.size()) / 2);
}

TEST(RoughTerrain, HeightsWithinAmplitudeAndPeakAtIt) {
  for (std::uint32_t seed : {1u, 2u, 3u, 99u}) {
    const HeightGrid grid = makeRoughHeights(spec(seed));
    const auto [lo, hi] = std::minmax_element(grid.heights.begin(), grid.heights.end());
    EXPECT_GE(*lo, 0.0);
    EXPECT_LE(*hi, 0.06 + 1e-15);
    EXPECT_NEAR(*hi, 0.06, 1e-12);
    EXPECT_DOUBLE_EQ(grid.maxHeight(), *hi);
  }
  RoughSpec flat = spec();
  flat.amplitude = 0.0;
  const HeightGrid grid = makeRoughHeights(flat);
  EXPECT_EQ(grid.maxHeight(), 0.0);
}

TEST(RoughTerrain, NonMultipleAreaStaysInside) {
  RoughSpec s = spec();
  s.area = {{0.0, 0.0}, {1.05, 0.33}};
  const HeightGrid grid = makeRoughHeights(s);
  EXPECT_EQ(grid.nx, 11);
  EXPECT_EQ(grid.ny, 4);
  EXPECT_LE(grid.extent().x(), 1.05);
  EXPECT_LE(grid.extent().y(), 0.33);
}

TEST(RoughTerrain, BilinearInterpolation) {
  HeightGrid grid;
  grid.nx = 3;
  grid.ny = 2;
  grid.cell = 0.5;
  grid.origin = {1.0, 2.0};
  grid.heights = {0.0, 1.0, 3.0,   // iy = 0
                  2.0, 4.0, 5.0};  // iy = 1
  EXPECT_DOUBLE_EQ(grid.at(1.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(grid.at(1.5, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(grid.at(2.0, 2.5), 5.0);  // far corner is inside
  EXPECT_DOUBLE_EQ(grid.at(1.25, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(grid.at(1.0, 2.25), 1.0);
  // Centre of the first cell: mean of its corners.
  EXPECT_DOUBLE_EQ(grid.at(1.25, 2.25), (0.0 + 1.0 + 2.0 + 4.0) / 4.0);
  // (1.75, 2.1): u = 1.5, v = 0.2 in the second cell.
  const double bottom = 1.0 + 0.5 * (3.0 - 1.0), top = 4.0 + 0.5 * (5.0 - 4.0);
  EXPECT_DOUBLE_EQ(grid.at(1.75, 2.1), bottom + 0.2 * (top - bottom));
  EXPECT_DOUBLE_EQ(grid.at(0.99, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(grid.at(2.01, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(grid.at(1.5, 2.6), 0.0);
}

TEST(RoughTerrain, SlopeOfBilinearPatch) {
  HeightGrid grid;
  grid.nx = 2;
  grid.ny = 2;
  grid.cell = 1.0;
  grid.heights = {0.0, 0.3, 0.4, 0.7};  // a plane h = 0.3 x + 0.4 y
  EXPECT_NEAR(grid.slopeAt(0.3, 0.6), 0.5, 1e-12);
  EXPECT_NEAR(grid.at(0.3, 0.6), 0.3 * 0.3 + 0.4 * 0.6, 1e-12);
  EXPECT_EQ(grid.slopeAt(-1.0, 0.5), 0.0);
}

TEST(RoughTerrain, RoughnessIsZeroOnFlatAndPositiveOnRough) {
  const HeightGrid grid = makeRoughHeights(spec());
  EXPECT_GT(grid.roughnessAt(5.0, 0.0, 0.3), 0.002);
  EXPECT_LE(grid.roughnessAt(5.0, 0.0, 0.3), 0.06);
  EXPECT_EQ(grid.roughnessAt(0.0, 0.0, 0.3), 0.0);  // far from the rough area
  EXPECT_EQ(grid.roughnessAt(5.0, 0.0, 0.0), 0.0);
}

}  // namespace
}  // namespace mloco::world
