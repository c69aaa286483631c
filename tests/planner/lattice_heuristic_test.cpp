// The lattice heuristic is a lower bound of the exact lattice optimum, tight on the test course,
// consistent along the lattice's steps, and +inf where the relaxation proves the goal unreachable.
#include "planner/lattice_heuristic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "planner/route_planner.hpp"
#include "test_course.hpp"

namespace mloco::planner {
namespace {

constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};

int cellOf(const world::EnvironmentMap& map, const Eigen::Vector2d& p) {
  const auto c = map.cellAt(p);
  return map.linear(c->x(), c->y());
}

TEST(LatticeHeuristic, LowerBoundAndTightOnTheCourse) {
  const world::EnvironmentMap map = world::EnvironmentMap::fromWorld(testing::testCourse(), 0.1);
  RoutePlanner planner(map, ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml"));
  const ValidityChecker& ck = planner.checker();
  const std::vector<int> ground{0, 1};
  const std::vector<std::uint16_t> steps = latticeSteps(ck, ground);
  LatticeHeuristic h(ck, ground, steps);
  const Eigen::Vector2d from(1.0, 0.0), to(19.0, 0.0);
  ASSERT_TRUE(h.compute(cellOf(map, to), cellOf(map, from), [] { return false; }));
  EXPECT_EQ(h.at(cellOf(map, to)), 0.0);

  PlanRequest req;
  req.from = from;
  req.to = to;
  req.weights = {1.0};
  req.refine = false;
  req.time_budget = 10.0;
  const PlanResult r = planner.plan(req);
  ASSERT_EQ(r.status, PlanResult::Status::Found);
  const double lower = h.at(cellOf(map, from));
  EXPECT_LE(lower, r.lattice_cost + 1e-9);  // admissible
  EXPECT_GE(lower, 0.8 * r.lattice_cost);   // mode changes on the ground are free in the relaxation
  EXPECT_LT(18.0 / ck.modes().topSpeed(), 0.6 * lower);  // far tighter than distance / top speed

  // Consistent: across every lattice step, the bound drops by no more than the step costs.
  int checked = 0;
  for (int iy = 0; iy < map.sizeY(); ++iy)
    for (int ix = 0; ix < map.sizeX(); ++ix)
      for (int gi = 0; gi < 2; ++gi) {
        const int c = map.linear(ix, iy);
        const double hc = h.at(c);
        for (int k = 0; k < 8; ++k) {
          if (!(steps[std::size_t(gi) * map.cellCount() + c] & (1u << k))) continue;
          const int n = map.linear(ix + kDx[k], iy + kDy[k]);
          const double len = (k & 1) ? 0.1 * M_SQRT2 : 0.1;
          const double v0 = ck.speedAt(ground[gi], ix, iy);
          const double v1 = ck.speedAt(ground[gi], ix + kDx[k], iy + kDy[k]);
          const double cost = 0.5 * len * (1.0 / v0 + 1.0 / v1);
          if (std::isfinite(hc)) {
            EXPECT_LE(hc, cost + h.at(n) + 1e-6);
          }
          ++checked;
        }
      }
  EXPECT_GT(checked, 10000);
}

TEST(LatticeHeuristic, InfiniteAcrossWaterWithoutBranches) {
  world::WorldSpec w = testing::testCourse();
  w.branches.clear();
  const world::EnvironmentMap map = world::EnvironmentMap::fromWorld(w, 0.1);
  RoutePlanner planner(map, ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml"));
  const std::vector<int> ground{0, 1};
  const std::vector<std::uint16_t> steps = latticeSteps(planner.checker(), ground);
  LatticeHeuristic h(planner.checker(), ground, steps);
  ASSERT_TRUE(h.compute(cellOf(map, {19.0, 0.0}), cellOf(map, {14.0, 0.0}), [] { return false; }));
  EXPECT_TRUE(std::isinf(h.at(cellOf(map, {14.0, 0.0}))));
  EXPECT_TRUE(std::isfinite(h.at(cellOf(map, {18.0, 0.0}))));
}

TEST(LatticeHeuristic, StopsWhenAsked) {
  const world::EnvironmentMap map = world::EnvironmentMap::fromWorld(testing::testCourse(), 0.1);
  RoutePlanner planner(map, ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml"));
  const std::vector<int> ground{0, 1};
  const std::vector<std::uint16_t> steps = latticeSteps(planner.checker(), ground);
  LatticeHeuristic h(planner.checker(), ground, steps);
  EXPECT_FALSE(h.compute(cellOf(map, {19.0, 0.0}), cellOf(map, {1.0, 0.0}), [] { return true; }));
}

}  // namespace
}  // namespace mloco::planner
