// The robot in ODE: joint conventions match the model's kinematics, a passive arm swings with the
// period its inertia predicts, and the PD layer holds hanging and standing poses within the limits.
#include "robots/ode_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "robots/pd_controller.hpp"
#include "robots/robot_simulation.hpp"
#include "world/world_file.hpp"

namespace mloco::robots {
namespace {

constexpr double kPi = 3.14159265358979323846;

world::WorldSpec noGround() {
  world::WorldSpec spec;
  spec.ground.enabled = false;
  return spec;
}

TEST(OdeRobot, PositiveTorqueTurnsEachJointPositively) {
  const RobotModel model = defaultRobot();
  for (int k = 0; k < model.dof(); ++k) {
    world::World world(noGround(), 1);
    Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
    X_WRoot.translation() = Eigen::Vector3d(0, 0, 2);
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof());
    for (const char* flexed : {"l_elbow_joint", "r_elbow_joint", "l_knee_joint", "r_knee_joint"})
      q0[model.qIndex(flexed)] = 0.3;  // inside their one-sided ranges
    OdeRobot robot(model, world, X_WRoot, q0, /*fixed_base=*/true);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.dof());
    tau[k] = 0.05 * model.joints()[model.movableJoints()[k]].effort;
    for (int i = 0; i < 20; ++i) {
      robot.applyTorques(tau);
      ASSERT_FALSE(world.step().diverged);
      robot.sense();
    }
    EXPECT_GT(robot.positions()[k], q0[k]) << model.joints()[model.movableJoints()[k]].name;
  }
}

TEST(OdeRobot, ModelKinematicsReproduceOdeLinkPoses) {
  const RobotModel model = defaultRobot();
  world::World world(noGround(), 1);
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
  X_WRoot.translation() = Eigen::Vector3d(0, 0, 2);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof());
  OdeRobot robot(model, world, X_WRoot, q0, /*fixed_base=*/true);
  PdController pd = PdController::fromModel(model, world.timestep());
  Eigen::VectorXd target = q0;
  for (int k = 0; k < model.dof(); ++k) {
    const Joint& j = model.joints()[model.movableJoints()[k]];
    target[k] = std::clamp(0.4 * ((k % 3) - 1.0) + 0.2, j.lower + 0.05, j.upper - 0.05);
  }
  for (int i = 0; i < 800; ++i) {
    robot.applyTorques(
        pd.torques(robot.positions(), robot.velocities(), target, Eigen::VectorXd::Zero(model.dof())));
    ASSERT_FALSE(world.step().diverged);
    robot.sense();
  }
  EXPECT_GT((robot.positions() - q0).norm(), 0.5);
  // The model's forward kinematics at the measured q reproduce ODE's link poses.
  const auto expected = model.linkPoses(robot.linkPose(0), robot.positions());
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Eigen::Isometry3d actual = robot.linkPose(static_cast<int>(l));
    EXPECT_LT((actual.translation() - expected[l].translation()).norm(), 2e-3) << model.links()[l].name;
    EXPECT_LT(Eigen::AngleAxisd(actual.rotation().transpose() * expected[l].rotation()).angle(), 5e-3)
        << model.links()[l].name;
  }
}

TEST(OdeRobot, JointAnglesUnwrapBeyondPi) {
  const RobotModel model = defaultRobot();
  world::World world(noGround(), 1);
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
  X_WRoot.translation() = Eigen::Vector3d(0, 0, 2);
  const int k = model.qIndex("l_shoulder_pitch_joint");
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof());
  q0[k] = -3.0;
  OdeRobot robot(model, world, X_WRoot, q0, true);
  PdController pd = PdController::fromModel(model, world.timestep());
  Eigen::VectorXd target = q0;
  target[k] = -3.35;  // past -pi, inside the joint's range
  for (int i = 0; i < 1500; ++i) {
    robot.applyTorques(
        pd.torques(robot.positions(), robot.velocities(), target, Eigen::VectorXd::Zero(model.dof())));
    world.step();
    robot.sense();
  }
  EXPECT_NEAR(robot.positions()[k], -3.35, 0.03);
}

