#pragma once
// The legs of a biped as the model builds them: per side the hip (roll then pitch), knee, ankle
// (pitch then roll) and sole, with the lengths read from the URDF at q = 0 and the foot's size from
// its collision box. Closed-form inverse kinematics for a sole held parallel to the pelvis.
#include <Eigen/Core>
#include <array>

#include "robots/robot_model.hpp"
#include "robots/robot_semantics.hpp"

namespace mloco::locomotion::biped {

/// The joint coordinates (indices into q) of one leg.
struct LegJoints {
  int hip_roll = -1, hip_pitch = -1, knee = -1, ankle_pitch = -1, ankle_roll = -1;
};

/// Joint angles of one leg [rad].
struct LegAngles {
  double hip_roll = 0.0, hip_pitch = 0.0, knee = 0.0, ankle_pitch = 0.0, ankle_roll = 0.0;
};

struct LegGeometry {
  LegJoints joints;
  Eigen::Vector3d hip = Eigen::Vector3d::Zero();   ///< hip joint centre in the root frame [m]
  double thigh = 0.0;                              ///< hip to knee [m]
  double shank = 0.0;                              ///< knee to ankle [m]
  Eigen::Vector3d sole = Eigen::Vector3d::Zero();  ///< sole point from the ankle centre, foot axes [m]
  double foot_length = 0.0, foot_width = 0.0;      ///< the foot's collision box [m]
  double foot_centre_x = 0.0;                      ///< the box centre from the sole point along the foot [m]
};

/// Both legs (sideIndex order) of a model whose semantics name the leg joints and the soles.
struct BipedGeometry {
  std::array<LegGeometry, 2> legs;
  double total_mass = 0.0;  ///< [kg]

  /// Reads the model; InputError (field "biped") when a leg joint, a sole or the foot's box is
  /// missing, or the hip pitch and roll (or the ankle pitch and roll) axes do not meet.
  static BipedGeometry fromModel(const robots::RobotModel& model);
  const LegGeometry& leg(robots::Side side) const { return legs[robots::sideIndex(side)]; }
  double legLength() const { return legs[0].thigh + legs[0].shank; }
};

/// Angles that put the ankle centre at `ankle` (from the hip centre, pelvis axes [m]) with the sole
/// parallel to the pelvis. Out-of-reach targets are brought to the nearest reachable distance.
LegAngles solveLeg(const LegGeometry& leg, const Eigen::Vector3d& ankle);

/// Writes `a` into q at the leg's coordinates.
void writeLeg(const LegJoints& joints, const LegAngles& a, Eigen::VectorXd& q);

}  // namespace mloco::locomotion::biped
