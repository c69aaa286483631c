// What both ground modes share: the fall detector and the walking episode with its measurements.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "locomotion/walking/fall_detector.hpp"
#include "locomotion/walking/walk_run.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::walking {
namespace {

const robots::RobotModel& model() {
  static const robots::RobotModel m = robots::defaultRobot();
  return m;
}

RobotState upright() {
  RobotState s;
  s.t = 1.5;
  return s;
}

TEST(FallDetector, ATiltedTrunkIsAFall) {
  const FallDetector d(model(), FallLimits{1.0, 5.0});
  RobotState s = upright();
  EXPECT_FALSE(d.checkTilt(s).has_value());
  s.X_WBase.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(d.checkTilt(s).has_value());
  EXPECT_NEAR(FallDetector::tilt(s), 0.9, 1e-9);
  s.X_WBase.linear() = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto fall = d.checkTilt(s);
  ASSERT_TRUE(fall.has_value());
  EXPECT_DOUBLE_EQ(fall->time, 1.5);
  EXPECT_NE(fall->cause.find("tilted"), std::string::npos);
}

TEST(FallDetector, TheGroundOnALinkThatIsNoContactLinkIsAFall) {
  const FallDetector d(model(), FallLimits{1.0, 5.0});
  const RobotState s = upright();
  world::ContactPoint p;
  p.normal = Eigen::Vector3d::UnitZ();
  p.force = Eigen::Vector3d(0, 0, 50);
  p.link = model().linkIndex("l_foot");  // a sole's contact link
  EXPECT_FALSE(d.check(s, {p}).has_value());
  p.link = model().linkIndex("l_shank");
  const auto fall = d.check(s, {p});
  ASSERT_TRUE(fall.has_value());
  EXPECT_NE(fall->cause.find("l_shank"), std::string::npos);
  p.force = Eigen::Vector3d(0, 0, 2);  // a graze below the threshold
  EXPECT_FALSE(d.check(s, {p}).has_value());
  p.force = Eigen::Vector3d(0, 0, 50);
  p.branch = true;  // a branch is no ground
  EXPECT_FALSE(d.check(s, {p}).has_value());
}

WalkSetup setup(double seconds) {
  WalkSetup s;
  s.world = world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/tests/data/flat_world.yaml");
  s.model = std::make_shared<robots::RobotModel>(robots::defaultRobot());
  s.mode = "quadruped";
  s.posture = "knuckle_stance";
  s.duration = seconds;
  return s;
}

TEST(WalkRun, MeasuresAnEpisode) {
  WalkSetup s = setup(2.5);
  s.goal.heading = 0.0;
  s.goal.distance = 0.0;  // no end: walk for the duration
  s.record = true;
  std::vector<WalkSample> samples;
  const WalkResult r = runWalk(s, &samples);
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(r.fell) << r.message;
  EXPECT_NEAR(r.duration, 2.5, 2e-3);
  EXPECT_GT(r.distance, 0.1);
  EXPECT_NEAR(r.mean_speed, r.distance / r.duration, 1e-9);
  EXPECT_GE(r.path_length, r.distance);
  EXPECT_GT(r.footsteps, 4);
  EXPECT_GT(r.cost_of_transport, 0.0);
  EXPECT_GT(r.max_torque_ratio, 0.0);
  EXPECT_LE(r.max_torque_ratio, 1.0);
  EXPECT_GT(r.max_speed_ratio, 0.0);
  EXPECT_FALSE(r.max_speed_joint.empty());
  EXPECT_NE(r.message.find("did not reach"), std::string::npos);
  ASSERT_TRUE(r.recorder);
  EXPECT_GT(r.recorder->recording().frames.size(), 100u);
  EXPECT_NEAR(samples.size(), 250, 2);
}

TEST(WalkRun, AHardPushIsAFallWithTimeAndCause) {
  WalkSetup s = setup(3.0);
  s.goal.heading = 0.0;
  s.push = Push{400.0, 0.3, 0.8};  // 120 N s: far beyond any target
  const WalkResult r = runWalk(s);
  EXPECT_TRUE(r.fell);
  EXPECT_GT(r.fall_time, 0.8);
  EXPECT_LT(r.duration, 3.0);
  EXPECT_FALSE(r.fall_cause.empty());
  EXPECT_NE(r.message.find("fell"), std::string::npos);
}

TEST(WalkRun, AnUnknownModeIsBadInput) {
  WalkSetup s = setup(0.1);
  s.mode = "hexapod";
  EXPECT_THROW(runWalk(s), core::InputError);
}

}  // namespace
}  // namespace mloco::locomotion::walking
