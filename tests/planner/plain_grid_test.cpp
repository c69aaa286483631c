// The plain grid's search and refinement shortcuts (docs/planner.md "Heuristic", "Refinement"): the
// search gives the same route after its 16-bit stamps wrap, and a line the checker's quick test says
// runs into a solid cell is never a valid motion.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "planner/mode_lattice_planner.hpp"
#include "planner/route_planner.hpp"
#include "walker_modes.hpp"
#include "world/map_import.hpp"

namespace mloco::planner {
namespace {

const std::string kMap = std::string(MLOCO_SHARED_DIR) + "/benchmarks/movingai/maze-32-32-2.map";

ModeSet walker() {
  return testing::walkerModes();
}

// Two free cells far apart on the maze, found by scanning from opposite corners.
std::pair<Eigen::Vector2d, Eigen::Vector2d> farApart(const ValidityChecker& checker) {
  const auto& map = checker.map();
  auto free = [&](int ix, int iy) {
    const Eigen::Vector2d p = map.cellCenter(ix, iy);
    return checker.isValid({p.x(), p.y(), 0.0, 0});
  };
  Eigen::Vector2d a, b;
  for (int k = 0;; ++k)
    if (free(k % map.sizeX(), k / map.sizeX())) {
      a = map.cellCenter(k % map.sizeX(), k / map.sizeX());
      break;
    }
  for (int k = map.cellCount() - 1;; --k)
    if (free(k % map.sizeX(), k / map.sizeX())) {
      b = map.cellCenter(k % map.sizeX(), k / map.sizeX());
      break;
    }
  return {a, b};
}

TEST(PlainGrid, SameRouteAfterTheStampsWrap) {
  if (!std::filesystem::exists(kMap)) GTEST_SKIP() << "no " << kMap;
  const world::EnvironmentMap map = world::loadMovingAiMap(kMap);
  RoutePlanner planner(map, walker());
  ModeLattice lattice(planner.checker());
  ASSERT_TRUE(lattice.plainGrid());
  const auto [a, b] = farApart(planner.checker());
  const auto none = [] { return false; };
  const ModeLattice::Result first = lattice.search(a, b, none);
  ASSERT_EQ(first.status, ModeLattice::Status::Found);
  ASSERT_GT(first.expansions, 50u);
  // 34,000 searches (each one generation of the 16-bit stamps, cleared every 32,766), both ways.
  for (int k = 0; k < 17000; ++k) {
    ASSERT_EQ(lattice.search(b, a, none).status, ModeLattice::Status::Found);
    const ModeLattice::Result r = lattice.search(a, b, none);
    if (k % 1000 != 999) continue;
    ASSERT_EQ(r.status, ModeLattice::Status::Found);
    EXPECT_EQ(r.cost, first.cost);
    EXPECT_EQ(r.expansions, first.expansions);
    ASSERT_EQ(r.states.size(), first.states.size());
    for (std::size_t i = 0; i < r.states.size(); ++i)
      EXPECT_EQ(r.states[i].position(), first.states[i].position());
  }
}

TEST(PlainGrid, LinesIntoSolidCellsAreNeverValid) {
  if (!std::filesystem::exists(kMap)) GTEST_SKIP() << "no " << kMap;
  const world::EnvironmentMap map = world::loadMovingAiMap(kMap);
  RoutePlanner planner(map, walker());
  const ValidityChecker& checker = planner.checker();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const world::Rect box = map.bounds();
  int refused = 0, valid = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d p = box.min + (box.max - box.min).cwiseProduct(Eigen::Vector2d(u(rng), u(rng)));
    const Eigen::Vector2d q = p + 6.0 * Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5);
    const double h = std::atan2(q.y() - p.y(), q.x() - p.x());
    const PlanState a{p.x(), p.y(), h, 0}, b{q.x(), q.y(), h, 0};
    if (!checker.isValid(a)) continue;
    const bool hits = checker.lineHitsSolid(a, b);
    const bool ok = checker.motionValid(a, b);
    EXPECT_FALSE(hits && ok) << "from " << p.transpose() << " to " << q.transpose();
    refused += hits;
    valid += ok;
  }
  // Both answers occur often enough for the check to mean something.
  EXPECT_GT(refused, 500);
  EXPECT_GT(valid, 500);
}

}  // namespace
}  // namespace mloco::planner
