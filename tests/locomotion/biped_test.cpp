// The biped walking mode through the one control loop on flat ground: standing, walking forward
// over a fixed set of seeded variations (mass, friction, tracker noise), walking to a point aside,
// and the parameters' bad-input cases. Long measurements are the DISABLED_ tests (run them with
// --gtest_also_run_disabled_tests; docs/biped-walking.md lists the figures they print).
#include "locomotion/biped/biped_controller.hpp"

#include <gtest/gtest.h>
#include <ode/ode.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.hpp"
#include "locomotion/biped/dcm.hpp"
#include "locomotion/biped/leg_kinematics.hpp"
#include "locomotion/control_loop.hpp"
#include "locomotion/mode_registry.hpp"
#include "robots/robot_simulation.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::biped {
namespace {

/// One seeded variation of the robot and the ground.
struct Variation {
  std::uint32_t seed = 1;
  double mass_scale = 1.0;
  double friction = 1.0;
  double tracker_noise = 0.0;  ///< [m]
};

/// The variation of `seed`: mass x0.9-1.1, friction 0.6-1.2, tracker noise 0-5 mm (a fixed hash).
Variation variation(std::uint32_t seed) {
  auto unit = [&](std::uint32_t salt) {
    std::uint32_t h = seed * 2654435761u + salt * 40503u;
    h ^= h >> 15;
    h *= 2246822519u;
    h ^= h >> 13;
    return (h % 10000u) / 9999.0;
  };
  return {seed, 0.9 + 0.2 * unit(1), 0.6 + 0.6 * unit(2), 0.005 * unit(3)};
}

world::WorldSpec flatWorld(double friction) {
  world::WorldSpec w;
  w.name = "flat";
  w.source = "<biped test>";
  w.bounds = {{-30.0, -30.0}, {30.0, 30.0}};
  w.ground.friction = friction;
  w.start = world::StartSpec::stand({0.0, 0.0});
  return w;
}

struct WalkResult {
  LoopEnd end = LoopEnd::Limit;
  ModeResult mode;
  Eigen::Vector2d com_start{0.0, 0.0}, com_end{0.0, 0.0};
  double walking_time = 0.0;  ///< [s] from the first step to the end
  double max_effort_ratio = 0.0;
  double max_speed_ratio = 0.0;
  std::string max_speed_joint;
  WalkStats stats;
  double yaw_end = 0.0;  ///< [rad] of the pelvis at the end
  double turned = 0.0;   ///< [rad] the pelvis's yaw change, unwrapped
  double wall_seconds = 0.0;
  double sim_seconds = 0.0;
  double y_min = 1e9, y_max = -1e9;  ///< [m] the band in W that the robot's collision shapes swept
  double com_y_min = 1e9, com_y_max = -1e9, max_roll = 0.0;  ///< the COM's band [m], |trunk roll| [rad]
  int wall_touches = 0;   ///< steps with a contact whose normal is not upward (a wall)
  std::string wall_link;  ///< the first link that touched a wall
};

/// Extent [m] of `shape` across the world y axis from its centre, at link pose `X`.
double halfExtentY(const robots::Shape& shape, const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = (X * shape.pose).rotation();
  if (shape.kind == robots::Shape::Sphere) return shape.size.x();
  if (shape.kind == robots::Shape::Box)
    return 0.5 * (std::abs(R(1, 0)) * shape.size.x() + std::abs(R(1, 1)) * shape.size.y() +
                  std::abs(R(1, 2)) * shape.size.z());
  const double a = std::abs(R(1, 2));  // cylinder: the axis's y component
  return shape.size.x() * std::sqrt(std::max(0.0, 1.0 - a * a)) + 0.5 * shape.size.y() * a;
}

/// Widens the swept band of `r` by the robot's collision shapes now (true poses).
void sweep(const robots::RobotModel& model, const robots::RobotSimulation& sim, WalkResult& r) {
  const std::vector<Eigen::Isometry3d> X = sim.robot().linkPoses();
  const double com_y = sim.robot().centreOfMass().y();
  r.com_y_min = std::min(r.com_y_min, com_y);
  r.com_y_max = std::max(r.com_y_max, com_y);
  const Eigen::Matrix3d R = X[0].rotation();
  r.max_roll = std::max(r.max_roll,
                        std::abs(std::asin(std::clamp(R(2, 1) / std::hypot(R(2, 1), R(2, 2)), -1.0, 1.0))));
  for (std::size_t l = 0; l < model.links().size(); ++l)
    for (const robots::Shape& shape : model.links()[l].collisions) {
      const double y = (X[l] * shape.pose).translation().y(), h = halfExtentY(shape, X[l]);
      r.y_min = std::min(r.y_min, y - h);
      r.y_max = std::max(r.y_max, y + h);
    }
}

/// One line of the development trace (MLOCO_BIPED_TRACE): COM, trunk, soles, commands.
void printTrace(const ControlLoop& loop, const robots::RobotSimulation& sim) {
  const RobotState& st = loop.state();
  const Eigen::Matrix3d R = st.X_WBase.rotation();
  const auto& l = st.endEffector(robots::EndEffectorKind::Sole, robots::Side::Left)->contact;
  const auto& rr = st.endEffector(robots::EndEffectorKind::Sole, robots::Side::Right)->contact;
  std::printf(
      "t %.3f com %.3f %.3f %.3f v %.3f %.3f pitch %.3f roll %.3f L %d %.0f (%.3f %.3f) R %d %.0f (%.3f "
      "%.3f) tau %.2f\n",
      st.t, st.com.x(), st.com.y(), st.com.z(), st.com_velocity.x(), st.com_velocity.y(),
      std::atan2(-R(2, 0), R(2, 2)), std::atan2(R(2, 1), R(2, 2)), l.in_contact, l.normal_force, l.cop.x(),
      l.cop.y(), rr.in_contact, rr.normal_force, rr.cop.x(), rr.cop.y(),
      sim.lastTorques().cwiseAbs().maxCoeff());
  const Eigen::Matrix3d F =
      st.endEffector(robots::EndEffectorKind::Sole, robots::Side::Left)->X_WE.rotation();
  const Eigen::VectorXd e = loop.output().q_des - st.q;
  std::printf("   footL pitch %.3f roll %.3f  err", std::atan2(-F(2, 0), F(2, 2)),
              std::atan2(F(2, 1), F(2, 2)));
  for (int k = 0; k < e.size(); ++k) std::printf(" %.3f", e[k]);
  std::printf("\n   qd_des");
  for (int k = 0; k < e.size(); ++k) std::printf(" %.2f", loop.output().qd_des[k]);
  std::printf("\n   qd");
  for (int k = 0; k < e.size(); ++k) std::printf(" %.2f", st.qd[k]);
  std::printf("\n   ff");
  for (int k = 0; k < e.size(); ++k) std::printf(" %.2f", loop.output().tau_ff[k]);
  std::printf("\n");
}

/// A sideways shove of the trunk: `impulse` [N s] spread over `duration` [s] from `at` [s].
struct Push {
  double at = -1.0;
  double impulse = 0.0;
  double duration = 0.1;
};

/// The parameters of the measurements: the defaults, or MLOCO_BIPED_PARAMS (a biped: map) over them.
BipedParams devParams() {
  const char* text = std::getenv("MLOCO_BIPED_PARAMS");
  return text ? BipedParams::parse(text, "MLOCO_BIPED_PARAMS") : BipedParams::defaults();
}

/// Stands the robot on flat ground and runs the biped mode towards `goal` for `seconds`.
WalkResult walk(const Variation& v, const WalkGoal& goal, double seconds, BipedParams params = devParams(),
                const Push& push = {}, const world::WorldSpec* terrain = nullptr) {
  const robots::RobotModel model = robots::scaledDefaultRobot(v.mass_scale);  // the simulated robot
  const robots::RobotModel nominal = robots::defaultRobot();                  // what the controller knows
  world::WorldSpec world = terrain ? *terrain : flatWorld(v.friction);
  world.ground.friction = v.friction;
  const robots::StartPose pose = robots::resolveStart(model, world, *world.start);
  robots::SimulationOptions options;
  options.seed = v.seed;
  options.mocap_noise = v.tracker_noise;
  robots::RobotSimulation sim(world, model, pose, options);
  BipedController mode(goal, params);
  mode.configure({&nominal, &world, sim.timestep()});
  ControlLoop loop(sim);
  loop.switchTo(mode);
  WalkResult r;
  Eigen::VectorXd qd(model.dof());
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult& m) {
    const double t = sim.time();
    if (push.at >= 0.0 && t >= push.at && t < push.at + push.duration)  // the disturbance, not the controller
      dBodyAddForce(sim.world().body(sim.robot().worldBody(0)), 0.0, push.impulse / push.duration, 0.0);
    return m.status == ModeStatus::Succeeded ? TickAction::Stop : TickAction::Continue;
  };
  static const bool trace = std::getenv("MLOCO_BIPED_TRACE") != nullptr;
  double last_yaw = 0.0;
  hooks.after_step = [&](const world::StepResult&) {
    {
      const Eigen::Matrix3d R = loop.state().X_WBase.rotation();
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      r.turned += std::remainder(yaw - last_yaw, 2.0 * M_PI);
      last_yaw = yaw;
    }
    if (trace && sim.world().steps() % 20 == 0) printTrace(loop, sim);
    if (sim.world().steps() % 10 == 0) sweep(model, sim, r);
    for (const world::ContactPoint& c : sim.world().contacts())
      if (!c.branch && c.normal.z() < 0.5) {
        if (r.wall_touches == 0 && c.link >= 0) r.wall_link = model.links()[c.link].name;
        ++r.wall_touches;
        break;
      }
    sim.robot().velocities(qd);
    for (int k = 0; k < qd.size(); ++k) {
      const robots::Joint& j = model.joints()[model.movableJoints()[k]];
      const double ratio = std::abs(qd[k]) / j.velocity;
      if (trace && ratio > 1.0)
        std::printf("   speed %s %.2f at %.3f qd_des %.2f\n", j.name.c_str(), ratio, sim.time(),
                    loop.output().qd_des[k]);
      if (ratio > r.max_speed_ratio) {
        r.max_speed_ratio = ratio;
        r.max_speed_joint = j.name;
      }
    }
  };
  const auto wall0 = std::chrono::steady_clock::now();
  loop.control();
  {
    const Eigen::Matrix3d R = loop.state().X_WBase.rotation();
    last_yaw = std::atan2(R(1, 0), R(0, 0));
  }
  r.com_start = loop.state().com.head<2>();
  const LoopResult lr = loop.run(seconds, hooks);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.sim_seconds = sim.time();
  r.end = lr.end;
  r.mode = mode.result();
  if (r.mode.message.empty()) r.mode.message = lr.message;
  r.com_end = loop.state().com.head<2>();
  {
    const Eigen::Matrix3d R = loop.state().X_WBase.rotation();
    r.yaw_end = std::atan2(R(1, 0), R(0, 0));
  }
  r.stats = mode.stats();
  r.walking_time = r.stats.walking_since >= 0.0 ? sim.time() - r.stats.walking_since : 0.0;
  r.max_effort_ratio = sim.maxEffortRatio();
  return r;
}

