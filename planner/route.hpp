#pragma once
// A planned route as a value: stretches each covered in one locomotion mode, and the mode changes
// between them. Written as JSON (routeToJson) and drawn by apps/route_picture.hpp.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mloco::planner {

struct RouteSegment {
  std::string mode;
  std::vector<Eigen::Vector3d> waypoints;  ///< (x [m], y [m], heading [rad]) in W, in travel order
  double time = 0.0;                       ///< estimated travel time [s]
  double length = 0.0;                     ///< [m], in the ground plane
};

struct RouteTransition {
  Eigen::Vector2d where{0.0, 0.0};  ///< [m] in W
  std::string from;
  std::string to;
  double time = 0.0;  ///< [s]
};

struct Route {
  std::vector<RouteSegment> segments;
  /// transitions[i] joins segments[i] and segments[i + 1].
  std::vector<RouteTransition> transitions;

  double travelTime() const;      ///< sum of segment times [s]
  double transitionTime() const;  ///< sum of transition times [s]
  double totalTime() const { return travelTime() + transitionTime(); }
  double length() const;  ///< [m]
  /// Length [m] covered in `mode`.
  double lengthIn(const std::string& mode) const;
};

/// {"total_time", "travel_time", "transition_time", "length", "segments": [{"mode", "time", "length",
///  "waypoints": [[x, y, heading], ...]}], "transitions": [{"where": [x, y], "from", "to", "time"}]}
nlohmann::json routeToJson(const Route& route);
/// Writes routeToJson(route) to `path` (InputError with MissingFile when it cannot be written).
void writeRouteJson(const Route& route, const std::string& path);

}  // namespace mloco::planner
