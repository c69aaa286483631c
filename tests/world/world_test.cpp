// The ODE world: gravity, contacts, terrain, hook grasps, sensing, divergence, determinism and
// snapshot/restore, each checked against what physics or the contract predicts.
#include "world/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "world/rough_terrain.hpp"

namespace mloco::world {
namespace {

WorldSpec emptySpec() {
  WorldSpec spec;
  spec.ground.enabled = false;
  return spec;
}

/// Adds a dynamic box of mass `mass` [kg] and size `size` [m] at `p`, with a collision geom.
int addBox(World& world, const Eigen::Vector3d& p, double mass, const Eigen::Vector3d& size, int link) {
  dBodyID b = dBodyCreate(world.ode());
  dMass m;
  dMassSetBoxTotal(&m, mass, size.x(), size.y(), size.z());
  dBodySetMass(b, &m);
  dBodySetPosition(b, p.x(), p.y(), p.z());
  const int index = world.addBody(b, "box" + std::to_string(link));
  world.addRobotGeom(dCreateBox(nullptr, size.x(), size.y(), size.z()), index, link);
  return index;
}

TEST(World, FreeBodyFallsAsGravityPredicts) {
  World world(emptySpec(), 1);
  const int b = addBox(world, {0, 0, 10}, 2.0, {0.1, 0.1, 0.1}, 0);
  const int steps = 1000;
  for (int i = 0; i < steps; ++i) ASSERT_FALSE(world.step().diverged);
  const double t = world.time();
  EXPECT_NEAR(t, 1.0, 1e-12);
  const BodyState s = world.bodyState(b);
  // Semi-implicit Euler is exact for velocity and off by g*dt*t/2 in position.
  EXPECT_NEAR(s.linear_velocity.z(), -9.81 * t, 1e-9);
  EXPECT_NEAR(s.position.z(), 10.0 - 0.5 * 9.81 * t * t, 0.5 * 9.81 * 0.001 * t + 1e-9);
  EXPECT_NEAR(s.position.x(), 0.0, 1e-12);
}

TEST(World, BoxRestsOnGroundAndContactForceCarriesItsWeight) {
  WorldSpec spec;
  World world(spec, 1);
  const int b = addBox(world, {0, 0, 0.051}, 3.0, {0.2, 0.2, 0.1}, 4);
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(world.step().diverged);
  EXPECT_NEAR(world.bodyState(b).position.z(), 0.05, 0.002);
  EXPECT_GT(world.contactCount(), 0);
  EXPECT_NEAR(world.linkContactForce(4).z(), 3.0 * 9.81, 0.3);
  EXPECT_NEAR(world.linkContactForce(3).norm(), 0.0, 1e-12);
}

WorldSpec branchSpec() {
  WorldSpec spec = emptySpec();
  BranchSpec b;
  b.name = "bar";
  b.center = {0, 0, 2};
  b.direction = {0, 1, 0};
  b.length = 1.0;
  b.radius = 0.02;
  spec.branches.push_back(b);
  return spec;
}

/// A hook whose grip frame is the body frame: palm face at x = -0.024, finger face at +0.024,
/// floor at z = -0.03, mouth at z = +0.045 (gorilla2's proportions).
HookGeometry testHook() {
  HookGeometry hook;
  hook.valid = true;
  hook.behind = -0.024;
  hook.ahead = 0.024;
  hook.floor = -0.03;
  hook.mouth = 0.045;
  return hook;
}

/// Whether a hook on a body (no geoms: only the grasp test acts) whose grip point sits at `grip`
/// holds the branch of `spec` when closed.
bool hookHolds(const WorldSpec& spec, const Eigen::Vector3d& grip, const Eigen::Quaterniond& q) {
  World world(spec, 1);
  dBodyID b = dBodyCreate(world.ode());
  dMass m;
  dMassSetBoxTotal(&m, 1.0, 0.05, 0.05, 0.05);
  dBodySetMass(b, &m);
  dBodySetPosition(b, grip.x(), grip.y(), grip.z());
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(b, dq);
  const int hand = world.addBody(b, "hand");
  const int g = world.addGripper("hand", hand, Eigen::Vector3d::Zero());
  world.setGripperHook(g, testHook());
  return world.closeGripper(g);
}

TEST(World, AHookHoldsOnlyABranchInsideIt) {
  const Eigen::Quaterniond upright = Eigen::Quaterniond::Identity();
  const WorldSpec spec = branchSpec();  // radius 0.02 along y at z = 2
  EXPECT_TRUE(hookHolds(spec, {0, 0, 2}, upright));
  EXPECT_TRUE(hookHolds(spec, {0, 0, 2.005}, upright));  // resting towards the floor
  // Within the old 3 cm capture distance of the surface, but not inside: at the mouth, beyond the
  // finger, behind the palm.
  EXPECT_FALSE(hookHolds(spec, {0, 0, 1.96}, upright));
  EXPECT_FALSE(hookHolds(spec, {-0.03, 0, 2}, upright));
  EXPECT_FALSE(hookHolds(spec, {0.03, 0, 2}, upright));
  // A branch across the hook (yawed 45 deg) or thicker than the opening.
  EXPECT_FALSE(
      hookHolds(spec, {0, 0, 2}, Eigen::Quaterniond(Eigen::AngleAxisd(0.785, Eigen::Vector3d::UnitZ()))));
  EXPECT_TRUE(
      hookHolds(spec, {0, 0, 2}, Eigen::Quaterniond(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()))));
  WorldSpec thick = branchSpec();
  thick.branches[0].radius = 0.035;
  EXPECT_FALSE(hookHolds(thick, {0, 0, 2}, upright));
  // Along the branch: up to its end (1 m long, centred at y = 0), not beyond it, where the clamped
  // closest point (the end) lay inside the hook's cross-section and a grasp formed on nothing.
  EXPECT_TRUE(hookHolds(spec, {0, 0.49, 2}, upright));
  EXPECT_FALSE(hookHolds(spec, {0, 0.52, 2}, upright));
  EXPECT_FALSE(hookHolds(spec, {0, -0.6, 2}, upright));
}

/// Whether the hook of testHook() at the branch (grip point on its axis, mouth up) holds it when
/// its finger, a second body hinged about y at (0.035, 0, 0.05) in G whose inner face is the
/// wall at `ahead` when open, is swung in by `closed` [rad] (gorilla2's finger closes about +y).
bool hookWithFingerHolds(double closed) {
  World world(branchSpec(), 1);
  auto box = [&](const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    dBodyID b = dBodyCreate(world.ode());
    dMass m;
    dMassSetBoxTotal(&m, 0.1, 0.02, 0.02, 0.02);
    dBodySetMass(b, &m);
    dBodySetPosition(b, p.x(), p.y(), p.z());
    const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
    dBodySetQuaternion(b, dq);
    return b;
  };
  const int hand = world.addBody(box({0, 0, 2}, Eigen::Quaterniond::Identity()), "hand");
  const Eigen::Vector3d hinge(0.035, 0, 0.05);
  const int finger = world.addBody(
      box(Eigen::Vector3d(0, 0, 2) + hinge, Eigen::Quaterniond(Eigen::AngleAxisd(closed, Eigen::Vector3d::UnitY()))),
      "finger");
  const int g = world.addGripper("hand", hand, Eigen::Vector3d::Zero());
  HookGeometry hook = testHook();
  hook.has_finger_face = true;
  hook.finger_face_F = Eigen::Vector3d(hook.ahead, 0, 0) - hinge;
  hook.finger_normal_F = -Eigen::Vector3d::UnitX();
  world.setGripperHook(g, hook, finger);
  return world.closeGripper(g);
}

TEST(World, AClosedFingerLeavesTheBranchNoRoomInTheHook) {
  // The branch (radius 0.02) on the grip point, where the open hook holds it (test above): with
  // the finger at its open stop, or resting just off it, it is held; swung in across the opening
  // (gorilla2's closed finger: 1.08 rad; half of that) the finger's face cuts through the branch.
  EXPECT_TRUE(hookWithFingerHolds(0.0));
  EXPECT_TRUE(hookWithFingerHolds(0.01));
  EXPECT_FALSE(hookWithFingerHolds(0.54));
  EXPECT_FALSE(hookWithFingerHolds(1.08));
}

/// A body of `mass` hanging from the branch by a hook of pinch 100 N with orientation `q`: held
/// after 0.5 s?
bool hookStillHolds(double mass, const Eigen::Quaterniond& q) {
  World world(branchSpec(), 1);
  dBodyID b = dBodyCreate(world.ode());
  dMass m;
  dMassSetBoxTotal(&m, mass, 0.05, 0.05, 0.05);
  dBodySetMass(b, &m);
  dBodySetPosition(b, 0, 0, 2);
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(b, dq);
  const int hand = world.addBody(b, "hand");
  const int g = world.addGripper("hand", hand, Eigen::Vector3d::Zero());
  HookGeometry hook = testHook();
  hook.finger_pinch = 100.0;
  world.setGripperHook(g, hook);
  EXPECT_TRUE(world.closeGripper(g));
  for (int i = 0; i < 500; ++i) EXPECT_FALSE(world.step().diverged);
  EXPECT_EQ(world.slips(), world.holding(g) ? 0 : 1);
  return world.holding(g);
}

TEST(World, AHookSlipsWhenTheLoadPullsTheBranchOutThroughItsMouth) {
  // Mouth up: the weight pulls the branch out through the mouth; the finger's pinch (100 N, with
  // the branch's friction 0.9) holds 5 kg but not 15 kg. Mouth down: the floor bears any weight.
  const Eigen::Quaterniond mouth_up = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond mouth_down(Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(hookStillHolds(5.0, mouth_up));
  EXPECT_FALSE(hookStillHolds(15.0, mouth_up));
  EXPECT_TRUE(hookStillHolds(15.0, mouth_down));
}

TEST(World, GripperHoldsOnlyWithinCaptureDistance) {
  for (double gap : {0.02, 0.15}) {
    World world(branchSpec(), 1);
    // The grip point is at the top face of the hand, `gap` below the branch surface.
    const int hand = addBox(world, {0, 0, 2 - 0.02 - gap - 0.03}, 1.0, {0.05, 0.05, 0.06}, 0);
    const int g = world.addGripper("hand", hand, {0, 0, 0.03});
    EXPECT_NEAR(world.distanceToBranch(g, 0), gap, 1e-12);
    const bool held = world.closeGripper(g);
    EXPECT_EQ(held, gap < 0.03) << "gap " << gap;
    for (int i = 0; i < 1000; ++i) ASSERT_FALSE(world.step().diverged);
    const double drop = 2.0 - world.bodyState(hand).position.z();
    if (held) {
      EXPECT_EQ(world.heldBranch(g), 0);
      EXPECT_LT(drop, 0.2);  // hangs below the branch
      EXPECT_NEAR(world.graspForce(g).z(), 9.81, 0.5);
    } else {
      EXPECT_FALSE(world.holding(g));
      EXPECT_GT(drop, 4.0);  // fell freely
    }
  }
}

TEST(World, ArmedGripperCatchesWhenItReachesTheBranchAndReleasesOnCommand) {
  World world(branchSpec(), 1);
  // Thrown up towards the branch from below.
  const int hand = addBox(world, {0, 0, 1.5}, 1.0, {0.05, 0.05, 0.06}, 0);
  dBodySetLinearVel(world.body(hand), 0, 0, 3.2);
  const int g = world.addGripper("hand", hand, {0, 0, 0.03});
  world.armGripper(g);
  int caught_at = -1;
  for (int i = 0; i < 1000 && caught_at < 0; ++i) {
    world.step();
    if (world.holding(g)) caught_at = i;
  }
  ASSERT_GE(caught_at, 0);
  EXPECT_LE(world.distanceToBranch(g, 0), 0.03 + 1e-9);
  world.openGripper(g);
  for (int i = 0; i < 500; ++i) world.step();
  EXPECT_FALSE(world.holding(g));
  EXPECT_LT(world.bodyState(hand).position.z(), 1.0);
}

TEST(World, NonFiniteForceEndsTheEpisodeAsDivergedNamingTheBody) {
  World world(emptySpec(), 1);
  const int b = addBox(world, {0, 0, 1}, 1.0, {0.1, 0.1, 0.1}, 0);
  ASSERT_FALSE(world.step().diverged);
  dBodyAddForce(world.body(b), std::numeric_limits<double>::quiet_NaN(), 0, 0);
  const StepResult r = world.step();
  EXPECT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("box0"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("step 2"), std::string::npos) << r.message;
}

TEST(World, ExplodingVelocityIsReportedAsDiverged) {
  World world(emptySpec(), 1);
  const int b = addBox(world, {0, 0, 1}, 1.0, {0.1, 0.1, 0.1}, 0);
  dBodySetLinearVel(world.body(b), 1e4, 0, 0);
  const StepResult r = world.step();
  EXPECT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("exploding"), std::string::npos) << r.message;
}

/// A pile of boxes falling onto the ground and onto each other's neighbourhood; returns the
/// states after `steps`.
std::vector<BodyState> runPile(World& world, int steps) {
  for (int i = 0; i < steps; ++i) world.step();
  std::vector<BodyState> out;
  for (int b = 0; b < world.bodyCount(); ++b) out.push_back(world.bodyState(b));
  return out;
}

void buildPile(World& world) {
  for (int i = 0; i < 6; ++i) {
    const int b = addBox(world, {0.03 * i, 0.02 * i, 0.2 + 0.15 * i}, 1.0 + 0.1 * i, {0.1, 0.12, 0.08}, i);
    dBodySetAngularVel(world.body(b), 0.3 * i, 1.0, -0.2 * i);
  }
}

void expectBitIdentical(const std::vector<BodyState>& a, const std::vector<BodyState>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << "body " << i;
    EXPECT_EQ(a[i].orientation.coeffs(), b[i].orientation.coeffs()) << "body " << i;
    EXPECT_EQ(a[i].linear_velocity, b[i].linear_velocity) << "body " << i;
    EXPECT_EQ(a[i].angular_velocity, b[i].angular_velocity) << "body " << i;
  }
}

