#pragma once
// Drawing a map and a route with cairo: terrain classes in colour (shaded by elevation), walls,
// branches, the route coloured by mode, transitions as rings, start and goal marked, and a legend.
#include <string>
#include <vector>

#include "planner/route.hpp"
#include "world/environment_map.hpp"

namespace mloco::planner {

/// Writes a PNG (`.png`) or SVG (`.svg`) picture of `map` with `route` (may be null) to `path`.
/// `mode_names` fixes the colour of each mode (in that order). Throws core::InputError for an unknown
/// extension or an unwritable file.
void writeRoutePicture(const world::EnvironmentMap& map, const Route* route,
                       const std::vector<std::string>& mode_names, const std::string& path);

}  // namespace mloco::planner
