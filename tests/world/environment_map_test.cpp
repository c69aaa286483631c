#include "world/environment_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/errors.hpp"

namespace mloco::world {
namespace {

WorldSpec smallWorld() {
  WorldSpec w;
  w.source = "<small>";
  w.bounds = {{0.0, 0.0}, {10.0, 6.0}};
  w.patches.push_back({"step", {{1.0, 1.0}, {2.0, 2.0}}, 0.3});
  RoughSpec r;
  r.area = {{3.0, 0.0}, {5.0, 3.0}};
  r.amplitude = 0.08;
  r.seed = 5;
  w.rough.push_back(r);
  WaterSpec water;
  water.area = {{6.0, 0.0}, {7.0, 6.0}};
  w.water.push_back(water);
  w.walls.push_back({"wall", {8.0, 1.0}, {8.0, 5.0}, 0.1, 1.5});
  BranchSpec b;
  b.center = {6.0, 3.0, 2.0};
  b.direction = {0, 1, 0};
  w.branches.push_back(b);
  b.center = {6.7, 3.0, 2.0};
  w.branches.push_back(b);
  b.center = {8.0, 3.0, 2.0};
  w.branches.push_back(b);
  return w;
}

TEST(EnvironmentMap, FromWorldRasterisesEveryFeature) {
  const EnvironmentMap map = EnvironmentMap::fromWorld(smallWorld(), 0.1);
  EXPECT_EQ(map.sizeX(), 100);
  EXPECT_EQ(map.sizeY(), 60);
  auto cls = [&](double x, double y) {
    const auto c = map.cellAt({x, y});
    return map.terrainClass(c->x(), c->y());
  };
  auto layerAt = [&](const char* name, double x, double y) {
    const auto c = map.cellAt({x, y});
    return map.at(name, c->x(), c->y());
  };
  EXPECT_EQ(cls(0.5, 0.5), TerrainClass::Ground);
  EXPECT_FLOAT_EQ(layerAt(layers::kElevation, 1.5, 1.5), 0.3f);
  EXPECT_EQ(cls(4.0, 1.5), TerrainClass::Rough);
  EXPECT_EQ(cls(6.5, 3.0), TerrainClass::Water);
  EXPECT_LT(layerAt(layers::kElevation, 6.5, 3.0), 0.0f);
  // The 0.1 m wall marks every cell it overlaps, and nothing a cell away.
  EXPECT_EQ(cls(7.97, 3.0), TerrainClass::Obstacle);
  EXPECT_EQ(cls(8.03, 3.0), TerrainClass::Obstacle);
  EXPECT_EQ(cls(8.15, 3.0), TerrainClass::Ground);
  EXPECT_EQ(cls(8.0, 5.3), TerrainClass::Ground);
  // Rough ground has height variation and roughness; flat ground none.
  float lo = 1e9f, hi = -1e9f, rough_max = 0.0f;
  for (double x = 3.05; x < 5.0; x += 0.1)
    for (double y = 0.05; y < 3.0; y += 0.1) {
      lo = std::min(lo, layerAt(layers::kElevation, x, y));
      hi = std::max(hi, layerAt(layers::kElevation, x, y));
      rough_max = std::max(rough_max, layerAt(layers::kRoughness, x, y));
    }
  EXPECT_GT(hi - lo, 0.03f);
  EXPECT_LE(hi, 0.08f + 1e-5f);
  EXPECT_GT(rough_max, 0.0f);
  EXPECT_EQ(layerAt(layers::kRoughness, 0.5, 5.5), 0.0f);
  EXPECT_EQ(map.walls().size(), 1u);
  EXPECT_EQ(map.branches().size(), 3u);
  EXPECT_NO_THROW(map.validate());
}

TEST(EnvironmentMap, ClearanceIsALowerBoundOfTheObstacleDistance) {
  EnvironmentMap map(0.5, {0.0, 0.0}, 30, 20);
  map.addLayer(layers::kElevation, 0.0f);
  auto& cls = map.addLayer(layers::kTerrainClass, float(TerrainClass::Ground));
  const std::vector<std::pair<int, int>> blocked{{5, 5}, {20, 12}, {21, 12}, {14, 3}};
  for (auto [x, y] : blocked) cls[map.linear(x, y)] = float(TerrainClass::Obstacle);
  map.updateClearance();
  const auto& clr = map.layer(layers::kClearance);
  for (int iy = 0; iy < map.sizeY(); ++iy)
    for (int ix = 0; ix < map.sizeX(); ++ix) {
      double best = std::numeric_limits<double>::infinity();
      for (auto [x, y] : blocked) best = std::min(best, std::hypot(ix - x, iy - y));
      // the map edge counts as blocked, one cell outside
      best = std::min(
          {best, double(ix + 1), double(iy + 1), double(map.sizeX() - ix), double(map.sizeY() - iy)});
      const double expect = std::max(0.0, (best - std::sqrt(0.5)) * 0.5);
      ASSERT_NEAR(clr[map.linear(ix, iy)], expect, 1e-4) << ix << "," << iy;
    }
}

TEST(EnvironmentMap, UnknownCellsAndEmptyLayers) {
  EnvironmentMap map(1.0, {0.0, 0.0}, 4, 3);
  map.source = "m.yaml";
  map.addLayer(layers::kElevation, 0.0f);
  auto& cls = map.addLayer(layers::kTerrainClass, 0.0f);
  cls[map.linear(2, 1)] = std::numeric_limits<float>::quiet_NaN();
  bool known = true;
  map.terrainClass(2, 1, &known);
  EXPECT_FALSE(known);
  map.terrainClass(1, 1, &known);
  EXPECT_TRUE(known);
  EXPECT_FALSE(map.cellAt({4.0, 1.0}).has_value());
  EXPECT_FALSE(map.cellAt({-0.01, 1.0}).has_value());
  map.addLayer("roughness", std::numeric_limits<float>::quiet_NaN());
  try {
    map.validate();
    FAIL() << "a NaN-only layer passed";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "layers.roughness");
    EXPECT_NE(std::string(e.what()).find("unknown"), std::string::npos);
  }
}

TEST(BranchNetwork, BranchesThickerThanTheHookGetNoGraspPoints) {
  WorldSpec world = smallWorld();
  world.branches[1].radius = 0.035;  // thicker than gorilla2's hook (0.02375)
  const EnvironmentMap map = EnvironmentMap::fromWorld(world, 0.1);
  const BranchNetwork net = BranchNetwork::build(map, 0.9, 1.6, 2.3, 0.5, 0.02375);
  ASSERT_EQ(net.points.size(), 6u);  // branches 0 and 2 only
  for (const auto& p : net.points) EXPECT_NE(p.branch, 1);
  for (const auto& l : net.links) EXPECT_NE(net.points[l.from].branch, 1);
}

TEST(BranchNetwork, LinksBranchesWithinReachAndGraspsFromGround) {
  const EnvironmentMap map = EnvironmentMap::fromWorld(smallWorld(), 0.1);
  const BranchNetwork net = BranchNetwork::build(map, 0.9, 1.6, 2.3, 0.5);
  ASSERT_EQ(net.points.size(), 9u);  // three points on each 1 m branch
  bool link01 = false, link12 = false;
  for (const auto& l : net.links) {
    const int a = net.points[l.from].branch, b = net.points[l.to].branch;
    if ((a == 0 && b == 1) || (a == 1 && b == 0)) link01 = true;
    if ((a == 1 && b == 2) || (a == 2 && b == 1)) link12 = true;
    EXPECT_LE(l.distance, 0.9 + 1e-12);
  }
  EXPECT_TRUE(link01);   // 0.7 m apart
  EXPECT_FALSE(link12);  // 1.3 m apart
  for (const auto& p : net.points) {
    if (p.branch == 1) {
      EXPECT_FALSE(p.from_ground) << "over water the branch is 3 m up";
    }
    if (p.branch == 2) {
      EXPECT_TRUE(p.from_ground);
    }
  }
  EXPECT_NEAR(horizontalDistanceToBranch(map.branches()[0], {6.3, 3.2}), 0.3, 1e-12);
  EXPECT_NEAR(horizontalDistanceToBranch(map.branches()[0], {6.0, 4.5}), 1.0, 1e-12);
}

TEST(EnvironmentMap, WorldSizesAreCheckedBeforeAllocation) {
  WorldSpec w;
  w.name = "w";
  w.bounds = {{0.0, 0.0}, {65536.0, 65537.0}};  // 65536 x 65537 cells overflow a 32-bit count
  auto refused = [&](double resolution, const std::string& words,
                     std::int64_t budget = limits::kDefaultMaxCells) {
    try {
      EnvironmentMap::fromWorld(w, resolution, budget);
      ADD_FAILURE() << "accepted at resolution " << resolution;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused(1.0, "65536 x 65537 cells");
  refused(1e-9, "resolution");
  refused(std::numeric_limits<double>::quiet_NaN(), "resolution");
  refused(std::numeric_limits<double>::infinity(), "resolution");
  w.bounds = {{-1e9, -1e9}, {1e9, 1e9}};
  refused(1.0, "bounds");
  w.bounds = {{0.0, 0.0}, {0.0, 3.0}};
  refused(0.1, "zero extent");
  w.bounds = {{0.0, 0.0}, {4.0, 3.0}};
  refused(1.0, "4 x 3 cells", 11);
  EXPECT_EQ(EnvironmentMap::fromWorld(w, 1.0, 12).cellCount(), 12);
}

TEST(EnvironmentMap, CellCountIsWide) {
  EXPECT_THROW(EnvironmentMap(1.0, Eigen::Vector2d::Zero(), 65536, 65537), core::InputError);
  EXPECT_THROW(EnvironmentMap(0.0, Eigen::Vector2d::Zero(), 2, 2), core::InputError);
  EXPECT_THROW(EnvironmentMap(1.0, Eigen::Vector2d(1e300, 0.0), 2, 2), core::InputError);
}

}  // namespace
}  // namespace mloco::world

namespace mloco::world {
namespace {

// The distance to the nearest blocked cell centre, by brute force; the border beyond the map counts
// as blocked when asked.
float bruteDistance(const std::vector<bool>& blocked, int sx, int sy, bool edge, int x, int y) {
  double best = std::numeric_limits<double>::infinity();
  const int pad = edge ? 1 : 0;
  for (int by = -pad; by < sy + pad; ++by)
    for (int bx = -pad; bx < sx + pad; ++bx) {
      const bool outside = bx < 0 || by < 0 || bx >= sx || by >= sy;
      if (!(outside || blocked[std::size_t(by) * sx + bx])) continue;
      best = std::min(best, std::hypot(double(bx - x), double(by - y)));
    }
  return float(best);
}

TEST(DistanceTransform, EqualsTheBruteForceDistanceOnSeededGrids) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const int sx = 5 + int(rng() % 40), sy = 5 + int(rng() % 40);
    const double density = trial < 2 ? 0.0 : 0.02 * double(rng() % 20);
    std::bernoulli_distribution cell(density);
    std::vector<bool> blocked(std::size_t(sx) * sy);
    for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = cell(rng);
    for (bool edge : {false, true}) {
      const std::vector<float> d = distanceTransform(blocked, sx, sy, edge);
      for (int y = 0; y < sy; ++y)
        for (int x = 0; x < sx; ++x) {
          const float want = bruteDistance(blocked, sx, sy, edge, x, y);
          const float got = d[std::size_t(y) * sx + x];
          if (std::isinf(want))
            ASSERT_TRUE(std::isinf(got)) << trial << " " << x << "," << y;
          else
            ASSERT_FLOAT_EQ(got, want) << "trial " << trial << " edge " << edge << " at " << x << "," << y;
        }
    }
  }
}

}  // namespace
}  // namespace mloco::world
