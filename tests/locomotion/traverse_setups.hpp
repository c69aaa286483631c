#pragma once
// Traverse setups shared by the supervisor's tests (tests/locomotion/supervisor_test.cpp,
// way_down_test.cpp).
#include <memory>

#include "locomotion/supervisor/supervisor.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::supervisor::testing {

/// Flat ground, 0,0 -> 6,0, and 30 N s from behind at 4 s while knuckle-walking: the robot falls
/// onto its front (a forced fall for the get-up and the replan).
inline TraverseSetup pushedOnFlatGround() {
  TraverseSetup s;
  s.world = world::parseWorld("name: flat\nbounds: {min: [-4, -4], max: [10, 4]}\nground: {enabled: true}\n",
                              "<test>");
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.from = {0.0, 0.0};
  s.to = {6.0, 0.0};
  s.time_limit = 90.0;
  s.push = walking::Push{300.0, 0.1, 4.0};
  s.push_angle = 0.0;
  return s;
}

}  // namespace mloco::locomotion::supervisor::testing
