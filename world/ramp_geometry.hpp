#pragma once
// Geometry of a ramp (world_spec.hpp RampSpec), shared by the ODE world, the environment map, the
// recorded scene and the pictures, so that all of them describe the same solid.
//
// The ramp is one box, the slab: its top face is the incline from the lower end to the higher end, of
// the ramp's width; it is thick enough to reach kRampFooting below the lower of the ground and the lower
// end under the higher end. Its end faces are square to the incline, so under the higher end the slab
// reaches out by (rise + footing) * tan(grade) below the top edge (a steep bank, hidden by a landing
// there); under the lower end it stays beneath the incline.
#include <Eigen/Core>
#include <array>
#include <optional>

#include "world/world_spec.hpp"

namespace mloco::world {

/// [m]: how far the slab reaches below the lower of the ground and the ramp's lower end.
constexpr double kRampFooting = 0.1;

/// The ramp's slab as a box: centre in W, full extents (along the incline, across, thickness), the
/// heading of the ascent about z and the pitch about the box's y axis after the yaw (negative: the
/// +x end is higher), all [m] and [rad]. Orientation R = Rz(yaw) * Ry(pitch).
struct RampSlab {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double yaw = 0.0;
  double pitch = 0.0;
};

/// The ramp's ends ordered by height and its frame in the ground plane.
struct RampFrame {
  Eigen::Vector3d low = Eigen::Vector3d::Zero();      ///< centre of the lower edge [m]
  Eigen::Vector3d high = Eigen::Vector3d::Zero();     ///< centre of the higher edge [m]
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();   ///< unit, from low to high in the ground plane
  Eigen::Vector2d across = Eigen::Vector2d::UnitY();  ///< unit, `along` turned +90 degrees
  double run = 1.0;                                   ///< horizontal length [m]
  double rise = 0.0;                                  ///< high.z - low.z >= 0 [m]
  double grade = 0.0;                                 ///< atan(rise / run) [rad]
};

/// Horizontal run [m] of a ramp (its ends' distance in the ground plane).
double rampRun(const RampSpec& ramp);
/// Grade atan(|rise| / run) [rad]; needs a run > 0.
double rampGrade(const RampSpec& ramp);
RampFrame rampFrame(const RampSpec& ramp);
/// The slab; `base` [m] is the height the footing is measured from (the lower of the ground and the
/// ramp's lower end; the lower end alone without ground).
RampSlab rampSlab(const RampSpec& ramp, double base);
/// The footing base of a ramp in `world`: min(ground height, lower end) with ground, else the lower end.
double rampBase(const WorldSpec& world, const RampSpec& ramp);

/// The slab's upper surface over `p` in the ground plane: height [m] and slope [rad] of the incline
/// where p lies over the top face (edges included), of the steep bank beyond the higher end, or
/// nullopt elsewhere.
struct RampSurface {
  double height = 0.0;
  double slope = 0.0;
};
std::optional<RampSurface> rampSurfaceAt(const RampSpec& ramp, double base, const Eigen::Vector2d& p);

/// The four corners of the ramp's top face in W, counter-clockwise from the lower end's right corner.
std::array<Eigen::Vector3d, 4> rampCorners(const RampSpec& ramp);

}  // namespace mloco::world