WalkGoal ahead(double distance, double speed = 0.0) {
  WalkGoal g;
  g.heading = 0.0;
  g.distance = distance;
  g.speed = speed;
  return g;
}

/// A goal where the robot stands, with a final heading `turn` rad from its start.
WalkGoal turnOnTheSpot(double turn) {
  WalkGoal g;
  g.has_target = true;
  g.target = {0.0, 0.0};
  g.final_heading = turn;
  return g;
}

void print(const char* what, const Variation& v, const WalkResult& r) {
  std::printf(
      "%s seed %u mass x%.3f friction %.2f noise %.4f: end %s (%s) moved %.3f m (x %.3f y %.3f) walking %.2f "
      "s "
      "speed %.3f m/s steps %d max_dcm_err %.3f max_tilt %.3f effort %.2f speed_ratio %.2f (%s) rtf %.2f "
      "yaw_end %.3f\n",
      what, v.seed, v.mass_scale, v.friction, v.tracker_noise, toString(r.end), r.mode.message.c_str(),
      (r.com_end - r.com_start).norm(), r.com_end.x() - r.com_start.x(), r.com_end.y() - r.com_start.y(),
      r.walking_time, r.walking_time > 0 ? (r.com_end.x() - r.com_start.x()) / r.walking_time : 0.0,
      r.stats.steps, r.stats.max_dcm_error, r.stats.max_tilt, r.max_effort_ratio, r.max_speed_ratio,
      r.max_speed_joint.c_str(), r.sim_seconds / r.wall_seconds, r.yaw_end);
}