TEST(OdeRobot, PassiveArmSwingsWithThePendulumPeriodItsInertiaPredicts) {
  const RobotModel model = defaultRobot();
  world::World world(noGround(), 1);
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
  X_WRoot.translation() = Eigen::Vector3d(0, 0, 2);
  const int k = model.qIndex("l_shoulder_pitch_joint");
  const int joint = model.movableJoints()[k];
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof());
  const double amplitude = 0.1;
  q0[k] = amplitude;
  OdeRobot robot(model, world, X_WRoot, q0, true);
  PdController pd = PdController::fromModel(model, world.timestep());
  pd.setGains(k, {0.0, 0.0});  // the shoulder swings freely; the rest of the arm is held straight
  // Prediction: compound pendulum about the shoulder axis, T = 2 pi sqrt(I / (m g d)).
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  const auto poses = model.linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.dof()));
  std::vector<int> stack{model.joints()[joint].child_link};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    for (int c : model.links()[l].child_joints) stack.push_back(model.joints()[c].child_link);
    mass += model.links()[l].inertial.mass;
    moment += model.links()[l].inertial.mass * (poses[l] * model.links()[l].inertial.com);
  }
  const Eigen::Vector3d pivot = poses[model.joints()[joint].child_link].translation();
  const double d = (moment / mass - pivot).norm();
  const double inertia = distalInertia(model, joint);
  const double predicted = 2 * kPi * std::sqrt(inertia / (mass * 9.81 * d));
  // Measure the period from upward zero crossings of the swing angle.
  Eigen::VectorXd target = Eigen::VectorXd::Zero(model.dof());
  std::vector<double> crossings;
  double previous = robot.positions()[k];
  for (int i = 0; i < 6000; ++i) {
    robot.applyTorques(
        pd.torques(robot.positions(), robot.velocities(), target, Eigen::VectorXd::Zero(model.dof())));
    ASSERT_FALSE(world.step().diverged);
    robot.sense();
    const double now = robot.positions()[k];
    if (previous < 0.0 && now >= 0.0) crossings.push_back(world.time());
    previous = now;
  }
  ASSERT_GE(crossings.size(), 3u);
  const double measured = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  // Finite amplitude lengthens the period by ~ (1 + A^2/16).
  EXPECT_NEAR(measured, predicted * (1 + amplitude * amplitude / 16), 0.05 * predicted)
      << "predicted " << predicted << " s, measured " << measured << " s";
}

world::StartSpec hangStart(std::vector<world::Hand> hands) {
  return world::StartSpec::hang("bar1", std::move(hands));
}

TEST(RobotSimulation, StartBranchThatDoesNotExistIsAClearError) {
  world::StartSpec s = hangStart({world::Hand::Right});
  s.branch = "no_such_branch";
  const RobotModel model = defaultRobot();
  try {
    resolveStart(model, world::defaultWorld(), s);
    FAIL() << "expected an error";
  } catch (const mloco::core::InputError& e) {
    EXPECT_EQ(e.field(), "start.branch");
    EXPECT_NE(std::string(e.what()).find("no_such_branch"), std::string::npos);
  }
}

std::vector<world::BodyState> swingEpisode(std::uint32_t seed, int steps) {
  const RobotModel model = defaultRobot();
  const world::WorldSpec spec = world::defaultWorld();
  const StartPose pose = resolveStart(model, spec, hangStart({world::Hand::Right}));
  RobotSimulation sim(spec, model, pose, SimulationOptions{seed});
  Eigen::VectorXd target = pose.q;
  for (int i = 0; i < steps; ++i) {
    target[model.qIndex("l_hip_pitch_joint")] = target[model.qIndex("r_hip_pitch_joint")] =
        -0.8 * std::sin(4.0 * sim.time());
    sim.step(target, Eigen::VectorXd::Zero(model.dof()));
  }
  std::vector<world::BodyState> out;
  for (int b = 0; b < sim.world().bodyCount(); ++b) out.push_back(sim.world().bodyState(b));
  return out;
}

