// The checker's footprint test (clearance, the solid cells' squares, FCL for walls only) against the
// reference: FCL alone over all the geometry. Every mode, random poses near obstacles and walls.
#include <gtest/gtest.h>

#include <random>

#include "planner/validity_checker.hpp"
#include "test_course.hpp"
#include "world/environment_map.hpp"

namespace mloco::planner {
namespace {

world::EnvironmentMap clutteredMap(std::uint32_t seed) {
  world::WorldSpec w = testing::testCourse();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0.5, 19.5), y(-2.5, 2.5), a(0.0, 2.0 * M_PI);
  for (int i = 0; i < 12; ++i) {  // walls at all angles, some low enough to pass over
    const Eigen::Vector2d c(x(rng), y(rng));
    const Eigen::Vector2d d(std::cos(a(rng)), std::sin(a(rng)));
    w.walls.push_back(
        {"w" + std::to_string(i), c - 0.6 * d, c + 0.6 * d, 0.05 + 0.1 * (i % 3), i % 4 ? 1.2 : 0.01});
  }
  world::EnvironmentMap map = world::EnvironmentMap::fromWorld(w, 0.1);
  auto& cls = map.layer(world::layers::kTerrainClass);
  for (int k = 0; k < 40; ++k) {  // obstacle cells not explained by any wall
    const auto cell = map.cellAt({x(rng), y(rng)});
    cls[map.linear(cell->x(), cell->y())] = float(world::TerrainClass::Obstacle);
  }
  map.updateClearance();
  return map;
}

TEST(Footprint, RasterTestAgreesWithFclEverywhere) {
  for (std::uint32_t seed : {1u, 2u}) {
    const world::EnvironmentMap map = clutteredMap(seed);
    const ModeSet modes = ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml");
    const ValidityChecker checker(map, modes);
    std::mt19937 rng(seed + 10);
    std::uniform_real_distribution<double> x(0.0, 20.0), y(-3.0, 3.0), a(-M_PI, M_PI);
    int collisions = 0, checked = 0;
    for (int k = 0; k < 4000; ++k) {
      const double px = x(rng), py = y(rng), yaw = a(rng);
      for (int m = 0; m < int(modes.modes.size()); ++m) {
        if (map.branches().empty() && modes.modes[m].kind == ModeModel::Kind::Branch) continue;
        const bool fast = checker.footprintCollides(m, px, py, yaw);
        const bool reference = checker.referenceCollides(m, px, py, yaw);
        ASSERT_EQ(fast, reference) << "mode " << modes.modes[m].name << " at (" << px << ", " << py << ", "
                                   << yaw << ")";
        collisions += reference;
        ++checked;
      }
    }
    // Both answers occur often, so the agreement means something.
    EXPECT_GT(collisions, checked / 10);
    EXPECT_LT(collisions, checked * 9 / 10);
  }
}

TEST(Footprint, StencilsAgreeWithTheFootprintTest) {
  const world::EnvironmentMap map = clutteredMap(3);
  const ModeSet modes = ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml");
  const ValidityChecker checker(map, modes);
  int collisions = 0, checked = 0;
  for (int m = 0; m < 2; ++m)  // the ground modes
    for (int h = 0; h < 8; ++h) {
      const Eigen::Vector2d offset = h < 4 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(0.05, 0.05);
      const CellStencil st = checker.stencil(m, offset, h * M_PI / 4);
      for (int iy = 0; iy < map.sizeY(); iy += 2)
        for (int ix = 0; ix < map.sizeX(); ix += 3) {
          const Eigen::Vector2d p = map.cellCenter(ix, iy) + offset;
          const bool expected = checker.footprintCollides(m, p.x(), p.y(), h * M_PI / 4);
          ASSERT_EQ(checker.stencilCollides(st, ix, iy), expected)
              << "mode " << m << " cell " << ix << ", " << iy;
          collisions += expected;
          ++checked;
        }
    }
  EXPECT_GT(collisions, checked / 20);
}

TEST(Footprint, MarginIsKept) {
  world::EnvironmentMap map(0.05, Eigen::Vector2d::Zero(), 40, 20, "<margin>");
  map.addLayer(world::layers::kElevation, 0.0f);
  auto& cls = map.addLayer(world::layers::kTerrainClass, float(world::TerrainClass::Ground));
  for (int iy = 0; iy < 20; ++iy)
    cls[map.linear(30, iy)] = float(world::TerrainClass::Obstacle);  // x in [1.5, 1.55)
  map.updateClearance();
  const ModeSet modes = ModeSet::parse(R"(
modes:
  - {name: w, kind: ground, footprint: {shape: cylinder, radius: 0.2}, speed: {ground: 1}, margin: 0.1}
)",
                                       "<m>");
  const ValidityChecker checker(map, modes);
  EXPECT_FALSE(checker.footprintCollides(0, 1.5 - 0.31, 0.5, 0.0));
  EXPECT_TRUE(checker.footprintCollides(0, 1.5 - 0.29, 0.5, 0.0));  // within radius + margin
  EXPECT_DOUBLE_EQ(checker.footprint(0).radius, 0.3);
}

}  // namespace
}  // namespace mloco::planner

namespace mloco::planner {
namespace {

// A cylinder turning on the spot is tested as one state; that must answer as testing every heading
// along the turn does.
TEST(Footprint, CylinderTurnOnTheSpotAnswersAsEveryHeading) {
  const world::EnvironmentMap map = clutteredMap(3);
  const ModeSet modes = ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml");
  const ValidityChecker checker(map, modes);
  const int biped = 0;
  ASSERT_EQ(checker.footprint(biped).shape, Footprint::Shape::Cylinder);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> x(0.0, 20.0), y(-3.0, 3.0), a(-M_PI, M_PI);
  int valid = 0;
  for (int k = 0; k < 2000; ++k) {
    const double px = x(rng), py = y(rng), y0 = a(rng), y1 = a(rng);
    bool every = true;
    for (int i = 0; i <= 32; ++i)
      every = every && checker.isValid({px, py, y0 + (y1 - y0) * i / 32.0, biped});
    ASSERT_EQ(checker.motionValid({px, py, y0, biped}, {px, py, y1, biped}), every) << px << ", " << py;
    valid += every;
  }
  EXPECT_GT(valid, 200);
  EXPECT_LT(valid, 1800);
}

}  // namespace
}  // namespace mloco::planner
