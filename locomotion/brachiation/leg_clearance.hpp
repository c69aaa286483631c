#pragma once
// Keeping the hanging body clear of the ground below a low branch. Hanging straight from gorilla2's
// hooks the soles are about 1.5 m below the grip; a branch the robot can hook standing is lower
// than that (docs/world-format.md "Getting onto and off the branches"), so there the swing has to
// keep the knees bent. From the model's forward kinematics and the world's surfaces: whether a
// posture swings clear, and the least knee flexion that does.
#include <Eigen/Core>

#include "robots/robot_model.hpp"
#include "world/world_spec.hpp"

namespace mloco::locomotion::brachiation {

/// Where the body hangs: the grip point in W [m], the body's heading (its x axis about z) [rad],
/// the branch axis the swing turns about (unit, in W), how far it swings either side of hanging
/// still [rad], and the margin [m] every collision-shape corner keeps above the world's support
/// (world::supportHeight).
struct SwingClearance {
  Eigen::Vector3d grip_W = Eigen::Vector3d::Zero();
  double heading = 0.0;
  Eigen::Vector3d branch_axis = Eigen::Vector3d::UnitY();
  double swing = 0.8;
  double margin = 0.05;
};

/// True when posture `q`, hanging from the origin of `grip_link` with its COM below the grip at
/// its heading and swung about the branch by `theta` [rad], keeps every collision-shape corner
/// `margin` above the support below it.
bool clearAt(const world::WorldSpec& world, const robots::RobotModel& model, int grip_link,
             const Eigen::VectorXd& q, const SwingClearance& where, double theta);

/// The least flexion [rad] of both knees (q indices `knees`) with which a swing of up to +-swing,
/// the hips (q indices `hips`) pumping by `hip_amplitude` about `hip_center` a quarter period from
/// it, stays clear, the rest of `q` as given; 0 when straight knees do; NaN when the knees' upper
/// limit does not.
double kneeFloor(const world::WorldSpec& world, const robots::RobotModel& model, int grip_link,
                 Eigen::VectorXd q, const int knees[2], const int hips[2], double hip_center,
                 double hip_amplitude, const SwingClearance& where);

}  // namespace mloco::locomotion::brachiation
