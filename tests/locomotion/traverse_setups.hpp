#pragma once
// Traverse setups shared by the supervisor's tests (tests/locomotion/supervisor_test.cpp,
// way_down_test.cpp).
#include <memory>
#include <string>

#include "locomotion/supervisor/supervisor.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::supervisor::testing {

/// Flat ground from x = `x_min` to `x_max` (y within +-4 m), the default robot from 0,0 to 6,0.
inline TraverseSetup onFlatGround(int x_min, int x_max) {
  TraverseSetup s;
  s.world = world::parseWorld("name: flat\nbounds: {min: [" + std::to_string(x_min) + ", -4], max: [" +
                                  std::to_string(x_max) + ", 4]}\nground: {enabled: true}\n",
                              "<test>");
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.from = {0.0, 0.0};
  s.to = {6.0, 0.0};
  return s;
}

/// Flat ground, 0,0 -> 6,0, and 30 N s from behind at 4 s while knuckle-walking: the robot falls
/// onto its front (a forced fall for the get-up and the replan).
inline TraverseSetup pushedOnFlatGround() {
  TraverseSetup s = onFlatGround(-4, 10);
  s.time_limit = 90.0;
  s.push = walking::Push{300.0, 0.1, 4.0};
  s.push_angle = 0.0;
  return s;
}

}  // namespace mloco::locomotion::supervisor::testing
