#pragma once
// A RobotModel instantiated in a World: one ODE body per model body, hinge/slider joints, collision
// geoms, a gripper at each hook end effector of the model's semantics. The robot moves only by the torques
// given to applyTorques (within the URDF effort limits, on a torque-speed line that falls to zero at
// the URDF velocity limit); joint damping and mechanical end stops act as
// the hardware would. Joint angles are unwrapped every step, so revolute joints may exceed +-pi.
#include <ode/ode.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "robots/robot_model.hpp"
#include "robots/robot_semantics.hpp"
#include "world/world.hpp"

namespace mloco::robots {

/// The robot's own state that a world snapshot does not hold (joint angle unwrapping).
struct RobotSnapshot {
  Eigen::VectorXd q;
};

/// What a motor gives for a wanted torque `tau` at rate `qd`: at most `effort` (the current limit),
/// and on the torque-speed line effort * (u - qd / velocity_limit), u in [-1, 1] (the drive's supply
/// voltage): the torque falls to zero at the velocity limit and brakes beyond it. `saturated` is +1
/// or -1 when the line, not the wish, decides (the torque is then the line's at `qd`).
struct MotorTorque {
  double torque = 0.0;
  int saturated = 0;
};
MotorTorque motorTorque(double effort, double velocity_limit, double tau, double qd);

class OdeRobot {
 public:
  /// Builds the robot with its root link at X_WRoot and joint positions q0 (size model.dof()), at
  /// rest. With `fixed_base` the root body is welded to the world. With `self_collision` its
  /// links collide with each other (World::enableSelfCollision), except the pairs that touch in
  /// the zero posture or a named posture of the semantics. Checks every mass before it
  /// reaches ODE (ODE aborts on non-positive masses).
  OdeRobot(const RobotModel& model, world::World& world, const Eigen::Isometry3d& X_WRoot,
           const Eigen::VectorXd& q0, bool fixed_base = false, bool self_collision = true);
  ~OdeRobot();
  OdeRobot(const OdeRobot&) = delete;
  OdeRobot& operator=(const OdeRobot&) = delete;

  const RobotModel& model() const { return model_; }
  int dof() const { return model_.dof(); }

  /// Joint positions [rad]/[m] and rates [rad/s]/[m/s], indexed like model().movableJoints().
  const Eigen::VectorXd& positions() const { return q_; }
  Eigen::VectorXd velocities() const;
  /// The same into `qd` (sized dof(); no allocation).
  void velocities(Eigen::VectorXd& qd) const;

  /// Applies motor torques for the coming step through the motor model (motorTorque: the effort
  /// limit and the torque-speed line; on the line the drag is integrated implicitly by ODE's joint
  /// motor). Returns the torques the motors give at the current rates. Joint damping and end
  /// stops are added on top (they are not motors).
  Eigen::VectorXd applyTorques(const Eigen::VectorXd& tau);

  /// Reads the joints after a world step (call once per step).
  void sense();

  int worldBody(int body) const { return world_bodies_.at(body); }
  /// Pose of a model link in W.
  Eigen::Isometry3d linkPose(int link) const;
  std::vector<Eigen::Isometry3d> linkPoses() const;
  Eigen::Vector3d centreOfMass() const;          ///< [m] in W
  Eigen::Vector3d centreOfMassVelocity() const;  ///< [m/s] in W

  /// World gripper index of the hook on `side`, or -1 when that side has none.
  int gripper(Side side) const { return grippers_[sideIndex(side)]; }
  /// Sum of the environment's contact forces on an end effector's contact links in the last step,
  /// in W [N] (a hook's grasp force is apart: World::graspForce).
  Eigen::Vector3d contactForce(const EndEffector& effector) const;

  RobotSnapshot snapshot() const { return {q_}; }
  void restore(const RobotSnapshot& snapshot);

 private:
  double rawPosition(int q_index) const;
  void setMotor(int q_index, double velocity, double max_torque);
  /// Puts every body where joint positions `q` place it (construction only: before the joints).
  void placeBodies(const Eigen::Isometry3d& X_WRoot, const Eigen::VectorXd& q);
  std::vector<std::pair<int, int>> pairsTouchingInNamedPostures(const Eigen::Isometry3d& X_WRoot);
  void addGrippers();

  const RobotModel& model_;
  world::World& world_;
  std::vector<int> world_bodies_;
  std::vector<dJointID> joints_;      ///< per q index
  std::vector<bool> explicit_stops_;  ///< end stops that ODE cannot represent, as springs
  std::vector<double> stop_stiffness_, stop_damping_;
  std::vector<double> rigid_inertia_;  ///< per q index: what the joint turns rigidly, motor included
  dJointID weld_ = nullptr;
  Eigen::VectorXd q_;
  std::vector<double> raw_prev_;
  std::array<int, 2> grippers_{-1, -1};  ///< per side
};

}  // namespace mloco::robots
