// The hanging body's clearance below a low branch (locomotion/brachiation/leg_clearance.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "locomotion/brachiation/leg_clearance.hpp"
#include "robots/robot_semantics.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::brachiation {
namespace {

using robots::JointRole;
using robots::Side;

struct Hang {
  robots::RobotModel model = robots::defaultRobot();
  Eigen::VectorXd q;
  int grip = -1;
  int knees[2], hips[2];
  Hang() {
    const auto& sem = model.semantics();
    q = sem.apply("hang_right", sem.apply("hang_left", Eigen::VectorXd::Zero(model.dof())));
    grip = sem.find(robots::EndEffectorKind::Hook, Side::Left)->link;
    for (int s = 0; s < 2; ++s) {
      knees[s] = sem.q(s ? Side::Right : Side::Left, JointRole::Knee);
      hips[s] = sem.q(s ? Side::Right : Side::Left, JointRole::HipPitch);
    }
  }
};

world::WorldSpec flatWith(double water_from, double water_to) {
  std::string y = "name: t\nbounds: {min: [-4, -4], max: [6, 4]}\nground: {enabled: true, height: 0.0}\n";
  if (water_to > water_from)
    y += "water:\n  - {name: r, area: {min: [" + std::to_string(water_from) + ", -4], max: [" +
         std::to_string(water_to) + ", 4]}, depth: 1.0}\n";
  return world::parseWorld(y, "<test>");
}

TEST(LegClearance, StraightBodyClearsAHighGripAndNotALowOne) {
  Hang h;
  const world::WorldSpec w = flatWith(0, 0);
  SwingClearance where;
  where.grip_W = Eigen::Vector3d(0, 0, 2.0);
  EXPECT_TRUE(clearAt(w, h.model, h.grip, h.q, where, 0.0));
  where.grip_W.z() = 1.40;
  EXPECT_FALSE(clearAt(w, h.model, h.grip, h.q, where, 0.0));
  const double f = kneeFloor(w, h.model, h.grip, h.q, h.knees, h.hips, -1.0, 0.9, where);
  EXPECT_GT(f, 1.5);  // folded: the shanks against the thighs
  EXPECT_LE(f, 2.4);
}

TEST(LegClearance, OverWaterTheLegsStayStraightAndNearABankTheyBend) {
  Hang h;
  SwingClearance where;
  where.grip_W = Eigen::Vector3d(0, 0, 1.40);
  EXPECT_TRUE(clearAt(flatWith(-3, 3), h.model, h.grip, h.q, where, 0.0));  // the bed 1 m down
  EXPECT_EQ(kneeFloor(flatWith(-3, 3), h.model, h.grip, h.q, h.knees, h.hips, -1.0, 0.9, where), 0.0);
  // A river from x = 0.3 to 2.1: in its middle the swing clears straight-legged, 0.3 m from its
  // bank the back of the swing reaches over the ground.
  const world::WorldSpec bank = flatWith(0.3, 2.1);
  where.grip_W = Eigen::Vector3d(1.2, 0, 1.39);
  EXPECT_EQ(kneeFloor(bank, h.model, h.grip, h.q, h.knees, h.hips, -1.0, 0.9, where), 0.0);
  where.heading = 1.5;  // facing along the branch (side-hand)
  EXPECT_EQ(kneeFloor(bank, h.model, h.grip, h.q, h.knees, h.hips, -1.0, 0.9, where), 0.0);
  where.heading = 0.0;
  where.grip_W.x() = 0.6;
  const double near = kneeFloor(bank, h.model, h.grip, h.q, h.knees, h.hips, -1.0, 0.9, where);
  EXPECT_GT(near, 0.5);
  EXPECT_LT(near, 2.4);
}

TEST(LegClearance, ABranchTooLowForTheBentKneesIsNaN) {
  Hang h;
  SwingClearance where;
  where.grip_W = Eigen::Vector3d(0, 0, 0.9);
  EXPECT_TRUE(std::isnan(kneeFloor(flatWith(0, 0), h.model, h.grip, h.q, h.knees, h.hips, -1.0, 0.9, where)));
}

}  // namespace
}  // namespace mloco::locomotion::brachiation