TEST(BipedGeometry, LengthsAndFeetComeFromTheModel) {
  const robots::RobotModel model = robots::defaultRobot();
  const BipedGeometry g = BipedGeometry::fromModel(model);
  EXPECT_NEAR(g.legs[0].thigh, 0.19, 1e-9);
  EXPECT_NEAR(g.legs[0].shank, 0.19, 1e-9);
  EXPECT_NEAR(g.legs[0].hip.y() - g.legs[1].hip.y(), 0.16, 1e-9);
  EXPECT_NEAR(g.legs[0].foot_length, 0.18, 1e-9);
  EXPECT_NEAR(g.legs[0].foot_width, 0.09, 1e-9);
  EXPECT_NEAR(g.legs[0].sole.z(), -0.05, 1e-9);
  // The leg's IK reaches the ankle it is asked for (forward kinematics of the solution).
  const Eigen::Vector3d target{0.06, 0.02, -0.33};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
  writeLeg(g.legs[0].joints, solveLeg(g.legs[0], target), q);
  const auto X = model.linkPoses(Eigen::Isometry3d::Identity(), q);
  const int ankle = model.joints()[model.movableJoints()[g.legs[0].joints.ankle_roll]].child_link;
  EXPECT_LT((X[ankle].translation() - g.legs[0].hip - target).norm(), 1e-6);
  EXPECT_LT((X[ankle].rotation() - Eigen::Matrix3d::Identity()).norm(), 1e-6);  // sole parallel
}

