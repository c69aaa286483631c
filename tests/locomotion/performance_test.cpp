#include "locomotion/brachiation/performance.hpp"

#include "locomotion/common/marker_cog.hpp"
#include "robots/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mloco::locomotion::brachiation {
namespace {

const std::vector<std::string> kNames = {"l_hand",     "r_hand", "l_elbow", "r_elbow", "l_shoulder",
                                         "r_shoulder", "neck",   "pelvis",  "l_ankle", "r_ankle"};

/// The gorilla2 semantics: its markers are kNames, in this order.
const robots::RobotSemantics& tracker() {
  static const robots::RobotModel model = robots::defaultRobot();
  return model.semantics();
}

/// A frame with the robot hanging upright at x = cx, the left hand at `hand`.
world::MocapFrame frame(double t, double cx, const Eigen::Vector3d& hand) {
  world::MocapFrame f;
  f.time = t;
  f.positions = {hand,
                 {cx, -0.155, 1.68},  // r_hand
                 {cx, 0.155, 1.2},    // l_elbow
                 {cx, -0.155, 1.1},   // r_elbow
                 {cx, 0.155, 1.0},    // l_shoulder
                 {cx, -0.155, 1.0},   // r_shoulder
                 {cx, 0.0, 1.03},     // neck
                 {cx, 0.0, 0.63},     // pelvis
                 {cx, 0.08, 0.23},    // l_ankle
                 {cx, -0.08, 0.23}};  // r_ankle
  return f;
}

PerformanceGeometry geometry() {
  PerformanceGeometry g;
  g.branch_point = {0.6, 0.0, 2.0};
  g.branch_direction = Eigen::Vector3d::UnitY();
  g.travel = Eigen::Vector3d::UnitX();
  g.free_side = robots::Side::Left;
  return g;
}

constexpr double kMiss = std::numeric_limits<double>::quiet_NaN();

TEST(Performance, ClosestApproachGivesSignedHandOffsets) {
  const auto& mc = tracker();
  // The hand rises to 3 cm below and 5 cm short of the branch and drops back along the same
  // line: the closest point of the path is frame 1 (the soft minimum adds < 2 mm).
  std::vector<world::MocapFrame> frames = {frame(0.0, 0.1, {0.55, 0.155, 1.5}),
                                           frame(0.1, 0.1, {0.55, 0.155, 1.97}),
                                           frame(0.2, 0.1, {0.55, 0.155, 1.5})};
  const auto p = measurePerformance(mc, frames, geometry(), kMiss);
  EXPECT_EQ(p.grasp_frame, 1);
  EXPECT_NEAR(p.grasp_time, 0.1, 1e-6);
  EXPECT_NEAR(p.p[kDHand], -0.03, 2e-3);  // below the branch
  EXPECT_NEAR(p.p[kXHand], -0.05, 2e-3);  // short of it
  EXPECT_NEAR(p.p[kXNeck], 0.1 - 0.6, 1e-9);
  EXPECT_NEAR(p.p[kThetaBody], 0.0, 1e-9);
  EXPECT_NEAR(p.p[kThetaShld], 0.0, 1e-9);
}

TEST(Performance, ClosestApproachLiesBetweenFrames) {
  const auto& mc = tracker();
  // The hand passes 2 cm under the branch between two frames 10 cm apart.
  std::vector<world::MocapFrame> frames = {frame(0.0, 0.0, {0.55, 0.155, 1.98}),
                                           frame(0.1, 0.0, {0.65, 0.155, 1.98})};
  const auto p = measurePerformance(mc, frames, geometry(), kMiss);
  EXPECT_NEAR(p.p[kDHand], -0.02, 1e-3);
  EXPECT_NEAR(p.p[kXHand], 0.0, 2e-3);
  EXPECT_NEAR(p.grasp_time, 0.05, 2e-3);
}

TEST(Performance, TwoPassesTradingPlacesMoveTheIndicesContinuously) {
  const auto& mc = tracker();
  // Two passes 5 cm from the branch (short, then beyond it): when the second comes 0.1 mm
  // closer, the indices change a little, not from one pass to the other.
  const auto run = [&](double second_z) {
    std::vector<world::MocapFrame> frames = {
        frame(0.0, 0.0, {0.55, 0.155, 1.8}),      frame(0.1, 0.0, {0.55, 0.155, 2.0}),
        frame(0.2, 0.0, {0.55, 0.155, 1.8}),      frame(0.3, 0.0, {0.65, 0.155, 1.8}),
        frame(0.4, 0.0, {0.65, 0.155, second_z}), frame(0.5, 0.0, {0.65, 0.155, 1.8})};
    return measurePerformance(mc, frames, geometry(), kMiss).p;
  };
  const Eigen::VectorXd a = run(2.0), b = run(2.0001);
  EXPECT_NEAR(a[kXHand], 0.0, 1e-3);  // halfway between -0.05 and +0.05
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Performance, AHandBeyondTheBranchEndIsOffTheBranch) {
  const auto& mc = tracker();
  PerformanceGeometry g = geometry();
  g.half_length = 0.5;
  // Along the branch 2 cm above its axis, from 0.4 m beyond its end to 0.2 m beyond it: the
  // closest point is 0.2 m off the branch, and that counts in d_hand.
  std::vector<world::MocapFrame> beyond = {frame(0.0, 0.0, {0.6, 0.9, 2.02}),
                                           frame(0.1, 0.0, {0.6, 0.7, 2.02})};
  const auto off = measurePerformance(mc, beyond, g, kMiss);
  EXPECT_EQ(off.grasp_frame, 1);
  EXPECT_NEAR(off.p[kDHand], std::hypot(0.02, 0.2), 5e-3);
  EXPECT_NEAR(off.p[kXHand], 0.0, 1e-9);
  // The same pass continued onto the branch: 2 cm above it.
  beyond.push_back(frame(0.2, 0.0, {0.6, 0.3, 2.02}));
  const auto on = measurePerformance(mc, beyond, g, kMiss);
  EXPECT_NEAR(on.p[kDHand], 0.02, 2e-3);
}

TEST(Performance, GraspMomentIsTheFirstFrameAfterTheCatch) {
  const auto& mc = tracker();
  std::vector<world::MocapFrame> frames = {frame(0.0, 0.0, {0.1, 0.155, 1.5}),
                                           frame(0.1, 0.1, {0.58, 0.155, 1.99}),
                                           frame(0.2, 0.3, {0.6, 0.155, 2.0})};
  const auto p = measurePerformance(mc, frames, geometry(), 0.15);
  EXPECT_EQ(p.grasp_frame, 2);
  EXPECT_NEAR(p.p[kDHand], 0.0, 1e-12);
  EXPECT_NEAR(p.p[kXNeck], -0.3, 1e-12);
}

TEST(Performance, BodyTiltAndShoulderTurnHaveTheirSigns) {
  const auto& mc = tracker();
  auto f = frame(0.0, 0.0, {0.6, 0.155, 2.0});
  f.positions[6] = {0.4, 0.0, 1.03};    // neck leans toward the travel direction
  f.positions[4] = {-0.155, 0.0, 1.0};  // l_shoulder behind, r_shoulder ahead: turned
  f.positions[5] = {0.155, 0.0, 1.0};
  const auto p = measurePerformance(mc, {f}, geometry(), 0.0);
  EXPECT_NEAR(p.p[kThetaBody], std::atan2(0.4, 0.4), 1e-12);
  EXPECT_NEAR(p.p[kThetaShld], 0.5 * M_PI, 1e-12);
}

TEST(Performance, MarkerCogLiesBetweenNeckAndAnkles) {
  const auto& mc = tracker();
  const auto c = markerCog(mc, frame(0.0, 0.0, {0.0, 0.155, 1.68}));
  EXPECT_GT(c.z(), 0.5);
  EXPECT_LT(c.z(), 1.0);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace mloco::locomotion::brachiation
