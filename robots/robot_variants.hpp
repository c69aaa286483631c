#pragma once
// Variants of a robot model for robustness studies: the same URDF with every link's mass and
// inertia scaled by one factor (geometry, limits and gains' sources unchanged).
#include <string>

#include "robots/robot_model.hpp"

namespace mloco::robots {

/// URDF text with every <mass value> and every <inertia> entry multiplied by `factor` (> 0).
/// Throws core::InputError(source, "mass scale", reason) for a factor <= 0 or unparsable numbers.
std::string scaleUrdfMass(const std::string& urdf, double factor, const std::string& source);

/// The embedded gorilla2 model with masses and inertias scaled by `factor`; source
/// "<gorilla2 x FACTOR mass>".
RobotModel scaledDefaultRobot(double factor);

/// A URDF file's model with masses and inertias scaled by `factor`.
RobotModel scaledRobotFile(const std::string& path, double factor);

}  // namespace mloco::robots