TEST(BipedDcm, EndOfPhaseDcmComesToRestOverTheLastSupport) {
  const std::vector<Eigen::Vector2d> still{{0.0, 0.0}, {0.0, 0.0}};
  EXPECT_LT(endOfPhaseDcm(still, 0.2).norm(), 1e-12);
  // Two supports: the DCM ends the first phase where the second starts, at rest.
  const std::vector<Eigen::Vector2d> step{{0.0, 0.0}, {0.1, 0.0}};
  EXPECT_NEAR(endOfPhaseDcm(step, 0.2).x(), 0.1, 1e-12);
  const std::vector<Eigen::Vector2d> three{{0.0, 0.0}, {0.1, 0.0}, {0.2, 0.0}};
  EXPECT_NEAR(endOfPhaseDcm(three, 0.2).x(), 0.1 + 0.1 * 0.2, 1e-12);
  const Eigen::Vector2d xi_end{0.1, 0.0};
  EXPECT_NEAR(predictDcm(dcmBefore({0.0, 0.0}, xi_end, 4.0, 0.3), {0.0, 0.0}, 4.0, 0.3).x(), 0.1, 1e-12);
}

TEST(BipedParams, DefaultsAreValidAndBadValuesAreRefusedByName) {
  const BipedParams p = BipedParams::defaults();
  EXPECT_GT(p.step_time, 0.0);
  const auto refused = [](const std::string& text, const std::string& field) {
    try {
      BipedParams::parse(text, "params.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_EQ(e.code(), core::ExitCode::BadInput);
    }
  };
  refused("biped: {step_time: -0.4}", "step_time");
  refused("biped: {leg_extension: 1.2}", "leg_extension");
  refused("biped: {stride: 0.3}", "stride");
  refused("walk: {}", "walk");
  refused("biped: {fall_tilt: 2.0}", "fall_tilt");
  refused("biped: {speed: abc}", "speed");
  refused("biped: {elbow_bend: 2.5}", "elbow_bend");
  refused("biped: {arm_yaw: -0.1}", "arm_yaw");
  refused("biped: {step_width: -0.1}", "step_width");
  refused("biped: {turn_stroke: 1.5}", "turn_stroke");
  refused("biped: {turn_arm_rate: 0}", "turn_arm_rate");
  refused("biped: {turn_arm_roll: 2.5}", "turn_arm_roll");
  refused("biped: {heading_tolerance: -0.1}", "heading_tolerance");
  EXPECT_NEAR(BipedParams::parse("biped: {speed: 0.2}", "p.yaml").speed, 0.2, 1e-12);
}

TEST(BipedMode, TheRegistryMakesItFromAGroundGoalAndRefusesABadOne) {
  const ModeRegistry r = ModeRegistry::builtIn();
  const robots::RobotModel model = robots::defaultRobot();
  const world::WorldSpec world = flatWorld(1.0);
  ModeGoal goal;
  goal.model = &model;
  goal.world = &world;
  goal.heading = 0.3;
  goal.distance = 2.0;
  EXPECT_EQ(r.create("biped", goal)->name(), "biped");
  goal.speed = -1.0;
  EXPECT_THROW(r.create("biped", goal), core::InputError);
  goal.speed = 0.0;
  goal.distance = std::nan("");
  EXPECT_THROW(r.create("biped", goal), core::InputError);
}

TEST(BipedMode, StandsUpIntoTheWalkingPostureAndStaysUpWhenTheGoalIsReached) {
  // A goal where it stands: it bends its knees, shifts, closes its feet and settles.
  WalkGoal here;
  here.has_target = true;
  here.target = {0.0, 0.0};
  const WalkResult r = walk(variation(1), here, 6.0);
  print("stand", variation(1), r);
  EXPECT_EQ(r.mode.status, ModeStatus::Succeeded) << r.mode.message;
  EXPECT_LT((r.com_end - r.com_start).norm(), 0.05);
  EXPECT_LT(r.stats.max_tilt, 0.2);
  EXPECT_LT(r.max_effort_ratio, 1.0);
  EXPECT_LT(r.max_speed_ratio, 2.0);  // a known gap: brief peaks above the limits (docs)
}

TEST(BipedMode, WalksForwardOverAFixedSetOfVariations) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Variation v = variation(seed);
    const WalkResult r = walk(v, ahead(0.0), 6.0);
    print("forward", v, r);
    EXPECT_NE(r.end, LoopEnd::ModeFailed) << r.mode.message;
    EXPECT_NE(r.end, LoopEnd::Diverged);
    // About 4 s of stepping after the stand-up at the default 0.25 m/s: at least 0.15 m/s on
    // average (0.178-0.183 measured; 0.23 at 0.32 m/s).
    EXPECT_GT(r.com_end.x() - r.com_start.x(), 0.15 * r.walking_time) << "seed " << seed;
    EXPECT_LT(std::abs(r.com_end.y() - r.com_start.y()), 0.2) << "seed " << seed;
    EXPECT_LT(r.stats.max_tilt, 0.3) << "seed " << seed;
    EXPECT_LT(r.max_speed_ratio, 1.1) << "seed " << seed;  // 0.92-0.95 measured
  }
}

