#pragma once
// The height of the solid surface a world offers below a point: what a body hanging above it can
// touch. Used where a controller must keep clear of the ground (the brachiation swing below a low
// branch) without building the environment map.
#include <Eigen/Core>
#include <optional>

#include "world/world_spec.hpp"

namespace mloco::world {

/// The highest solid surface over `p` in the ground plane [m]: the ground plane (or, over water or a
/// gap, its bed `depth` below), raised patches, rough ground at its peak amplitude, ramps; nullopt
/// where there is none (no ground, nothing built there).
std::optional<double> supportHeight(const WorldSpec& world, const Eigen::Vector2d& p);

/// The highest supportHeight() over the disc of `radius` [m] around `p`, sampled on a grid of
/// `step` [m] (nullopt when the disc has no support anywhere).
std::optional<double> highestSupportNear(const WorldSpec& world, const Eigen::Vector2d& p, double radius,
                                         double step = 0.05);

}  // namespace mloco::world
