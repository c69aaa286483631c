// Motors as motors (the torque-speed line, the motors' reflected inertia) and links that collide
// with each other: what the physics layer promises every controller.
#include <gtest/gtest.h>

#include <cmath>

#include "robots/ode_robot.hpp"
#include "robots/pd_controller.hpp"
#include "robots/robot_semantics.hpp"
#include "world/world.hpp"

namespace mloco::robots {
namespace {

world::WorldSpec noGround() {
  world::WorldSpec spec;
  spec.ground.enabled = false;
  return spec;
}

Eigen::Isometry3d raised() {
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
  X_WRoot.translation() = Eigen::Vector3d(0, 0, 2);
  return X_WRoot;
}

TEST(MotorTorque, FollowsTheTorqueSpeedLine) {
  // effort 10, limit 5 rad/s: the line is 10 (u - qd / 5).
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, 4, 0).torque, 4);     // inside: as wished
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, 30, 0).torque, 10);   // the current limit
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, 30, 2.5).torque, 5);  // half speed, half torque
  EXPECT_EQ(motorTorque(10, 5, 30, 2.5).saturated, 1);
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, 30, 5).torque, 0);       // none at the limit
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, 30, 6).torque, -2);      // beyond it the motor brakes
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, -30, 2.5).torque, -10);  // braking: the full effort
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, -30, -6).torque, 2);
  EXPECT_DOUBLE_EQ(motorTorque(10, 5, std::nan(""), 1).torque, 0);
  EXPECT_DOUBLE_EQ(motorTorque(10, 0, 30, 100).torque, 10);  // no velocity limit: effort only
}

// Every actuated joint of the fixed-base robot, asked for far more than it can do, stays at its
// velocity limit (within 10 %) and still turns the right way.
TEST(MotorTorque, NoJointOutrunsItsVelocityLimit) {
  const RobotModel model = defaultRobot();
  for (int k = 0; k < model.dof(); ++k) {
    const Joint& j = model.joints()[model.movableJoints()[k]];
    if (!j.actuated) continue;
    world::World world(noGround(), 1);
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof());
    q0[k] = std::isfinite(j.lower) ? j.lower + 0.05 : 0.0;
    OdeRobot robot(model, world, raised(), q0, /*fixed_base=*/true, /*self_collision=*/false);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.dof());
    tau[k] = 1e3 * j.effort;  // clamped by the motor model
    double fastest = 0.0;
    const int steps = static_cast<int>(0.3 / world.timestep());
    for (int i = 0; i < steps && robot.positions()[k] < j.upper - 0.2; ++i) {
      robot.applyTorques(tau);
      ASSERT_FALSE(world.step().diverged) << j.name;
      robot.sense();
      fastest = std::max(fastest, robot.velocities()[k]);
    }
    EXPECT_LE(fastest, 1.1 * j.velocity) << j.name;
    EXPECT_GT(fastest, 0.3 * j.velocity) << j.name;
  }
}

TEST(MotorInertia, ReadFromTheSemanticsAndSeenByThePdGains) {
  const RobotModel model = defaultRobot();
  const int yaw = model.qIndex("l_shoulder_yaw_joint");
  EXPECT_GT(model.semantics().reflectedInertia(yaw), 0.0);
  // The straight arm about its own axis is light; the motor makes the joint's inertia at least its
  // own, so the gains reach the full effort at the design error.
  const PdController pd = PdController::fromModel(model, 0.001);
  const Joint& j = model.joints()[model.movableJoints()[yaw]];
  EXPECT_NEAR(pd.gains()[yaw].kp, j.effort / 0.12, 1e-9);
}

// The right arm, hanging, swung inwards (shoulder roll) stops at the trunk's side: the contact
// never gets deeper than 5 mm. Without self-collision the same command takes it through.
double inwardSwing(bool self_collision, double* depth) {
  const RobotModel model = defaultRobot();
  world::World world(noGround(), 1);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof());
  OdeRobot robot(model, world, raised(), q0, /*fixed_base=*/true, self_collision);
  const PdController pd = PdController::fromModel(model, world.timestep());
  Eigen::VectorXd target = q0;
  const int roll = model.qIndex("r_shoulder_roll_joint");
  target[roll] = 0.6;  // inwards, towards the trunk
  *depth = 0.0;
  for (int i = 0; i < 1500; ++i) {
    robot.applyTorques(
        pd.torques(robot.positions(), robot.velocities(), target, Eigen::VectorXd::Zero(model.dof())));
    EXPECT_FALSE(world.step().diverged);
    robot.sense();
    *depth = std::max(*depth, world.lastSelfContact().depth);
  }
  return robot.positions()[roll];
}

TEST(SelfCollision, AnArmStopsAtTheTrunk) {
  double depth_on = 0.0, depth_off = 0.0;
  const double roll_on = inwardSwing(true, &depth_on);
  const double roll_off = inwardSwing(false, &depth_off);
  EXPECT_GT(depth_on, 0.0);  // the arm did reach the trunk
  EXPECT_LT(depth_on, 0.005);
  EXPECT_EQ(depth_off, 0.0);
  EXPECT_GT(roll_off - roll_on, 0.1) << "the trunk should have stopped the arm";
}

TEST(SelfCollision, OnlyPairsThatTouchInTheModelsPosturesAreExcluded) {
  // Adjacent links never collide (a joint connects them); the others collide unless they touch in
  // the zero posture or a named posture. Hanging by one arm, nothing touches.
  const RobotModel model = defaultRobot();
  world::World world(noGround(), 1);
  const Eigen::VectorXd q = model.semantics().apply("hang_right", Eigen::VectorXd::Zero(model.dof()));
  OdeRobot robot(model, world, raised(), q, /*fixed_base=*/true);
  EXPECT_TRUE(world.touchingBodyPairs().size() <= 4u);
  robot.applyTorques(Eigen::VectorXd::Zero(model.dof()));
  world.step();
  EXPECT_EQ(world.lastSelfContact().depth, 0.0);
}

}  // namespace
}  // namespace mloco::robots
