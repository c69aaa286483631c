// The quadruped knuckle-walking mode: the stance computed from the model's geometry, the start on
// the ground in it, the parameters, and short walks in physics over a fixed seed set.
#include "locomotion/quadruped/quadruped_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <utility>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "locomotion/quadruped/quadruped_learning.hpp"
#include "locomotion/walking/walk_run.hpp"
#include "robots/robot_simulation.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::quadruped {
namespace {

const robots::RobotModel& model() {
  static const robots::RobotModel m = robots::defaultRobot();
  return m;
}

world::WorldSpec flatWorld() {
  return world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/tests/data/flat_world.yaml");
}

/// The lowest point of the collision shapes of `link` [m] (boxes and cylinders by their corners).
double lowest(const std::vector<Eigen::Isometry3d>& poses, int link) {
  double low = 1e9;
  for (const auto& shape : model().links()[link].collisions) {
    const Eigen::Isometry3d X = poses[link] * shape.pose;
    const Eigen::Vector3d half = shape.kind == robots::Shape::Box ? Eigen::Vector3d(0.5 * shape.size)
                                                                  : Eigen::Vector3d::Constant(shape.size.x());
    for (int c = 0; c < 8; ++c)
      low = std::min(low, (X * Eigen::Vector3d((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                               (c & 4 ? 1 : -1) * half.z()))
                              .z());
  }
  return low;
}

TEST(KnuckleStance, IsDerivedFromTheLimbLengths) {
  const QuadrupedKinematics kin(model());
  // gorilla2: shoulder-elbow 0.32 m, hip-knee and knee-ankle 0.19 m.
  EXPECT_NEAR(kin.limb(LeftFore).upper, 0.32, 1e-9);
  EXPECT_NEAR(kin.limb(LeftHind).upper, 0.19, 1e-9);
  EXPECT_NEAR(kin.limb(RightHind).lower, 0.19, 1e-9);
  EXPECT_GT(kin.limb(LeftFore).lower, 0.28);  // forearm + hand to the pad
  const Stance s = kin.stance(QuadrupedParams::defaults().stance);
  EXPECT_GT(s.pitch, 0.2);  // the trunk leans forward
  EXPECT_LT(s.pitch, 1.0);
  // Knuckles and soles on one ground plane, the arms almost straight, the knees flexed.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(s.pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0, 0, s.base_height);
  const auto poses = model().linkPoses(X, s.q);
  const auto& sem = model().semantics();
  for (auto side : {robots::Side::Left, robots::Side::Right}) {
    const auto* sole = sem.find(robots::EndEffectorKind::Sole, side);
    const auto* hook = sem.find(robots::EndEffectorKind::Hook, side);
    const auto* knuckle = sem.find(robots::EndEffectorKind::Knuckle, side);
    EXPECT_NEAR(poses[sole->link].translation().z(), 0.0, 2e-3);
    EXPECT_NEAR(std::min(lowest(poses, knuckle->link), lowest(poses, hook->finger_link)), 0.0,
                0.015);  // a tilted hand's corner
    EXPECT_LT(s.q[sem.q(side, robots::JointRole::Elbow)], 0.5);
    EXPECT_GT(s.q[sem.q(side, robots::JointRole::Knee)], 0.3);
  }
  // The COM lies inside the support rectangle of the four contacts.
  EXPECT_GT(s.com.x(), s.contact[LeftHind].x());
  EXPECT_LT(s.com.x(), s.contact[LeftFore].x());
  EXPECT_NEAR(s.com.y(), 0.0, 0.01);
}

// The sole's footprint from the foot's collision box (gorilla2: 0.18 x 0.09 m, centred 0.025 m
// ahead of the ankle like the sole point): half length and width about the sole point.
TEST(KnuckleStance, TheSoleFootprintIsTheFootsBottomFace) {
  const QuadrupedKinematics kin(model());
  for (int l : {LeftHind, RightHind}) {
    EXPECT_NEAR(kin.limb(l).footprint.x(), 0.09, 1e-6);
    EXPECT_NEAR(kin.limb(l).footprint.y(), 0.045, 1e-6);
  }
  EXPECT_EQ(kin.limb(LeftFore).footprint.x(), 0.0);
}

TEST(KnuckleStance, TheSemanticsPostureIsTheComputedStance) {
  const Stance s = QuadrupedController::defaultStance(model());
  std::string yaml;  // what the posture should say, for the message
  for (int k = 0; k < model().dof(); ++k) {
    char entry[96];
    std::snprintf(entry, sizeof entry, "%s: %.4f, ",
                  model().joints()[model().movableJoints()[k]].name.c_str(), s.q[k]);
    yaml += entry;
  }
  ASSERT_NE(model().semantics().posture("knuckle_stance"), nullptr) << "knuckle_stance: {" << yaml << "}";
  const Eigen::VectorXd q = model().semantics().apply("knuckle_stance", Eigen::VectorXd::Zero(model().dof()));
  EXPECT_LT((q - s.q).cwiseAbs().maxCoeff(), 2e-3) << "knuckle_stance: {" << yaml << "}";
}

TEST(KnuckleStance, TheRobotStartsInItOnTheGround) {
  const world::WorldSpec w = flatWorld();
  world::StartSpec start = world::StartSpec::stand({1.0, 2.0}, 0.5);
  start.posture = "knuckle_stance";
  const robots::StartPose pose = robots::resolveStart(model(), w, start);
  const Stance s = QuadrupedController::defaultStance(model());
  const Eigen::Matrix3d R = pose.X_WRoot.linear();
  EXPECT_NEAR(std::asin(-R(2, 0)), s.pitch, 0.03);  // levelled on the lowest points
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.5, 1e-6);
  EXPECT_NEAR(pose.X_WRoot.translation().z(), s.base_height, 0.01);
  start.posture = "no_such_posture";
  EXPECT_THROW(robots::resolveStart(model(), w, start), core::InputError);
}

TEST(QuadrupedParams, UnknownKeysAndBadValuesAreRefused) {
  const auto unknown = core::YamlNode::parse("gait: {period: 0.8, cadence: 2}", "<test>");
  EXPECT_THROW(QuadrupedParams::read(unknown, QuadrupedParams::defaults()), core::InputError);
  const auto duty = core::YamlNode::parse("gait: {duty: 0.4}", "<test>");
  EXPECT_THROW(QuadrupedParams::read(duty, QuadrupedParams::defaults()), core::InputError);
  const auto budget = core::YamlNode::parse("gait: {rate_budget: 1.5}", "<test>");
  EXPECT_THROW(QuadrupedParams::read(budget, QuadrupedParams::defaults()), core::InputError);
  const auto period = core::YamlNode::parse("gait: {period: 1.0, max_period: 0.9}", "<test>");
  EXPECT_THROW(QuadrupedParams::read(period, QuadrupedParams::defaults()), core::InputError);
  const auto old = core::YamlNode::parse("balance: {rate_filter: 0.005}", "<test>");  // removed
  EXPECT_THROW(QuadrupedParams::read(old, QuadrupedParams::defaults()), core::InputError);
  const auto elbow = core::YamlNode::parse("gait: {elbow_flex: 1.6}", "<test>");
  EXPECT_THROW(QuadrupedParams::read(elbow, QuadrupedParams::defaults()), core::InputError);
  const auto uneven = core::YamlNode::parse("terrain: {uneven_gain_scale: 0}", "<test>");
  EXPECT_THROW(QuadrupedParams::read(uneven, QuadrupedParams::defaults()), core::InputError);
  const auto renamed = core::YamlNode::parse("terrain: {rough_gain_scale: 0.7}", "<test>");
  EXPECT_THROW(QuadrupedParams::read(renamed, QuadrupedParams::defaults()), core::InputError);
  for (const char* bad : {"steering: {clear_speed: 0}", "steering: {turn_clearance: -0.1}",
                          "steering: {clear_heading_error: 0}", "steering: {backward_reach: -0.5}"})
    EXPECT_THROW(QuadrupedParams::read(core::YamlNode::parse(bad, "<test>"), QuadrupedParams::defaults()),
                 core::InputError)
        << bad;
  const auto fine = core::YamlNode::parse("gait: {period: 1.0}", "<test>");
  EXPECT_DOUBLE_EQ(QuadrupedParams::read(fine, QuadrupedParams::defaults()).gait.period, 1.0);
  ModeGoal goal;
  goal.speed = 5.0;
  EXPECT_THROW(QuadrupedController{goal}, core::InputError);
}

walking::WalkSetup walkSetup(std::uint32_t seed, double seconds) {
  walking::WalkSetup s;
  s.world = flatWorld();
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.mode = "quadruped";
  s.posture = "knuckle_stance";
  s.goal.heading = 0.0;
  s.duration = seconds;
  s.seed = seed;
  return s;
}

// Statistical over a fixed seed set: 4 seeds x 3 s, friction and tracker noise varied per seed.
TEST(QuadrupedWalk, WalksForwardWithoutFallingOverFourSeeds) {
  const double friction[4] = {0.6, 0.8, 1.0, 1.2};
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    walking::WalkSetup s = walkSetup(seed, 3.0);
    s.friction_scale = friction[seed - 1];
    s.tracker_noise = 0.002;
    const walking::WalkResult r = walking::runWalk(s);
    EXPECT_FALSE(r.fell) << "seed " << seed << ": " << r.message;
    EXPECT_FALSE(r.diverged) << "seed " << seed;
    EXPECT_GT(r.final_position.x(), 0.3) << "seed " << seed;  // ramp, acceleration, then ~0.2 m/s
    EXPECT_LT(std::abs(r.final_position.y()), 0.15) << "seed " << seed;
    EXPECT_GE(r.footsteps, 8) << "seed " << seed;
    EXPECT_LE(r.max_torque_ratio, 1.0);
    // The swing is timed within the joint rate limits (swing_timing.hpp); the motors hold them.
    EXPECT_LT(r.over_speed_share, 0.02) << r.max_speed_joint;
  }
}

