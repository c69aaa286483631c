#pragma once
// The heights of a rough-ground area (RoughSpec), computed once and shared by the ODE heightfield and
// the planner's environment map so that both see the same terrain. Heights come from seeded value
// noise, are 0 on the area's border (the rough patch meets the flat ground without a step) and peak at
// exactly the spec's amplitude.
#include "world/world_spec.hpp"

#include <Eigen/Core>
#include <vector>

namespace mloco::world {

/// A regular grid of heights above the ground plane.
struct HeightGrid {
  int nx = 0;                        ///< samples along x
  int ny = 0;                        ///< samples along y
  double cell = 0.0;                 ///< sample spacing [m]
  Eigen::Vector2d origin{0.0, 0.0};  ///< = area.min; sample (ix, iy) is at origin + cell*(ix, iy)
  std::vector<double> heights;       ///< row-major, index iy*nx+ix, [m] above the ground, >= 0

  /// Size of the covered rectangle [m] (cell*(n-1) per axis; at most the spec's area).
  Eigen::Vector2d extent() const;
  double sample(int ix, int iy) const { return heights[static_cast<std::size_t>(iy) * nx + ix]; }
  /// Height at (x, y) [m]: bilinear inside the grid, 0 outside.
  double at(double x, double y) const;
  /// Steepness of the bilinear surface at (x, y): |gradient| [m/m] (tan of the slope angle), 0 outside.
  double slopeAt(double x, double y) const;
  /// Standard deviation [m] of the heights sampled at spacing min(cell, radius/2) over the disc of
  /// `radius` [m] around (x, y), ground outside the grid counting as 0. 0 for radius <= 0.
  double roughnessAt(double x, double y, double radius) const;
  /// Highest sample [m].
  double maxHeight() const;
};

/// Deterministic in spec.seed (same spec, same heights on every platform with IEEE doubles).
/// Samples: floor(size/cell) + 1 per axis (the grid does not reach past the area).
HeightGrid makeRoughHeights(const RoughSpec& spec);

}  // namespace mloco::world