TEST(World, SameSeedGivesBitIdenticalTrajectoriesInOneProcess) {
  std::vector<BodyState> first, second;
  {
    World world(WorldSpec{}, 42);
    buildPile(world);
    first = runPile(world, 1500);
  }
  {
    World world(WorldSpec{}, 42);
    buildPile(world);
    second = runPile(world, 1500);
  }
  expectBitIdentical(first, second);
  // The boxes did interact with the ground: the state is not trivial.
  EXPECT_LT(first.back().position.z(), 0.5);
}

TEST(World, SnapshotRestoreReplaysBitIdentically) {
  WorldSpec spec;
  spec.branches = branchSpec().branches;
  World world(spec, 7);
  buildPile(world);
  const int hand = addBox(world, {0, 0.3, 1.93}, 1.0, {0.05, 0.05, 0.06}, 9);
  const int g = world.addGripper("hand", hand, {0, 0, 0.03});
  ASSERT_TRUE(world.closeGripper(g));
  runPile(world, 300);
  const Snapshot snap = world.snapshot();
  const auto continued = runPile(world, 700);
  world.restore(snap);
  EXPECT_DOUBLE_EQ(world.time(), snap.time);
  EXPECT_TRUE(world.holding(g));
  const auto replayed = runPile(world, 700);
  expectBitIdentical(continued, replayed);
}

