// Moving AI benchmark maps planned with a single small ground mode: the route may be any-angle, but
// never more than 5% longer than the scenario file's optimal (8-connected, no corner cutting) length.
#include <gtest/gtest.h>

#include <filesystem>

#include "planner/route_planner.hpp"
#include "walker_modes.hpp"
#include "world/map_import.hpp"

namespace mloco::planner {
namespace {

const std::string kDir = std::string(MLOCO_SHARED_DIR) + "/benchmarks/movingai";

ModeSet walker() {
  return testing::walkerModes();
}

void checkMap(const std::string& map_file, const std::string& scen_file, int samples) {
  if (!std::filesystem::exists(kDir + "/" + map_file)) GTEST_SKIP() << "no " << kDir << "/" << map_file;
  const world::EnvironmentMap map = world::loadMovingAiMap(kDir + "/" + map_file);
  const auto scenarios = world::loadMovingAiScenarios(kDir + "/" + scen_file);
  ASSERT_FALSE(scenarios.empty());
  RoutePlanner planner(map, walker());
  int checked = 0;
  for (int k = 0; k < samples; ++k) {
    // Spread over the file; its later buckets hold the longer problems.
    const auto& s = scenarios[(scenarios.size() - 1) * (k + 1) / samples];
    ASSERT_EQ(s.width, map.sizeX());
    ASSERT_EQ(s.height, map.sizeY());
    PlanRequest req;
    req.from = world::movingAiCellCenter(map, s.start.x(), s.start.y());
    req.to = world::movingAiCellCenter(map, s.goal.x(), s.goal.y());
    req.seed = k + 1;
    req.time_budget = 20.0;
    const PlanResult r = planner.plan(req);
    ASSERT_EQ(r.status, PlanResult::Status::Found) << map_file << " scenario to " << s.goal.transpose();
    EXPECT_TRUE(planner.pathValid(r.states));
    EXPECT_LE(r.route.length(), 1.05 * s.optimal_length + 1e-6)
        << map_file << " from " << s.start.transpose() << " to " << s.goal.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, samples);
}

TEST(MovingAi, Arena) {
  checkMap("arena.map", "arena.map.scen", 8);
}
TEST(MovingAi, Den520d) {
  checkMap("den520d.map", "den520d.map.scen", 5);
}
TEST(MovingAi, Boston) {
  checkMap("Boston_0_256.map", "Boston_0_256.map.scen", 5);
}
TEST(MovingAi, Maze32) {
  checkMap("maze-32-32-2.map", "maze-32-32-2-even-1.scen", 6);
}
TEST(MovingAi, Random512) {
  checkMap("random512-10-0.map", "random512-10-0.map.scen", 3);
}

}  // namespace
}  // namespace mloco::planner
