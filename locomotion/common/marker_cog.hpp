#pragma once
// The robot's centre of gravity estimated from one tracker frame (paper Fig. 13): segment
// midpoints weighed by the nominal mass fractions of the robot's semantics (tracker.cog).
#include <Eigen/Core>

#include "robots/robot_semantics.hpp"
#include "world/motion_capture.hpp"

namespace mloco::locomotion {

/// The frame's markers are in the semantics' marker order (robots::defaultMarkers builds them so).
Eigen::Vector3d markerCog(const robots::RobotSemantics& semantics, const world::MocapFrame& frame);

}  // namespace mloco::locomotion
