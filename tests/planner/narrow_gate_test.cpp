// Narrow openings between walls: the planner sees the walls' square caps, as the physics builds them,
// and passes an opening with less than a cell of slack in the mode that fits, at any offset of the
// opening against the grid (planner/narrow_openings.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "planner/route_planner.hpp"
#include "world/environment_map.hpp"

namespace mloco::planner {
namespace {

using world::EnvironmentMap;
using world::TerrainClass;

// The measured passage widths of planner/default_modes.yaml: biped 0.66 m, quadruped 0.70 m (footprint
// width plus twice the margin); the quadruped is faster, so a route takes it wherever it fits.
/// The quadruped's mode model (the designed footprint), shared by both mode sets below.
const std::string kQuadrupedMode = R"(
  - name: quadruped
    kind: ground
    footprint: {shape: box, length: 0.8, width: 0.6, height: 0.7}
    margin: 0.05
    speed: {ground: 0.27}
    max_slope: 0.2
    max_step: 0.05
)";

const std::string kModes = R"(
modes:
  - name: biped
    kind: ground
    footprint: {shape: cylinder, radius: 0.28, height: 1.0}
    margin: 0.05
    speed: {ground: 0.15}
    max_slope: 0.2
    max_step: 0.05)" + kQuadrupedMode +
                           R"(transitions:
  - {from: biped, to: quadruped, time: 2.7, on: [ground]}
  - {from: quadruped, to: biped, time: 2.7, on: [ground]}
)";

const std::string kQuadrupedOnly = "modes:" + kQuadrupedMode;

constexpr double kThickness = 0.1;

// A barrier across the whole world at x = gate_x with one gate of `width` between the walls' boxes
// (their caps included) centred on y = gate_y. The only way east is through the gate.
world::WorldSpec gateWorld(double gate_x, double gate_y, double width) {
  world::WorldSpec w;
  w.name = "narrow_gate";
  w.source = "<narrow gate>";
  w.bounds = {{0.0, -2.5}, {6.0, 2.5}};
  const double end = 0.5 * width + 0.5 * kThickness;  // centre line's end: half a thickness in
  w.walls.push_back({"north", {gate_x, gate_y + end}, {gate_x, 2.7}, kThickness, 1.5});
  w.walls.push_back({"south", {gate_x, gate_y - end}, {gate_x, -2.7}, kThickness, 1.5});
  return w;
}

struct Plan {
  EnvironmentMap map;
  ModeSet modes;
  RoutePlanner planner;
  PlanResult result;
  Plan(const world::WorldSpec& world, const std::string& modes_yaml)
      : map(EnvironmentMap::fromWorld(world, 0.1)),
        modes(ModeSet::parse(modes_yaml, "<narrow gate modes>")),
        planner(map, modes) {
    PlanRequest req;
    req.from = {1.0, 0.0};
    req.to = {5.0, 0.0};
    req.time_budget = 20.0;
    result = planner.plan(req);
  }
};

// The mode of the motion that crosses x = gate_x, or -1 if none does.
int modeAcross(const std::vector<PlanState>& states, double gate_x) {
  for (std::size_t i = 0; i + 1 < states.size(); ++i)
    if ((states[i].x - gate_x) * (states[i + 1].x - gate_x) <= 0.0 && states[i].x != states[i + 1].x)
      return states[i].mode;
  return -1;
}

// Gate centres at several offsets against the 0.1 m grid (cell edges at multiples of 0.1 m).
const double kOffsets[][2] = {{3.0, 0.0},    {3.013, 0.013},  {3.027, 0.027}, {3.05, 0.041},
                              {3.071, 0.05}, {2.988, -0.066}, {3.033, 0.083}};

TEST(NarrowGate, PassedByTheModeThatFitsAtAnyOffsetAgainstTheGrid) {
  for (const auto& o : kOffsets) {
    SCOPED_TRACE("gate at x " + std::to_string(o[0]) + ", y " + std::to_string(o[1]));
    Plan p(gateWorld(o[0], o[1], 0.68), kModes);  // 2 cm of slack for the biped, 2 cm short for the quadruped
    ASSERT_EQ(p.result.status, PlanResult::Status::Found);
    EXPECT_TRUE(p.planner.pathValid(p.result.states));
    EXPECT_EQ(modeAcross(p.result.states, o[0]), p.modes.index("biped"));
  }
}

TEST(NarrowGate, RefusedToTheModeThatDoesNotFitAtAnyOffset) {
  for (const auto& o : kOffsets) {
    SCOPED_TRACE("gate at x " + std::to_string(o[0]) + ", y " + std::to_string(o[1]));
    EXPECT_EQ(Plan(gateWorld(o[0], o[1], 0.68), kQuadrupedOnly).result.status,
              PlanResult::Status::Unreachable);
    // 0.71 m: 1 cm of slack for the quadruped, which then takes it (it is the faster mode).
    Plan wide(gateWorld(o[0], o[1], 0.71), kModes);
    ASSERT_EQ(wide.result.status, PlanResult::Status::Found);
    EXPECT_EQ(modeAcross(wide.result.states, o[0]), wide.modes.index("quadruped"));
  }
}

TEST(NarrowGate, TheWallsCapsAreSeen) {
  // Centre lines' ends 0.74 m apart, but the boxes' caps leave 0.64 m: no mode fits (biped 0.66 m).
  const world::WorldSpec w = gateWorld(3.0, 0.0, 0.64);
  ASSERT_NEAR((w.walls[0].from - w.walls[1].from).norm(), 0.74, 1e-12);
  EXPECT_EQ(Plan(w, kModes).result.status, PlanResult::Status::Unreachable);
}

TEST(NarrowGate, TheRasterHoldsTheCaps) {
  world::WorldSpec w;
  w.bounds = {{0.0, 0.0}, {2.0, 2.0}};
  w.walls.push_back({"w", {0.52, 1.0}, {1.38, 1.0}, 0.1, 1.5});  // box from x 0.47 to 1.43
  const EnvironmentMap map = EnvironmentMap::fromWorld(w, 0.1);
  const auto cls = [&](double x, double y) {
    const auto c = map.cellAt({x, y});
    return map.terrainClass(c->x(), c->y());
  };
  EXPECT_EQ(cls(1.45, 1.0), TerrainClass::Obstacle);  // the cell [1.4, 1.5): the east cap only
  EXPECT_EQ(cls(0.45, 1.0), TerrainClass::Obstacle);  // the cell [0.4, 0.5): the west cap only
  EXPECT_EQ(cls(1.55, 1.0), TerrainClass::Ground);
  EXPECT_EQ(cls(0.35, 1.0), TerrainClass::Ground);
  EXPECT_NEAR(w.walls[0].boxLength(), 0.96, 1e-12);
}

}  // namespace
}  // namespace mloco::planner