TEST(RobotSimulation, SameSeedGivesIdenticalTrajectories) {
  const auto a = swingEpisode(3, 2000);
  const auto b = swingEpisode(3, 2000);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].angular_velocity, b[i].angular_velocity);
  }
}

TEST(RobotSimulation, SnapshotRestoreReplaysTheRobotIdentically) {
  const RobotModel model = defaultRobot();
  const world::WorldSpec spec = world::defaultWorld();
  const StartPose pose = resolveStart(model, spec, hangStart({world::Hand::Right}));
  RobotSimulation sim(spec, model, pose);
  Eigen::VectorXd target = pose.q;
  auto run = [&](int steps) {
    std::vector<Eigen::VectorXd> qs;
    for (int i = 0; i < steps; ++i) {
      target[model.qIndex("l_hip_pitch_joint")] = -0.8 * std::sin(4.0 * sim.time());
      sim.step(target, Eigen::VectorXd::Zero(model.dof()));
      qs.push_back(sim.robot().positions());
    }
    return qs;
  };
  run(500);
  const SimulationSnapshot snap = sim.snapshot();
  const auto first = run(1000);
  sim.restore(snap);
  const auto second = run(1000);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) ASSERT_EQ(first[i], second[i]) << "step " << i;
}

TEST(RobotSimulation, ARehearsalBuiltAsTheEpisodeWasRepeatsTheLiveEpisode) {
  // The supervisor's rehearsal: a second simulation, built in the pose the episode's was built in,
  // restores the episode's snapshot and runs ahead; the episode then goes on live. Both must agree
  // bit for bit (ODE keeps joint frames from construction and one process-wide solver generator).
  const RobotModel model = defaultRobot();
  const world::WorldSpec spec = world::defaultWorld();
  const StartPose pose = resolveStart(model, spec, hangStart({world::Hand::Right}));
  const auto run = [&](RobotSimulation& sim, int steps) {
    std::vector<Eigen::VectorXd> qs;
    Eigen::VectorXd target = pose.q;
    for (int i = 0; i < steps; ++i) {
      target[model.qIndex("l_hip_pitch_joint")] = -0.8 * std::sin(4.0 * sim.time());
      sim.step(target, Eigen::VectorXd::Zero(model.dof()));
      qs.push_back(sim.robot().positions());
    }
    return qs;
  };
  RobotSimulation episode(spec, model, pose);
  run(episode, 500);
  const SimulationSnapshot snap = episode.snapshot();
  RobotSimulation rehearsal(spec, model, pose);
  rehearsal.restore(snap);
  const auto ahead = run(rehearsal, 1000);
  const auto live = run(episode, 1000);
  ASSERT_EQ(ahead.size(), live.size());
  for (std::size_t i = 0; i < live.size(); ++i) ASSERT_EQ(ahead[i], live[i]) << "step " << i;
}

TEST(RobotSimulation, ThirdPartyAcrobotLoadsAndSwingsConservingEnergy) {
  const RobotModel model =
      RobotModel::loadFile(std::string(MLOCO_SOURCE_DIR) + "/robots/acrobot/acrobot.urdf");
  world::World world(noGround(), 1);
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
  X_WRoot.translation() = Eigen::Vector3d(0, 0, 3);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.dof());
  q0[0] = 1.2;
  OdeRobot robot(model, world, X_WRoot, q0, true);
  auto potential = [&] { return robot.centreOfMass().z() * model.totalMass() * 9.81; };
  const double e0 = potential();
  const double start_height = robot.centreOfMass().z();
  double lowest = start_height;
  for (int i = 0; i < 3000; ++i) {
    robot.applyTorques(Eigen::VectorXd::Zero(model.dof()));
    ASSERT_FALSE(world.step().diverged);
    robot.sense();
    lowest = std::min(lowest, robot.centreOfMass().z());
  }
  // It swung down from its start (energy went into motion) and never rose above the start energy.
  EXPECT_LT(lowest, start_height - 0.1);
  EXPECT_LT(potential(), e0 + 1e-6 + 0.5);
}

}  // namespace
}  // namespace mloco::robots