TEST(BipedMode, StepWidthNarrowerThanTheFeetIsRefused) {
  const robots::RobotModel model = robots::defaultRobot();
  const world::WorldSpec world = flatWorld(1.0);
  BipedController mode(WalkGoal{}, BipedParams::parse("biped: {step_width: 0.1}", "p.yaml"));
  try {
    mode.configure({&model, &world, 0.001});
    ADD_FAILURE() << "a step width below foot width + foot_gap was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("step_width"), std::string::npos) << e.what();
  }
}

TEST(BipedMode, WalksThroughTheDefaultWorldsPassageWithoutTouchingAWall) {
  // 0.5 m between the walls (x 1-3): the elbows held bent and the narrow step keep the arms, the
  // widest part, inside it (docs/biped-walking.md, narrow passage).
  const world::WorldSpec passage =
      world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/tests/data/biped_passage.yaml");
  WalkGoal g;
  g.has_target = true;
  g.target = {3.2, 0.0};
  const WalkResult r = walk(variation(1), g, 35.0, devParams(), {}, &passage);
  print("passage", variation(1), r);
  EXPECT_EQ(r.mode.status, ModeStatus::Succeeded) << r.mode.message;
  EXPECT_EQ(r.wall_touches, 0) << r.wall_link;
  EXPECT_LT(r.y_max - r.y_min, 0.5);
}

TEST(BipedMode, StepsSidewaysAndForwardToAPointAsideAndStops) {
  // No hip yaw: the robot keeps its heading and steps diagonally to the point.
  WalkGoal aside;
  aside.has_target = true;
  aside.target = {0.4, -0.3};
  const WalkResult r = walk(variation(4), aside, 12.0);
  print("aside", variation(4), r);
  EXPECT_EQ(r.mode.status, ModeStatus::Succeeded) << r.mode.message;
  EXPECT_LT((r.com_end - aside.target).norm(), 0.15);
  EXPECT_LT(std::abs(r.yaw_end), 0.1);
}

