#pragma once
// One small ground mode for planning on Moving AI grid maps (the benchmarks' walker): a 0.1 m
// cylinder at 1 m/s on every passable cell, tests and benchmark alike.
#include "planner/mode_models.hpp"

namespace mloco::planner::testing {

inline ModeSet walkerModes() {
  return ModeSet::parse(R"(
modes:
  - name: walker
    kind: ground
    footprint: {shape: cylinder, radius: 0.1, height: 1.0}
    speed: {ground: 1.0, rough: 1.0}
    max_slope: 0.5
    max_step: 0.5
)",
                        "<walker>");
}

}  // namespace mloco::planner::testing
