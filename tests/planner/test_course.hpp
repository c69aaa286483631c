#pragma once
// The planner's test course, west to east: flat start, a 2 m passage 0.56 m wide (biped only), flat,
// rough ground (quadruped much faster), flat, a river with a row of five branches 0.6 m apart at 2 m,
// flat goal. The only way east is through the passage; the only way over the river is the branches.
#include "world/world_spec.hpp"

namespace mloco::planner::testing {

inline world::WorldSpec testCourse() {
  world::WorldSpec w;
  w.name = "test_course";
  w.source = "<test course>";
  w.bounds = {{0.0, -3.0}, {20.0, 3.0}};
  const double y = 0.33;  // wall centre lines; 0.1 thick -> 0.56 m inner width
  w.walls.push_back({"passage_north", {5.0, y}, {7.0, y}, 0.1, 1.5});
  w.walls.push_back({"passage_south", {5.0, -y}, {7.0, -y}, 0.1, 1.5});
  w.walls.push_back({"barrier_north", {5.0, y}, {5.0, 3.2}, 0.1, 1.5});
  w.walls.push_back({"barrier_south", {5.0, -y}, {5.0, -3.2}, 0.1, 1.5});
  world::RoughSpec rough;
  rough.name = "rocks";
  rough.area = {{9.0, -3.0}, {14.0, 3.0}};
  rough.amplitude = 0.04;
  rough.cell = 0.1;
  rough.seed = 3;
  w.rough.push_back(rough);
  world::WaterSpec river;
  river.name = "river";
  river.area = {{15.3, -3.0}, {17.1, 3.0}};
  w.water.push_back(river);
  for (int i = 0; i < 5; ++i) {
    world::BranchSpec b;
    b.name = "bar" + std::to_string(i + 1);
    b.center = {15.0 + 0.6 * i, 0.0, 2.0};
    b.direction = {0.0, 1.0, 0.0};
    b.length = 1.0;
    w.branches.push_back(b);
  }
  return w;
}

}  // namespace mloco::planner::testing