TEST(BipedMode, TurnsOnTheSpotToAFinalHeadingBySlidingOnItsSoles) {
  // No hip yaw: the arms' yaw ratchet slides the body round on both soles (docs/biped-walking.md,
  // turning on the spot). A quarter turn left in one variation, within the joint rates.
  const WalkResult r = walk(variation(2), turnOnTheSpot(1.6), 16.0);
  print("turn", variation(2), r);
  std::printf("  turned %.3f rad in %d strokes\n", r.turned, r.stats.turn_strokes);
  EXPECT_EQ(r.mode.status, ModeStatus::Succeeded) << r.mode.message;
  EXPECT_GT(r.turned, 1.45);
  EXPECT_LT(r.turned, 1.9);
  EXPECT_GE(r.stats.turn_strokes, 1);
  EXPECT_LT((r.com_end - r.com_start).norm(), 0.2);
  EXPECT_LT(r.stats.max_tilt, 0.2);
  EXPECT_LT(r.max_speed_ratio, 1.05);
}

TEST(BipedMode, AGoalWithoutFinalHeadingDoesNotTurn) {
  // The same spot without a final heading: it stands and keeps its heading.
  const WalkResult r = walk(variation(2), turnOnTheSpot(std::nan("")), 6.0);
  EXPECT_EQ(r.mode.status, ModeStatus::Succeeded) << r.mode.message;
  EXPECT_EQ(r.stats.turn_strokes, 0);
  EXPECT_LT(std::abs(r.turned), 0.05);
}

// ---- Measurements (long; run with --gtest_also_run_disabled_tests) ----

TEST(BipedMeasure, DISABLED_TenMetresOverTwentyVariations) {
  int reached = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Variation v = variation(seed);
    const WalkResult r = walk(v, ahead(10.0), 80.0);
    print("10m", v, r);
    if (r.mode.status == ModeStatus::Succeeded && r.com_end.x() - r.com_start.x() > 9.8) ++reached;
  }
  std::printf("10m: %d/20 reached without a fall\n", reached);
}

TEST(BipedMeasure, DISABLED_FallsOverTwentyVariations) {
  const char* secs = std::getenv("MLOCO_BIPED_SECONDS");
  const double seconds = secs ? std::atof(secs) : 15.0;
  int falls = 0;
  double max_tilt = 0.0, max_speed = 0.0, max_effort = 0.0, distance = 0.0, max_yaw = 0.0;
  const char* only = std::getenv("MLOCO_BIPED_SEED");
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    if (only && seed != static_cast<std::uint32_t>(std::atoi(only))) continue;
    const WalkResult r = walk(variation(seed), ahead(0.0), seconds);
    if (r.end == LoopEnd::ModeFailed || r.end == LoopEnd::Diverged) {
      ++falls;
      std::printf("fell: seed %u at %.2f s (%s)\n", seed, r.sim_seconds, r.mode.message.c_str());
    }
    max_tilt = std::max(max_tilt, r.stats.max_tilt);
    max_speed = std::max(max_speed, r.max_speed_ratio);
    max_effort = std::max(max_effort, r.max_effort_ratio);
    distance += r.com_end.x() - r.com_start.x();
    max_yaw = std::max(max_yaw, std::abs(r.yaw_end));
  }
  std::printf(
      "falls %d/20 in %.0f s; mean distance %.2f m; max tilt %.3f speed_ratio %.2f effort %.2f |yaw| %.3f\n",
      falls, seconds, distance / 20.0, max_tilt, max_speed, max_effort, max_yaw);
}

TEST(BipedMeasure, DISABLED_PassageOfTheDefaultWorld) {
  // Through tests/data/biped_passage.yaml (0.5 m between the walls, x 1-3) to x = 4; the band the
  // collision shapes swept and the steps with a wall contact, over variations 1-10.
  const world::WorldSpec passage =
      world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/tests/data/biped_passage.yaml");
  WalkGoal g;
  g.has_target = true;
  g.target = {4.0, 0.0};
  int clean = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const WalkResult r = walk(variation(seed), g, 45.0, devParams(), {}, &passage);
    print("passage", variation(seed), r);
    std::printf(
        "  swept y %.3f .. %.3f (width %.3f m), COM y %.3f .. %.3f, max roll %.3f, wall touches %d (%s)\n",
        r.y_min, r.y_max, r.y_max - r.y_min, r.com_y_min, r.com_y_max, r.max_roll, r.wall_touches,
        r.wall_link.c_str());
    if (r.mode.status == ModeStatus::Succeeded && r.wall_touches == 0) ++clean;
  }
  std::printf("passage: %d/10 through without touching a wall\n", clean);
}

