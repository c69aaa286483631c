#pragma once
// A RobotModel instantiated in a World: one ODE body per model body, hinge/slider joints, collision
// geoms, a gripper on each `*_gripper` link. The robot moves only by the torques given to
// applyTorques (clamped at the URDF effort limits); joint damping and mechanical end stops act as the
// hardware would. Joint angles are unwrapped every step, so revolute joints may exceed +-pi.
#include <ode/ode.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "robots/robot_model.hpp"
#include "world/world.hpp"

namespace mloco::robots {

/// The robot's own state that a world snapshot does not hold (joint angle unwrapping).
struct RobotSnapshot {
  Eigen::VectorXd q;
};

class OdeRobot {
 public:
  /// Builds the robot with its root link at X_WRoot and joint positions q0 (size model.dof()), at
  /// rest. With `fixed_base` the root body is welded to the world. Checks every mass before it
  /// reaches ODE (ODE aborts on non-positive masses).
  OdeRobot(const RobotModel& model, world::World& world, const Eigen::Isometry3d& X_WRoot,
           const Eigen::VectorXd& q0, bool fixed_base = false);
  ~OdeRobot();
  OdeRobot(const OdeRobot&) = delete;
  OdeRobot& operator=(const OdeRobot&) = delete;

  const RobotModel& model() const { return model_; }
  int dof() const { return model_.dof(); }

  /// Joint positions [rad]/[m] and rates [rad/s]/[m/s], indexed like model().movableJoints().
  const Eigen::VectorXd& positions() const { return q_; }
  Eigen::VectorXd velocities() const;

  /// Applies motor torques for the coming step, each clamped to +-effort. Returns the clamped
  /// torques. Joint damping and end stops are added on top (they are not motors).
  Eigen::VectorXd applyTorques(const Eigen::VectorXd& tau);

  /// Reads the joints after a world step (call once per step).
  void sense();

  int worldBody(int body) const { return world_bodies_.at(body); }
  /// Pose of a model link in W.
  Eigen::Isometry3d linkPose(int link) const;
  std::vector<Eigen::Isometry3d> linkPoses() const;
  Eigen::Vector3d centreOfMass() const;  ///< [m] in W
  Eigen::Vector3d centreOfMassVelocity() const;  ///< [m/s] in W

  /// World gripper index of the gripper on link `<side>_gripper` ("l" or "r"), or -1.
  int gripper(const std::string& side) const;
  /// Wrist force/torque sensor: force the environment exerts on the hand through the grasp and
  /// contacts, in W [N].
  Eigen::Vector3d wristForce(const std::string& side) const;
  /// Ankle sensor: contact force on the foot, in W [N].
  Eigen::Vector3d ankleForce(const std::string& side) const;

  RobotSnapshot snapshot() const { return {q_}; }
  void restore(const RobotSnapshot& snapshot);

 private:
  double rawPosition(int q_index) const;
  std::vector<int> linksUnder(const std::string& prefix) const;

  const RobotModel& model_;
  world::World& world_;
  std::vector<int> world_bodies_;
  std::vector<dJointID> joints_;  ///< per q index
  std::vector<bool> explicit_stops_;  ///< end stops that ODE cannot represent, as springs
  std::vector<double> stop_stiffness_, stop_damping_;
  dJointID weld_ = nullptr;
  Eigen::VectorXd q_;
  std::vector<double> raw_prev_;
  int left_gripper_ = -1;
  int right_gripper_ = -1;
  std::vector<int> left_hand_links_, right_hand_links_, left_foot_links_, right_foot_links_;
};

}  // namespace mloco::robots