// Backward (a negative distance): the same trot with the strides reversed, facing the heading, the
// cross-track feedback with the sign backward travel needs. Statistical over a fixed seed set:
// 3 seeds x 3 m, mass, friction and tracker noise varied per seed.
TEST(QuadrupedWalk, WalksBackwardThreeMetresWithoutFallingOverThreeSeeds) {
  const double mass[3] = {0.9, 1.1, 1.0}, friction[3] = {0.6, 1.2, 0.9};
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    walking::WalkSetup s = walkSetup(seed, 30.0);
    s.model = std::make_shared<robots::RobotModel>(robots::scaledDefaultRobot(mass[seed - 1]));
    s.friction_scale = friction[seed - 1];
    s.tracker_noise = 0.002;
    s.goal.distance = -3.0;
    const walking::WalkResult r = walking::runWalk(s);
    EXPECT_FALSE(r.fell) << "seed " << seed << ": " << r.message;
    EXPECT_TRUE(r.reached) << "seed " << seed << ": " << r.message;
    EXPECT_LT(r.final_position.x(), -2.7) << "seed " << seed;  // the COM walked 3 m back
    EXPECT_LT(std::abs(r.final_position.y()), 0.1) << "seed " << seed;
    EXPECT_LT(std::abs(r.heading_change), 0.15) << "seed " << seed;  // facing the heading throughout
    EXPECT_GT(r.mean_speed, 0.15) << "seed " << seed;
    EXPECT_LE(r.max_torque_ratio, 1.0);
    EXPECT_LT(r.over_speed_share, 0.02) << r.max_speed_joint;
  }
}

