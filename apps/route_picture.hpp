#pragma once
// Drawing a map and a route on apps/plot's canvas: terrain classes in colour (shaded by elevation),
// walls, branches, the route coloured by mode, transitions as rings, start, goal and (for an
// unreachable goal) the closest reached point marked, and a legend. Written atomically.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "planner/route.hpp"
#include "world/environment_map.hpp"

namespace mloco::apps {

/// Points marked on the picture whether or not there is a route [m] in W.
struct RouteMarkers {
  Eigen::Vector2d start{0.0, 0.0};         ///< green square
  Eigen::Vector2d goal{0.0, 0.0};          ///< red disc
  std::optional<Eigen::Vector2d> closest;  ///< orange ring: nearest point reached (unreachable goal)
  std::vector<Eigen::Vector2d> trace;      ///< dark dashed line: where the robot went (a traverse)
  /// Later plans (a traverse's replans), drawn thinner and paler in their modes' colours.
  std::vector<const planner::Route*> replans;
};

/// Writes a PNG (`.png`) or SVG (`.svg`) picture of `map` with `route` (may be null) and `markers` to
/// `path`. `mode_names` fixes the colour of each mode (in that order). Throws core::InputError for an
/// unknown extension or an unwritable file; a failed write leaves no partial file.
void writeRoutePicture(const world::EnvironmentMap& map, const planner::Route* route,
                       const std::vector<std::string>& mode_names, const RouteMarkers& markers,
                       const std::string& path);

}  // namespace mloco::apps
