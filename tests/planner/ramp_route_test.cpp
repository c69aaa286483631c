// Ground modes respect their slope limits on ramps (docs/planner.md, docs/world-format.md "ramps[]"): a
// plateau 0.6 m high is reached by a short 25 degree ramp or a longer 15 degree one. The biped (max_slope
// 0.35 rad = 20 degrees) must take the gentle ramp, the quadruped (0.5 rad = 28.6 degrees) the steep one.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/route_planner.hpp"
#include "world/world_file.hpp"

namespace mloco::planner {
namespace {

world::WorldSpec plateauWorld() {
  const double steep_run = 0.6 / std::tan(25.0 * M_PI / 180.0);
  const double gentle_run = 0.6 / std::tan(15.0 * M_PI / 180.0);
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "bounds: {min: [0, -3], max: [10, 3]}\n"
       << "patches:\n  - {name: plateau, area: {min: [6, -3], max: [10, 3]}, top: 0.6}\n"
       << "ramps:\n"
       << "  - {name: steep, from: [" << 6.0 - steep_run << ", 0, 0], to: [6, 0, 0.6], width: 1.2}\n"
       << "  - {name: gentle, from: [" << 6.0 - gentle_run << ", 2.2, 0], to: [6, 2.2, 0.6], width: 1.2}\n";
  return world::parseWorld(yaml.str(), "<plateau>");
}

/// One ground mode with the default model's numbers (planner/default_modes.yaml).
ModeSet single(const std::string& which) {
  const std::string biped = R"(
modes:
  - name: biped
    kind: ground
    footprint: {shape: cylinder, radius: 0.18, height: 1.0}
    speed: {ground: 0.5, rough: 0.12}
    max_slope: 0.35
    max_step: 0.08
)";
  const std::string quadruped = R"(
modes:
  - name: quadruped
    kind: ground
    footprint: {shape: box, length: 0.8, width: 0.6, height: 0.7}
    speed: {ground: 0.6, rough: 0.4}
    max_slope: 0.5
    max_step: 0.12
)";
  return ModeSet::parse(which == "biped" ? biped : quadruped, "<" + which + ">");
}

struct RampUse {
  int steep = 0;   ///< route samples on the steep ramp's incline
  int gentle = 0;  ///< on the gentle one's
  std::vector<int> steep_modes;
};

RampUse rampUse(const PlanResult& r) {
  RampUse use;
  for (std::size_t i = 0; i + 1 < r.states.size(); ++i) {
    const Eigen::Vector2d a = r.states[i].position(), b = r.states[i + 1].position();
    const int n = std::max(1, int(std::ceil((b - a).norm() / 0.02)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (double(k) / n);
      if (p.x() < 5.0 || p.x() > 5.9) continue;  // the part of the run both ramps share
      if (std::abs(p.y()) < 0.6) ++use.steep, use.steep_modes.push_back(r.states[i].mode);
      if (std::abs(p.y() - 2.2) < 0.6) ++use.gentle;
    }
  }
  return use;
}

PlanResult planUp(const world::EnvironmentMap& map, const ModeSet& modes) {
  RoutePlanner planner(map, modes);
  PlanRequest req;
  req.from = {1.0, 0.0};
  req.to = {8.0, 0.0};
  req.time_budget = 10.0;
  PlanResult r = planner.plan(req);
  EXPECT_EQ(r.status, PlanResult::Status::Found);
  EXPECT_TRUE(planner.pathValid(r.states));
  return r;
}

TEST(RampRoute, BipedAvoidsTheSteepRampQuadrupedTakesIt) {
  const world::EnvironmentMap map = world::EnvironmentMap::fromWorld(plateauWorld(), 0.05);
  const RampUse biped = rampUse(planUp(map, single("biped")));
  EXPECT_EQ(biped.steep, 0);
  EXPECT_GT(biped.gentle, 20);
  const RampUse quadruped = rampUse(planUp(map, single("quadruped")));
  EXPECT_GT(quadruped.steep, 20);
  EXPECT_EQ(quadruped.gentle, 0);
}

TEST(RampRoute, WithEveryModeTheSteepRampIsClimbedOnFourLimbs) {
  const world::EnvironmentMap map = world::EnvironmentMap::fromWorld(plateauWorld(), 0.05);
  const ModeSet modes = ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml");
  const RampUse use = rampUse(planUp(map, modes));
  // The short way (a 2 s change of mode included) beats the detour at biped speed.
  EXPECT_GT(use.steep, 20);
  for (int m : use.steep_modes) EXPECT_EQ(m, modes.index("quadruped"));
}

}  // namespace
}  // namespace mloco::planner
