#pragma once
// The quadruped's geometry, taken from the model: per limb the joints by role and the segment
// lengths (shoulder-elbow-knuckle pad, hip-knee-ankle-sole) at q = 0, analytic inverse kinematics
// of each limb in the trunk frame, and the knuckle stance computed from them: arms (almost)
// straight and vertical onto the knuckle pads, legs flexed to `leg_extension`, the trunk pitched
// forward so that both reach the same ground, the soles as wide as puts the COM on the support
// diagonals (left fore - right hind and right fore - left hind), so a trot balances on them.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "locomotion/quadruped/quadruped_params.hpp"
#include "robots/robot_model.hpp"
#include "robots/robot_semantics.hpp"

namespace mloco::locomotion::quadruped {

/// The four limbs, in this order everywhere: left fore, right fore, left hind, right hind.
enum Limb { LeftFore = 0, RightFore = 1, LeftHind = 2, RightHind = 3 };
constexpr int kLimbs = 4;
inline bool isFore(int limb) {
  return limb < 2;
}
inline robots::Side limbSide(int limb) {
  return limb % 2 == 0 ? robots::Side::Left : robots::Side::Right;
}

/// One limb's joints (q indices) and geometry in the trunk (root link) frame.
struct LimbGeometry {
  // Arms: yaw, pitch, roll, elbow, gripper. Legs: roll, pitch, knee, ankle pitch, ankle roll.
  std::array<int, 5> q{-1, -1, -1, -1, -1};
  Eigen::Vector3d root = Eigen::Vector3d::Zero();         ///< shoulder or hip joint centre [m]
  double upper = 0.0;                                     ///< shoulder-elbow or hip-knee [m]
  double lower = 0.0;                                     ///< elbow-knuckle pad or knee-ankle [m]
  Eigen::Vector3d foot_offset = Eigen::Vector3d::Zero();  ///< legs: ankle to sole point, foot frame
  double gripper_closed = 0.0;                            ///< arms: the closed finger (folded under the hand)
  /// Legs: the sole's half length and half width [m] about the sole point (the bottom face of the
  /// contact links' boxes at q = 0, where the sole is flat); arms: zero (the pad is a point).
  Eigen::Vector2d footprint = Eigen::Vector2d::Zero();
};

/// The knuckle stance: joint positions and where the trunk and the contacts are.
struct Stance {
  Eigen::VectorXd q;
  double pitch = 0.0;        ///< trunk pitch forward [rad]
  double base_height = 0.0;  ///< root link origin above the ground [m]
  /// Per limb: the knuckle pad or sole point [m] in the level frame (origin below... at the root
  /// link origin, x forward along the heading, z up).
  std::array<Eigen::Vector3d, kLimbs> contact;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< in the same frame
};

class QuadrupedKinematics {
 public:
  /// Reads the limbs from the model's semantics; InputError naming the field when a joint or
  /// end effector is missing or a limb does not hang straight down at q = 0.
  explicit QuadrupedKinematics(const robots::RobotModel& model);

  const LimbGeometry& limb(int l) const { return limbs_[l]; }
  const robots::RobotModel& model() const { return model_; }

  /// Writes into q the joints of limb `l` that put its contact point at `target` [m] in the trunk
  /// frame (legs: the sole flat for a trunk pitched by `pitch`; a sole pitched toe-up by a on a
  /// grade: `pitch` + a). Out-of-reach targets are clamped to the reach.
  void solve(int l, const Eigen::Vector3d& target, double pitch, Eigen::VectorXd& q) const;
  /// The knuckle stance for `params`.
  Stance stance(const StanceParams& params) const;

 private:
  void solveArm(const LimbGeometry& g, const Eigen::Vector3d& d, Eigen::VectorXd& q) const;
  void solveLeg(const LimbGeometry& g, const Eigen::Vector3d& d, double pitch, Eigen::VectorXd& q) const;

  const robots::RobotModel& model_;
  std::array<LimbGeometry, kLimbs> limbs_;
};

}  // namespace mloco::locomotion::quadruped