TEST(BipedMeasure, DISABLED_TurnOnTheSpotOverTwentyVariations) {
  // Half a turn (final heading +3.1 rad, as calibrate's turn) in variations 1..20: the turn rate
  // from raising the arms to lowering them, falls, rates, torques.
  int turned = 0, falls = 0;
  double max_speed = 0.0, max_effort = 0.0, min_rate = 1e9, max_rate = 0.0;
  std::vector<double> rates;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const WalkResult r = walk(variation(seed), turnOnTheSpot(3.1), 90.0);
    print("turn", variation(seed), r);
    const double t0 = r.stats.turn_started,
                 t1 = r.stats.turn_ended >= 0.0 ? r.stats.turn_ended : r.sim_seconds;
    const double rate = t0 >= 0.0 && t1 > t0 ? std::abs(r.turned) / (t1 - t0) : 0.0;
    std::printf("  turned %.3f rad in %.1f s of turning (%.3f rad/s), %d strokes, moved %.3f m\n", r.turned,
                t1 - t0, rate, r.stats.turn_strokes, (r.com_end - r.com_start).norm());
    if (r.mode.status == ModeStatus::Failed) ++falls;
    if (r.mode.status == ModeStatus::Succeeded && std::abs(r.turned) > 3.0) {
      ++turned;
      rates.push_back(rate);
      min_rate = std::min(min_rate, rate);
      max_rate = std::max(max_rate, rate);
    }
    max_speed = std::max(max_speed, r.max_speed_ratio);
    max_effort = std::max(max_effort, r.max_effort_ratio);
  }
  std::sort(rates.begin(), rates.end());
  std::printf(
      "turn: %d/20 turned 3 rad and stood, %d fell; rate %.3f-%.3f rad/s (median %.3f); speed_ratio %.2f "
      "effort %.2f\n",
      turned, falls, min_rate, max_rate, rates.empty() ? 0.0 : rates[rates.size() / 2], max_speed,
      max_effort);
}

TEST(BipedMeasure, DISABLED_TurnOnce) {
  // Half a turn in variation MLOCO_BIPED_SEED (default 1), for MLOCO_BIPED_SECONDS (default 40).
  const char* seed = std::getenv("MLOCO_BIPED_SEED");
  const char* seconds = std::getenv("MLOCO_BIPED_SECONDS");
  const Variation v = variation(seed ? std::atoi(seed) : 1);
  const WalkResult r = walk(v, turnOnTheSpot(3.1), seconds ? std::atof(seconds) : 40.0);
  print("turn", v, r);
  std::printf("  turned %.3f rad, strokes %d, turn from %.2f to %.2f s, moved %.3f m\n", r.turned,
              r.stats.turn_strokes, r.stats.turn_started, r.stats.turn_ended,
              (r.com_end - r.com_start).norm());
}

TEST(BipedMeasure, DISABLED_AheadOnce) {
  // One walk of MLOCO_BIPED_DISTANCE m (default 2) in variation MLOCO_BIPED_SEED (default 1).
  const char* d = std::getenv("MLOCO_BIPED_DISTANCE");
  const char* seed = std::getenv("MLOCO_BIPED_SEED");
  const Variation v = variation(seed ? std::atoi(seed) : 1);
  const double distance = d ? std::atof(d) : 2.0;
  const WalkResult r = walk(v, ahead(distance), 10.0 + distance / 0.1);
  print("ahead", v, r);
}

TEST(BipedMeasure, DISABLED_GoalAheadAndAside) {
  WalkGoal g;
  g.has_target = true;
  g.target = {5.0, 3.0};
  const WalkResult r = walk(variation(1), g, 90.0);
  print("5m+3m", variation(1), r);
  std::printf("goal error %.3f m\n", (r.com_end - g.target).norm());
}

TEST(BipedMeasure, DISABLED_LateralPushWhileWalking) {
  for (double impulse : {-5.0, 5.0}) {
    for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
      Push push;
      push.at = 4.0 + 0.1 * seed;  // at different gait phases
      push.impulse = impulse;
      const WalkResult r = walk(variation(seed), ahead(3.0), 30.0, devParams(), push);
      std::printf("push %+.1f N s: ", impulse);
      print("push", variation(seed), r);
    }
  }
}

}  // namespace
}  // namespace mloco::locomotion::biped
