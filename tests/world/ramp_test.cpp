// Ramps (docs/world-format.md, "ramps[]"): read strictly, built as an ODE slab with the ground's
// contact parameters, rasterised into the environment map's elevation and slope, recorded for the
// replay and the pictures. Physics checks compare with what statics predicts for a 10 degree incline.
#include "world/ramp_geometry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/errors.hpp"
#include "world/environment_map.hpp"
#include "world/recording.hpp"
#include "world/world.hpp"
#include "world/world_file.hpp"

namespace mloco::world {
namespace {

using ::testing::HasSubstr;

constexpr const char* kFile = "ramp_world.yaml";
const double kTen = 10.0 * M_PI / 180.0;

/// A world with one ramp rising 10 degrees along +x from [0, 0, 0] over a 2 m run, 1 m wide.
std::string tenDegreeYaml(double friction = 1.0, const std::string& extra = "") {
  std::ostringstream out;
  out.precision(17);
  out << "bounds: {min: [-5, -5], max: [5, 5]}\n"
      << "ground: {friction: " << friction << "}\n"
      << "ramps:\n  - {name: up, from: [0, 0, 0], to: [2, 0, " << 2.0 * std::tan(kTen) << "], width: 1.0"
      << extra << "}\n";
  return out.str();
}

core::InputError parseError(const std::string& yaml) {
  try {
    parseWorld(yaml, kFile);
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << yaml;
  return core::InputError("", "", "");
}

void expectError(const std::string& yaml, const std::string& field, const std::string& reason) {
  const core::InputError e = parseError(yaml);
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.field(), field) << e.what();
  EXPECT_THAT(e.reason(), HasSubstr(reason)) << e.what();
  EXPECT_EQ(e.code(), core::ExitCode::BadInput);
}

TEST(Ramp, ParsesAndDerivesGrade) {
  const WorldSpec w = parseWorld(tenDegreeYaml() + "  - {from: [3, 2, 0.4], to: [3, 4, 0]}\n", kFile);
  ASSERT_EQ(w.ramps.size(), 2u);
  EXPECT_EQ(w.ramps[0].name, "up");
  EXPECT_EQ(w.ramps[1].name, "ramp2");
  EXPECT_DOUBLE_EQ(w.ramps[1].width, 1.0);
  EXPECT_NEAR(rampGrade(w.ramps[0]), kTen, 1e-12);
  EXPECT_NEAR(rampRun(w.ramps[1]), 2.0, 1e-12);
  // The second ramp descends from `from` to `to`: its frame starts at the lower end, `to`.
  const RampFrame f = rampFrame(w.ramps[1]);
  EXPECT_NEAR((f.low - Eigen::Vector3d(3, 4, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.along - Eigen::Vector2d(0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.grade, std::atan(0.2), 1e-12);
}

TEST(Ramp, RefusesBadInputNamingFieldAndReason) {
  const std::string head = "bounds: {min: [-5, -5], max: [5, 5]}\nramps:\n  - ";
  expectError(head + "{from: [0, 0, 0], to: [1, 0, 0.1], wdith: 1}\n", "ramps[0].wdith", "unknown field");
  expectError(head + "{from: [0, 0, 0], to: [1, 0, 1.1]}\n", "ramps[0].to", "at most 45 degrees");
  expectError(head + "{from: [1, 1, 0], to: [1, 1, 0.5]}\n", "ramps[0].to", "horizontal run");
  expectError(head + "{from: [0, 0, -0.2], to: [1, 0, 0.1]}\n", "ramps[0].from", "below the ground height");
  expectError(head + "{from: [0, 0, 0], to: [1, 0, 0.1], width: 11}\n", "ramps[0]",
              "ramp 'ramp1' corner [0, -5.5] is outside the world bounds");
  expectError(head + "{from: [0, 0, .nan], to: [1, 0, 0.1]}\n", "ramps[0].from[2]", "finite number");
  expectError(head + "{from: [0, 0, 0], to: [1, 0, 0.1], width: -1}\n", "ramps[0].width", "> 0");
  expectError(head + "{from: [0, 0, 0], to: [1, 0, 1e300]}\n", "ramps[0].to", "within +-10000 m");
  expectError(head + "{to: [1, 0, 0.1]}\n", "ramps[0].from", "missing");
  expectError(
      head + "{name: a, from: [0, 0, 0], to: [1, 0, 0.1]}\n  - {name: a, from: [0, 2, 0], to: [1, 2, 0]}\n",
      "ramps[1]", "duplicate name 'a'");
  std::string many = "ramps:\n";
  for (int i = 0; i < 501; ++i) many += "  - {from: [0, 0, 0], to: [1, 0, 0]}\n";
  expectError(many, "ramps", "more than the limit of 500");
}

TEST(Ramp, StandStartOnARampIsRefused) {
  expectError(tenDegreeYaml() + "start: {mode: stand, position: [1, 0.2]}\n", "start.position",
              "is on ramp 'up'");
  EXPECT_NO_THROW(parseWorld(tenDegreeYaml() + "start: {mode: stand, position: [-1, 0]}\n", kFile));
}

TEST(Ramp, WithoutGroundTheLowerEndMayBeAnywhere) {
  const WorldSpec w =
      parseWorld("ground: {enabled: false}\nramps:\n  - {from: [0, 0, -3], to: [1, 0, -2.9]}\n", kFile);
  EXPECT_NEAR(rampBase(w, w.ramps[0]), -3.0, 1e-12);
}

/// A dynamic box of `size` [m], 2 kg, oriented like the ramp's incline, its bottom face `gap` [m] above
/// the incline at distance `s` [m] along the run.
int addBoxOnIncline(World& world, const RampSpec& ramp, double s, double gap, const Eigen::Vector3d& size) {
  const RampFrame f = rampFrame(ramp);
  const Eigen::Vector3d normal(-std::sin(f.grade) * f.along.x(), -std::sin(f.grade) * f.along.y(),
                               std::cos(f.grade));
  const Eigen::Vector3d on_top(f.low.x() + s * f.along.x(), f.low.y() + s * f.along.y(),
                               f.low.z() + s * std::tan(f.grade));
  const Eigen::Vector3d p = on_top + (0.5 * size.z() + gap) * normal;
  dBodyID b = dBodyCreate(world.ode());
  dMass m;
  dMassSetBoxTotal(&m, 2.0, size.x(), size.y(), size.z());
  dBodySetMass(b, &m);
  dBodySetPosition(b, p.x(), p.y(), p.z());
  const Eigen::Quaterniond q(
      Eigen::AngleAxisd(std::atan2(f.along.y(), f.along.x()), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(-f.grade, Eigen::Vector3d::UnitY()));
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(b, dq);
  const int index = world.addBody(b, "box");
  world.addRobotGeom(dCreateBox(nullptr, size.x(), size.y(), size.z()), index, 0);
  return index;
}

/// How far the box moved in 1 s after it settled for 0.2 s [m].
double slideInOneSecond(double friction) {
  const WorldSpec spec = parseWorld(tenDegreeYaml(friction), kFile);
  World world(spec, 3);
  const int box = addBoxOnIncline(world, spec.ramps[0], 1.0, 0.001, {0.2, 0.2, 0.1});
  for (int i = 0; i < 200; ++i) EXPECT_FALSE(world.step().diverged);
  const Eigen::Vector3d start = world.bodyState(box).position;
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(world.step().diverged);
  return (world.bodyState(box).position - start).norm();
}

TEST(Ramp, BoxStaysWithFrictionAndSlidesOnIce) {
  // Statics: a box holds on an incline while mu >= tan(grade) = 0.176 at 10 degrees.
  EXPECT_LT(slideInOneSecond(1.0), 0.002);
  // On ice (mu 0.05) it accelerates at g (sin - mu cos) = 1.22 m/s^2: about 0.6 m in 1 s (from rest
  // after the settling), certainly more than 0.3 m.
  EXPECT_GT(slideInOneSecond(0.05), 0.3);
}

TEST(Ramp, FrictionThresholdIsTheTangentOfTheGrade) {
  // tan(10 deg) = 0.176: just above it the box holds, for every friction of the test range; just below
  // it slides at g (sin - mu cos) = 0.25 m/s^2 (mu 0.15), about 0.18 m in the measured second.
  for (double mu : {0.2, 0.6, 1.2}) EXPECT_LT(slideInOneSecond(mu), 0.002) << mu;
  EXPECT_GT(slideInOneSecond(0.15), 0.1);
}

TEST(Ramp, DroppedBoxLandsOnTheIncline) {
  // A descending, diagonal ramp: its geometry goes through yaw and the swap of its ends.
  const WorldSpec spec =
      parseWorld("ramps:\n  - {from: [1.5, 1.5, 0.4], to: [0, 0, 0.02], width: 0.8}\n", kFile);
  const RampSpec& ramp = spec.ramps[0];
  World world(spec, 5);
  addBoxOnIncline(world, ramp, 1.0, 0.05, {0.15, 0.15, 0.1});
  for (int i = 0; i < 500; ++i) ASSERT_FALSE(world.step().diverged);
  const RampFrame f = rampFrame(ramp);
  ASSERT_GE(world.contacts().size(), 3u);
  for (const ContactPoint& c : world.contacts()) {
    // Every contact lies on the incline plane and pushes along its normal.
    const double s = (c.position.head<2>() - f.low.head<2>()).dot(f.along);
    EXPECT_NEAR(c.position.z(), f.low.z() + s * std::tan(f.grade), 0.002);
    EXPECT_GT(c.normal.z(), std::cos(f.grade) - 1e-3);
  }
  // Resting: the contact forces carry the weight.
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const ContactPoint& c : world.contacts()) total += c.force;
  EXPECT_NEAR(total.z(), 2.0 * 9.81, 0.3);
}

TEST(Ramp, BoxSlidesFromTheGroundOntoTheRampWithoutCatching) {
  // On ice, a box pushed at 1.5 m/s along the ground reaches the lower edge and climbs the incline:
  // the joint is a change of grade, not an edge that would stop it.
  const WorldSpec spec = parseWorld(tenDegreeYaml(0.05), kFile);
  World world(spec, 7);
  dBodyID b = dBodyCreate(world.ode());
  dMass m;
  dMassSetBoxTotal(&m, 2.0, 0.2, 0.2, 0.1);
  dBodySetMass(b, &m);
  dBodySetPosition(b, -0.5, 0, 0.0505);
  const int box = world.addBody(b, "box");
  world.addRobotGeom(dCreateBox(nullptr, 0.2, 0.2, 0.1), box, 0);
  dBodySetLinearVel(b, 1.5, 0, 0);
  double furthest = -1.0;
  for (int i = 0; i < 600; ++i) {
    ASSERT_FALSE(world.step().diverged);
    furthest = std::max(furthest, world.bodyState(box).position.x());
  }
  // Reaching the edge at 1.36 m/s (ground friction), it would climb 0.42 m against g (sin + mu cos) =
  // 2.19 m/s^2 without losses; tipping onto the incline costs some (0.34 m measured). A box caught by
  // an edge would stop near x = -0.1.
  EXPECT_GT(furthest, 0.2);
}

TEST(Ramp, MapHoldsElevationAndSlope) {
  const WorldSpec spec =
      parseWorld(tenDegreeYaml() +
                     "patches:\n  - {name: landing, area: {min: [2, -0.5], max: [3, 0.5]}, "
                     "top: 0.35265396141701383}\n",
                 kFile);
  const EnvironmentMap map = EnvironmentMap::fromWorld(spec, 0.05);
  auto at = [&](const char* layer, double x, double y) {
    const auto cell = map.cellAt({x, y});
    return double(map.at(layer, cell->x(), cell->y()));
  };
  for (double x : {0.125, 0.525, 1.025, 1.975}) {
    EXPECT_NEAR(at(layers::kElevation, x, 0.025), x * std::tan(kTen), 1e-5) << x;
    EXPECT_NEAR(at(layers::kSlope, x, 0.025), kTen, 1e-6) << x;
    EXPECT_EQ(at(layers::kTerrainClass, x, 0.025), double(TerrainClass::Ground));
  }
  EXPECT_EQ(at(layers::kElevation, 1.025, 0.775), 0.0);  // beside the ramp
  EXPECT_EQ(at(layers::kSlope, 1.025, 0.775), 0.0);
  EXPECT_EQ(at(layers::kSlope, -0.225, 0.025), 0.0);                 // before its lower edge
  EXPECT_NEAR(at(layers::kElevation, 2.525, 0.025), 0.35265, 1e-5);  // the landing hides the bank
  EXPECT_EQ(at(layers::kSlope, 2.525, 0.025), 0.0);
}

TEST(Ramp, MapShowsTheBankBeyondAnOpenHigherEnd) {
  const WorldSpec spec = parseWorld(tenDegreeYaml(), kFile);
  const EnvironmentMap map = EnvironmentMap::fromWorld(spec, 0.01);
  const auto cell = map.cellAt({2.035, 0.005});
  // 3.5 cm beyond the top edge (0.3527 m high), the end face square to the incline has dropped
  // 0.035 / tan(10 deg) = 0.198 m, steep at 80 degrees.
  EXPECT_NEAR(map.at(layers::kElevation, cell->x(), cell->y()), 0.35265 - 0.035 / std::tan(kTen), 1e-4);
  EXPECT_NEAR(map.at(layers::kSlope, cell->x(), cell->y()), 0.5 * M_PI - kTen, 1e-6);
  // Beyond the bank's reach ((0.3527 + 0.1) tan 10 deg = 0.08 m), ground again.
  const auto past = map.cellAt({2.095, 0.005});
  EXPECT_EQ(map.at(layers::kElevation, past->x(), past->y()), 0.0f);
}

TEST(Ramp, SlabTopIsTheIncline) {
  const WorldSpec spec = parseWorld(tenDegreeYaml(), kFile);
  const RampSlab slab = rampSlab(spec.ramps[0], rampBase(spec, spec.ramps[0]));
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(slab.yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(slab.pitch, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  const Eigen::Vector3d half = 0.5 * slab.size;
  const Eigen::Vector3d low_edge = slab.center + R * Eigen::Vector3d(-half.x(), 0, half.z());
  const Eigen::Vector3d high_edge = slab.center + R * Eigen::Vector3d(half.x(), 0, half.z());
  EXPECT_NEAR((low_edge - spec.ramps[0].from).norm(), 0.0, 1e-12);
  EXPECT_NEAR((high_edge - spec.ramps[0].to).norm(), 0.0, 1e-12);
  // Under the higher edge the slab reaches the footing below the ground.
  const Eigen::Vector3d high_bottom = slab.center + R * Eigen::Vector3d(half.x(), 0, -half.z());
  EXPECT_NEAR(high_bottom.z(), -kRampFooting, 1e-12);
}

TEST(Ramp, RecordedSceneKeepsTheSlabThroughTheFile) {
  const WorldSpec spec = parseWorld(tenDegreeYaml(), kFile);
  Recording r;
  r.frame_rate = 30.0;
  r.robot_name = "none";
  r.world_name = "ramps";
  r.scene = sceneFromWorld(spec);
  r.frames.push_back(RecordingFrame{});
  ASSERT_EQ(r.scene.boxes.size(), 1u);
  EXPECT_EQ(r.scene.boxes[0].kind, RecordedBox::Kind::Ramp);
  EXPECT_NEAR(r.scene.boxes[0].pitch, -kTen, 1e-12);
  const Recording back = decodeRecording(encodeRecording(r), "ramp.bin");
  ASSERT_EQ(back.scene.boxes.size(), 1u);
  EXPECT_EQ(back.scene.boxes[0].kind, RecordedBox::Kind::Ramp);
  EXPECT_EQ(back.scene.boxes[0].pitch, r.scene.boxes[0].pitch);
  EXPECT_EQ(back.scene.boxes[0].center, r.scene.boxes[0].center);
}

TEST(Ramp, ExampleWorldParses) {
  const WorldSpec w = loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/worlds/ramps.yaml");
  ASSERT_EQ(w.ramps.size(), 2u);
  for (const auto& ramp : w.ramps) EXPECT_NEAR(rampGrade(ramp), kTen, 1e-4) << ramp.name;
}

}  // namespace
}  // namespace mloco::world