// A goal point close behind (within steering.backward_reach, no final heading) is walked to
// backward instead of turned to; with backward_reach 0 the robot turns about first.
TEST(QuadrupedWalk, WalksBackToAGoalJustBehind) {
  for (const double reach : {1.0, 0.0}) {
    walking::WalkSetup s = walkSetup(1, 30.0);
    s.goal.has_target = true;
    s.goal.target = Eigen::Vector2d(-0.45, 0.05);
    QuadrupedParams p = QuadrupedParams::defaults();
    p.steering.backward_reach = reach;
    s.factory = [p](const ModeGoal& goal) { return std::make_unique<QuadrupedController>(goal, p); };
    const walking::WalkResult r = walking::runWalk(s);
    EXPECT_FALSE(r.fell) << r.message;
    EXPECT_TRUE(r.reached) << r.message;
    if (reach > 0.0)
      EXPECT_LT(std::abs(r.heading_change), 0.3) << "walked backward";
    else
      EXPECT_GT(std::abs(r.heading_change), 2.0) << "turned about";
  }
}

// The swing timing from the joint rate limits: the designed 0.8 s trot at 0.4 m/s plans the
// elbow beyond its limit; the planned timing keeps every joint within the budget.
TEST(SwingTiming, KeepsThePlannedJointRatesWithinTheBudget) {
  const QuadrupedKinematics kin(model());
  const QuadrupedParams p = QuadrupedParams::defaults();
  const Stance s = kin.stance(p.stance);
  const GaitParams& g = p.gait;
  EXPECT_GT(plannedRateRatio(kin, s, g, g.period, g.duty, g.step_height, 0.4, 0.0), 1.0);
  // A lower speed slows the planned joints; a longer period lengthens the stride towards the
  // reach (the elbow straightens), which speeds them.
  const double fast = plannedRateRatio(kin, s, g, g.period, g.duty, g.step_height, 0.3, 0.0);
  EXPECT_LT(plannedRateRatio(kin, s, g, g.period, g.duty, g.step_height, 0.2, 0.0), fast);
  EXPECT_GT(plannedRateRatio(kin, s, g, 1.2, g.duty, g.step_height, 0.3, 0.0), fast);
  const GaitTiming t = planGaitTiming(kin, s, g, g.step_height, 0.4);
  EXPECT_LE(t.peak_rate_ratio, g.rate_budget);
  EXPECT_GT(t.speed, 0.2);
  EXPECT_LE(t.speed, 0.4);
  EXPECT_GE(t.period, g.period);
  EXPECT_LE(t.period, g.max_period + 1e-9);
  EXPECT_LE(plannedRateRatio(kin, s, g, t.period, t.duty, g.step_height, t.speed, 0.0), g.rate_budget);
  EXPECT_LE(plannedRateRatio(kin, s, g, t.period, t.duty, g.step_height, 0.0, g.turn_rate), g.rate_budget);
}