TEST(World, RoughGroundCarriesABodyAtTheHeightfieldHeight) {
  WorldSpec spec;
  RoughSpec rough;
  rough.name = "rocks";
  rough.area = Rect{{-1, -1}, {1, 1}};
  rough.amplitude = 0.2;
  rough.cell = 0.1;
  rough.seed = 3;
  spec.rough.push_back(rough);
  const HeightGrid grid = makeRoughHeights(rough);
  // Find a sample point with noticeable height, away from the border.
  Eigen::Vector2d where{0, 0};
  double best = -1;
  for (double x = -0.6; x <= 0.6; x += 0.1)
    for (double y = -0.6; y <= 0.6; y += 0.1)
      if (grid.at(x, y) > best) {
        best = grid.at(x, y);
        where = {x, y};
      }
  ASSERT_GT(best, 0.05);
  World world(spec, 1);
  const int b = addBox(world, {where.x(), where.y(), 0.5}, 1.0, {0.02, 0.02, 0.02}, 0);
  for (int i = 0; i < 1500; ++i) ASSERT_FALSE(world.step().diverged);
  const BodyState s = world.bodyState(b);
  EXPECT_NEAR(s.position.z(), grid.at(s.position.x(), s.position.y()) + 0.01, 0.02);
}

TEST(World, WaterHasNoGroundButTheBankHas) {
  WorldSpec spec;
  WaterSpec river;
  river.name = "river";
  river.area = Rect{{1, -5}, {2, 5}};
  river.depth = 1.0;
  spec.water.push_back(river);
  World world(spec, 1);
  const int over_water = addBox(world, {1.5, 0, 0.3}, 1.0, {0.1, 0.1, 0.1}, 0);
  const int over_bank = addBox(world, {0.5, 0, 0.3}, 1.0, {0.1, 0.1, 0.1}, 1);
  for (int i = 0; i < 1500; ++i) ASSERT_FALSE(world.step().diverged);
  EXPECT_NEAR(world.bodyState(over_water).position.z(), -1.0 + 0.05, 0.01);
  EXPECT_NEAR(world.bodyState(over_bank).position.z(), 0.05, 0.01);
}

TEST(World, WallStopsABodyThrownAtIt) {
  WorldSpec spec;
  WallSpec wall;
  wall.name = "wall";
  wall.from = {1, -1};
  wall.to = {1, 1};
  wall.thickness = 0.1;
  wall.height = 1.0;
  spec.walls.push_back(wall);
  World world(spec, 1);
  const int b = addBox(world, {0, 0, 0.3}, 1.0, {0.1, 0.1, 0.1}, 0);
  dBodySetLinearVel(world.body(b), 3, 0, 0);
  for (int i = 0; i < 1500; ++i) ASSERT_FALSE(world.step().diverged);
  EXPECT_LT(world.bodyState(b).position.x(), 1.0 - 0.05 - 0.05 + 0.01);
}

}  // namespace
}  // namespace mloco::world
