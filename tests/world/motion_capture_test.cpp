// The simulated tracker: frames at its rate on the nearest step, marker points fixed on bodies, and
// noise of the configured size that depends only on the seed and the frame.
#include "world/motion_capture.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mloco::world {
namespace {

struct Rig {
  WorldSpec spec;
  std::unique_ptr<World> world;
  int body = -1;
  Rig() {
    spec.ground.enabled = false;
    world = std::make_unique<World>(spec, 1);
    dBodyID b = dBodyCreate(world->ode());
    dMass m;
    dMassSetBoxTotal(&m, 1.0, 0.1, 0.1, 0.1);
    dBodySetMass(b, &m);
    dBodySetPosition(b, 1, 2, 3);
    dBodySetAngularVel(b, 0, 0, 2.0);  // spins about z: the marker circles the COM
    body = world->addBody(b, "box");
  }
};

TEST(MotionCapture, SamplesAtItsRateAndTracksThePointOnTheBody) {
  Rig rig;
  MotionCapture mocap({Marker{"tip", rig.body, {0.5, 0, 0}}}, 60.0, 0.0);
  mocap.update(*rig.world);
  for (int i = 0; i < 1000; ++i) {
    rig.world->step();
    mocap.update(*rig.world);
  }
  ASSERT_EQ(mocap.frames().size(), 61u);  // t = 0, 1/60, ..., 1 s
  for (std::size_t k = 0; k < mocap.frames().size(); ++k) {
    const MocapFrame& f = mocap.frames()[k];
    EXPECT_NEAR(f.time, k / 60.0, 0.5e-3 + 1e-12);
    // The marker stays 0.5 m from the falling COM, in the horizontal plane of the COM.
    const double fall = 0.5 * 9.81 * f.time * f.time;
    EXPECT_NEAR(f.positions[0].z(), 3.0 - fall, 0.01);
    EXPECT_NEAR(std::hypot(f.positions[0].x() - 1.0, f.positions[0].y() - 2.0), 0.5, 1e-6);
  }
  EXPECT_EQ(mocap.markerIndex("tip"), 0);
  EXPECT_EQ(mocap.markerIndex("none"), -1);
}

TEST(MotionCapture, NoiseHasTheConfiguredSpreadAndRepeatsForTheSameSeed) {
  auto run = [](double noise, std::uint32_t seed) {
    Rig rig;
    dBodySetAngularVel(rig.world->body(rig.body), 0, 0, 0);
    dWorldSetGravity(rig.world->ode(), 0, 0, 0);
    MotionCapture mocap({Marker{"c", rig.body, {0, 0, 0}}}, 60.0, noise, seed);
    for (int i = 0; i < 20000; ++i) {
      rig.world->step();
      mocap.update(*rig.world);
    }
    return mocap.frames();
  };
  const auto a = run(0.002, 5);
  const auto b = run(0.002, 5);
  const auto c = run(0.002, 6);
  ASSERT_EQ(a.size(), b.size());
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].positions[0], b[k].positions[0]);
    sum_sq += (a[k].positions[0] - Eigen::Vector3d(1, 2, 3)).squaredNorm();
  }
  const double sigma = std::sqrt(sum_sq / (3.0 * a.size()));
  EXPECT_NEAR(sigma, 0.002, 0.0003);
  EXPECT_NE(a[3].positions[0], c[3].positions[0]);
}

TEST(MotionCapture, ResetAfterARestoreResumesOnTheTrackerGrid) {
  Rig rig;
  MotionCapture mocap({Marker{"c", rig.body, {0, 0, 0}}}, 60.0);
  for (int i = 0; i < 100; ++i) rig.world->step();
  mocap.reset(rig.world->time());
  mocap.update(*rig.world);  // the restored instant itself is on the grid (t = 0.1 s = 6/60)
  for (int i = 0; i < 100; ++i) {
    rig.world->step();
    mocap.update(*rig.world);
  }
  ASSERT_FALSE(mocap.frames().empty());
  EXPECT_NEAR(mocap.frames().front().time, 6 / 60.0, 0.5e-3 + 1e-12);
  EXPECT_EQ(mocap.frames().size(), 7u);  // 6/60 .. 12/60 within [0.1, 0.2]
}

}  // namespace
}  // namespace mloco::world