// Slopes: 10 degrees up to a 0.15 m landing and 10 degrees down (tests/data/ramp10_world.yaml);
// the limbs reach the ground the world holds under each of them.
TEST(QuadrupedWalk, WalksUpAndDownTenDegreeRamps) {
  walking::WalkSetup s = walkSetup(1, 45.0);
  s.world = world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/tests/data/ramp10_world.yaml");
  s.start = Eigen::Vector2d(-0.8, 0.0);
  s.goal.has_target = true;
  s.goal.target = Eigen::Vector2d(3.0, 0.0);
  const walking::WalkResult r = walking::runWalk(s);
  EXPECT_FALSE(r.fell) << r.message;
  EXPECT_TRUE(r.reached) << r.message;
  EXPECT_LT(std::abs(r.final_position.y()), 0.3);
}

// The long 10 degree ramps (worlds/ramps.yaml: 0.3 m up, a landing, down), statistical over three
// seeded variations of mass, friction and tracker noise: the soles pitched to the grade under them
// keep the COM on the support diagonals, so the robot does not drift off the 1.2 m wide ramp
// (with the soles flat in the level frame it reached 1 of these 3).
TEST(QuadrupedWalk, WalksTheLongRampsOverThreeSeededVariations) {
  const double mass[3] = {0.974, 1.047, 0.911}, friction[3] = {1.011, 0.789, 1.2};
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    walking::WalkSetup s = walkSetup(seed, 80.0);
    s.world = world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/worlds/ramps.yaml");
    s.start = Eigen::Vector2d(-1.0, 0.0);
    s.model = std::make_shared<robots::RobotModel>(robots::scaledDefaultRobot(mass[seed - 1]));
    s.friction_scale = friction[seed - 1];
    s.tracker_noise = 0.002;
    s.goal.has_target = true;
    s.goal.target = Eigen::Vector2d(5.2, 0.0);
    const walking::WalkResult r = walking::runWalk(s);
    EXPECT_FALSE(r.fell) << "seed " << seed << ": " << r.message;
    EXPECT_TRUE(r.reached) << "seed " << seed << ": " << r.message;
    EXPECT_LT(std::abs(r.final_position.y()), 0.2) << "seed " << seed;
  }
}

