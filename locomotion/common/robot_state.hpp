#pragma once
// What a mode controller knows of the robot at a control tick, computed once per tick by the
// control loop from the simulation's sensors: joint encoders, the base and COM (a perfect
// estimator: the simulator's own bodies), per-end-effector contact force, centre of pressure and
// contact flag from the world's contact points, hook grasp state and wrist force, and the tracker.
// Controllers read only this; they never see the world or the simulation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "robots/robot_semantics.hpp"
#include "world/motion_capture.hpp"

namespace mloco::robots {
class RobotSimulation;
}

namespace mloco::locomotion {

/// The environment's contact on one end effector in the last step.
struct ContactState {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< sum over its contact links [N] in W
  /// Centre of pressure [m] in W: the contact points weighed by their normal force (the end
  /// effector's origin when there is no contact).
  Eigen::Vector3d cop = Eigen::Vector3d::Zero();
  double normal_force = 0.0;  ///< sum of the points' normal components [N]
  int points = 0;             ///< contact points
  bool in_contact = false;    ///< normal force above the contact threshold
};

struct EndEffectorState {
  const robots::EndEffector* effector = nullptr;           ///< from the model's semantics
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  ///< pose of its link in W
  ContactState contact;
};

/// A hook (gripper) of one side.
struct HookState {
  bool present = false;
  int held_branch = -1;                                    ///< world branch index, -1 when open
  bool armed = false;                                      ///< the grasp reflex waits for a branch
  Eigen::Vector3d grip_point_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d grasp_force = Eigen::Vector3d::Zero();   ///< branch on hand, last step [N] in W
  bool holding() const { return held_branch >= 0; }
};

struct RobotState {
  double t = 0.0;                                             ///< simulated time [s]
  std::uint64_t step = 0;                                     ///< world steps so far
  Eigen::VectorXd q, qd;                                      ///< joints [rad], [rad/s] in q order
  Eigen::Isometry3d X_WBase = Eigen::Isometry3d::Identity();  ///< root link
  Eigen::Vector3d v_WBase = Eigen::Vector3d::Zero();          ///< its COM's velocity [m/s]
  Eigen::Vector3d w_WBase = Eigen::Vector3d::Zero();          ///< [rad/s]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();              ///< whole robot [m] in W
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();
  std::vector<EndEffectorState> end_effectors;  ///< in the semantics' order
  std::array<HookState, 2> hooks;               ///< per side (robots::sideIndex)
  /// The simulated tracker: its markers and every frame so far (the latest is the newest).
  const world::MotionCapture* tracker = nullptr;

  const HookState& hook(robots::Side side) const { return hooks[robots::sideIndex(side)]; }
  /// The state of the end effector of this kind on this side, or nullptr.
  const EndEffectorState* endEffector(robots::EndEffectorKind kind, robots::Side side) const;
};

/// Fills a RobotState from a simulation, reusing its storage (no allocation after the first call).
class StateEstimator {
 public:
  /// `contact_threshold` [N]: the normal force above which an end effector is in contact.
  explicit StateEstimator(double contact_threshold = 1.0) : threshold_(contact_threshold) {}
  void estimate(const robots::RobotSimulation& sim, RobotState& state);

 private:
  void contacts(const robots::RobotSimulation& sim, RobotState& state);

  double threshold_;
  std::vector<std::vector<int>> effectors_of_link_;  ///< per link: indices into end_effectors
};

}  // namespace mloco::locomotion