TEST(QuadrupedWalk, TurnsOnTheSpot) {
  walking::WalkSetup s = walkSetup(1, 5.0);
  s.goal.has_target = true;
  s.goal.target = Eigen::Vector2d(-0.05, 1e-3);  // just behind: turn about
  s.goal.final_heading = M_PI / 2;
  const walking::WalkResult r = walking::runWalk(s);
  EXPECT_FALSE(r.fell) << r.message;
  EXPECT_GT(r.heading_change, 0.5);  // a quarter turn to the left, under way
  EXPECT_LT(r.distance, 0.25);
}

// Just through a gate (0.9 m wide) the route turns sharply (1.1 rad): a turn on the spot there
// would sweep the trunk's corner into the wall's end (a link on a wall counts as a fall). The robot
// walks on out of the swept circle first, then turns and reaches the goal.
TEST(QuadrupedWalk, WalksOutOfAGateBeforeTurningOnTheSpot) {
  walking::WalkSetup s = walkSetup(1, 20.0);
  s.start = Eigen::Vector2d(-0.3, 0.0);
  for (const auto& [from, to] : {std::pair<Eigen::Vector2d, Eigen::Vector2d>{{0.5, 0.45}, {0.5, 3.0}},
                                 std::pair<Eigen::Vector2d, Eigen::Vector2d>{{0.5, -3.0}, {0.5, -0.45}}}) {
    world::WallSpec w;
    w.name = "gate";
    w.from = from;
    w.to = to;
    s.world.walls.push_back(w);
  }
  s.goal.has_target = true;
  s.goal.via = {Eigen::Vector2d(0.55, 0.0)};
  s.goal.target = Eigen::Vector2d(1.3, 1.4);
  const walking::WalkResult r = walking::runWalk(s);
  EXPECT_FALSE(r.fell) << r.message << " at " << r.final_position.transpose() << " heading "
                       << r.final_heading;
  EXPECT_TRUE(r.reached) << r.message;
}

// The paper's learner on the gait: from a detuned lift (the knuckles and soles scuff) to the
// target speed within a few learning steps.
TEST(QuadrupedLearning, FromADetunedLiftToTheTargetSpeed) {
  GaitLearningSetup g;
  g.walk = walkSetup(1, 4.0);
  g.trial_time = 4.0;
  g.target_speed = 0.24;
  const GaitLearningResult r = learnGait(g, Eigen::VectorXd::Constant(1, 0.12));
  ASSERT_FALSE(r.search.rows.empty());
  EXPECT_LT(r.search.rows.front().p[0], 0.22);  // the detuned start is slow
  EXPECT_TRUE(r.search.succeeded);
  EXPECT_GE(r.speed, 0.24);
  EXPECT_GT(r.learned[0], 0.12);
  EXPECT_LE(r.search.rows.size(), 8u);
}

}  // namespace
}  // namespace mloco::locomotion::quadruped
