// The hang transitions (locomotion/transitions/): ground -> hang below the bank world's low
// branch, hang -> ground from it and from the default world's 2.0 m bars, over a fixed seed set
// of seeded variations (mass, friction, start offset and heading); the handover to the hold and to
// the ground modes; the parameters' validation. The 20-seed figures of docs/transitions.md ("Hanging")
// come from the disabled dev loop at the end (--gtest_also_run_disabled_tests).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "locomotion/hold/hold_posture.hpp"
#include "locomotion/mode_registry.hpp"
#include "locomotion/transitions/ground_to_hang.hpp"
#include "locomotion/transitions/hang_episode.hpp"
#include "locomotion/transitions/hang_phases.hpp"
#include "locomotion/transitions/hang_to_ground.hpp"
#include "locomotion/transitions/hang_transitions_params.hpp"
#include "planner/mode_models.hpp"
#include "robots/robot_variants.hpp"

#include "world/world_file.hpp"

namespace mloco::locomotion::transitions {
namespace {

world::WorldSpec bankWorld() {
  return world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/worlds/bank.yaml");
}

int branchIndex(const world::WorldSpec& w, const std::string& name) {
  for (std::size_t k = 0; k < w.branches.size(); ++k)
    if (w.branches[k].name == name) return static_cast<int>(k);
  return -1;
}

/// Ground -> hang below `branch` of `world`, standing as the world's start says, varied by `seed`.
HangEpisodeSetup groundToHang(const world::WorldSpec& world, const std::string& branch, std::uint32_t seed,
                              const std::string& posture = "biped") {
  const HangVariation v = HangVariation::ofSeed(seed);
  HangEpisodeSetup s;
  s.world = world;
  s.model = std::make_shared<robots::RobotModel>(robots::scaledDefaultRobot(v.mass_scale));
  s.start = world::StartSpec::stand(world.start->position + v.offset, world.start->yaw + v.yaw);
  s.start.posture = posture == "quadruped" ? "knuckle_stance" : "";
  s.modes = {"ground_to_hang"};
  s.goal.branches = {branchIndex(world, branch)};
  s.goal.posture = posture;
  s.seed = seed;
  s.friction_scale = v.friction_scale;
  s.limit = 10.0;
  return s;
}

/// Hang (StartSpec hang on `branch`, `hands`) -> ground.
HangEpisodeSetup hangToGround(const world::WorldSpec& world, const std::string& branch, std::uint32_t seed,
                              const std::string& mode,
                              std::vector<world::Hand> hands = {robots::Side::Left, robots::Side::Right}) {
  const HangVariation v = HangVariation::ofSeed(seed);
  HangEpisodeSetup s;
  s.world = world;
  s.model = std::make_shared<robots::RobotModel>(robots::scaledDefaultRobot(v.mass_scale));
  s.start = world::StartSpec::hang(branch, hands);
  s.modes = {mode};
  s.seed = seed;
  s.friction_scale = v.friction_scale;
  s.limit = 6.0;
  return s;
}

void print(const char* what, std::uint32_t seed, const HangEpisodeResult& r) {
  if (r.durations.size() > 1) std::printf("  second mode %.3f s\n", r.durations[1]);
  std::printf("%s seed %u: %s dur %.3f torque %.3f (%s at %.2f) speed %.3f (%s) self %.4f (%s) %s\n", what,
              seed, r.succeeded ? "OK" : "FAIL", r.durations.empty() ? -1.0 : r.durations[0],
              r.max_torque_ratio, r.max_torque_joint.c_str(), r.max_torque_time, r.max_speed_ratio,
              r.max_speed_joint.c_str(), r.max_self_penetration, r.max_self_penetration_pair.c_str(),
              r.message.c_str());
  for (const auto& g : r.grasps_in_grip)
    std::printf("   grasp in grip %.4f %.4f %.4f\n", g.x(), g.y(), g.z());
}

bool insideHook(const Eigen::Vector3d& c) {  // gorilla2's enclosure less the branch radius (0.02)
  return c.x() >= -0.003 && c.x() <= 0.0105 && c.z() >= -0.013 && c.z() <= 0.025;
}

/// A hold of the posture in force at the switch, with both hooks holding.
std::unique_ptr<ModeController> holdHanging(const Eigen::VectorXd& q) {
  return std::make_unique<hold::HoldPosture>(
      q, std::vector<robots::Side>{robots::Side::Left, robots::Side::Right});
}

TEST(HangTransitions, GroundToHangHooksTheLowBranchAndHoldsTwoSeconds) {
  const world::WorldSpec bank = bankWorld();
  int ok = 0;
  for (std::uint32_t seed : {1u, 2u, 5u, 6u}) {
    HangEpisodeSetup s = groundToHang(bank, "bank", seed);
    s.follow_factory = holdHanging;
    s.follow_time = 2.0;
    const HangEpisodeResult r = runHangEpisode(s);
    if (!r.succeeded) continue;
    ++ok;
    ASSERT_EQ(r.durations.size(), 1u);
    EXPECT_LE(r.durations[0], 6.0) << "seed " << seed;
    EXPECT_TRUE(r.hooks_holding_at_end) << "seed " << seed;
    EXPECT_EQ(r.soles_on_ground_at_end, 0) << "seed " << seed;
    EXPECT_LE(r.max_self_penetration, 0.005) << "seed " << seed << " " << r.max_self_penetration_pair;
    EXPECT_LE(r.max_speed_ratio, 1.1) << "seed " << seed << " " << r.max_speed_joint;
    ASSERT_EQ(r.grasps_in_grip.size(), 2u) << "seed " << seed;
    for (const auto& g : r.grasps_in_grip)
      EXPECT_TRUE(insideHook(g)) << "seed " << seed << ": " << g.transpose();
  }
  // 19 of 20 over the docs' seed set (seed 19 misses); all of these 4.
  EXPECT_EQ(ok, 4);
}

TEST(HangTransitions, AMissedGetOnBacksOutIntoTheStandWithTheHooksOpen) {
  // Seed 19 is the one miss of the 20 seeds (the hands come down 3-4 cm ahead of the hook's
  // window): the crouch lifts the feet with no hook closed, the sink stops, the feet come back
  // down, the hands are levelled into the hook's passage and moved ahead of the branch, the arms
  // come down into the stand. Before, the mode failed with the feet in the air (0 N on the soles).
  // (A finger reaches 1.49x its rate limit before the miss shows, as before: pressing the open
  // fingers on their stops through the whole approach brought it to 1.06x but changed every
  // get-on's state, docs/transitions.md.) The back-out itself stays within the limits.
  HangEpisodeSetup s = groundToHang(bankWorld(), "bank", 19);
  s.limit = 12.0;
  const HangEpisodeResult r = runHangEpisode(s);
  EXPECT_FALSE(r.succeeded);
  EXPECT_FALSE(r.fell) << r.message;
  EXPECT_NE(r.message.find("missed grasp"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("back in the stand, both hooks open"), std::string::npos) << r.message;
  EXPECT_EQ(r.soles_on_ground_at_end, 2);
  EXPECT_FALSE(r.hooks_holding_at_end);
  EXPECT_LE(r.max_torque_ratio, 1.0);
}

TEST(HangTransitions, HangToBipedFromTheLowBranchLandsAndStands) {
  const world::WorldSpec bank = bankWorld();
  int ok = 0;
  for (std::uint32_t seed : {1u, 2u, 7u, 9u}) {
    HangEpisodeSetup s = groundToHang(bank, "bank", seed);
    s.modes.push_back("hang_to_biped");
    s.follow = "hold";
    s.follow_goal.posture = "stand";
    s.follow_time = 1.0;
    s.limit = 14.0;
    const HangEpisodeResult r = runHangEpisode(s);
    if (!r.succeeded) continue;
    ++ok;
    ASSERT_EQ(r.durations.size(), 2u);
    EXPECT_LE(r.durations[1], 3.0) << "seed " << seed;
    EXPECT_EQ(r.soles_on_ground_at_end, 2) << "seed " << seed;
    EXPECT_FALSE(r.hooks_holding_at_end);
    EXPECT_LE(r.max_speed_ratio, 1.1) << "seed " << seed << " " << r.max_speed_joint;
  }
  // All 19 hangs over seeds 1-20 land and stand (docs/transitions.md); all of these 4.
  EXPECT_EQ(ok, 4);
}

TEST(HangTransitions, HangToQuadrupedAtTheFarBankEndsInTheKnuckleStance) {
  // At the far bank the land lies ahead (on the near bank the knuckles would come down in the
  // river): ground -> hang below far_bank, then down and into the knuckle stance.
  world::WorldSpec far = bankWorld();
  far.start->position = {2.4, 0.0};
  for (std::uint32_t seed : {1u, 2u}) {
    HangEpisodeSetup s = groundToHang(far, "far_bank", seed);
    s.modes.push_back("hang_to_quadruped");
    s.limit = 16.0;
    const HangEpisodeResult r = runHangEpisode(s);
    EXPECT_TRUE(r.succeeded) << "seed " << seed << ": " << r.message;
    if (!r.succeeded) continue;
    ASSERT_EQ(r.durations.size(), 2u);
    EXPECT_LE(r.durations[1], 5.5) << "seed " << seed;
    EXPECT_EQ(r.soles_on_ground_at_end, 2) << "seed " << seed;
    EXPECT_FALSE(r.hooks_holding_at_end);
    EXPECT_LE(r.max_speed_ratio, 1.1) << "seed " << seed << " " << r.max_speed_joint;
  }
}

TEST(HangTransitions, DropFromTheTwoMetreBarsLandsOnTheFeet) {
  // From the default world's 2.0 m bars the feet hang 0.5 m above the ground: the landing (about
  // 3 m/s) drives the knees far beyond their rate limit, but with the balance on the measured COM
  // the robot lands and stands still within 3 s (20 of 20 over seeds 1-20).
  const world::WorldSpec w = world::defaultWorld();
  for (std::uint32_t seed : {1u, 2u}) {
    const HangEpisodeResult r = runHangEpisode(hangToGround(w, "bar1", seed, "hang_to_biped"));
    EXPECT_TRUE(r.succeeded) << "seed " << seed << ": " << r.message;
    EXPECT_FALSE(r.fell) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(r.soles_on_ground_at_end, 2) << "seed " << seed;
    ASSERT_EQ(r.durations.size(), 1u) << "seed " << seed;
    EXPECT_LE(r.durations[0], 3.0) << "seed " << seed;
  }
}

TEST(HangTransitions, ParametersAreStrictlyValidated) {
  const auto params = HangTransitionsParams::defaults();
  EXPECT_GT(params.ground_to_hang.timeout, params.ground_to_hang.raise_time);
  EXPECT_GT(params.hang_to_ground.still_time, 0.0);
  auto parse = [](const std::string& text) {
    return HangTransitionsParams::read(core::YamlNode::parse(text, "t.yaml"),
                                       HangTransitionsParams::defaults());
  };
  EXPECT_THROW(parse("ground_to_hang: {raise_tim: 1.0}\n"), core::InputError);
  EXPECT_THROW(parse("hang_to_ground: {absorb_flex: 1.5}\n"), core::InputError);
  EXPECT_THROW(parse("ground_to_hang: {timeout: 2.0}\n"), core::InputError);
  EXPECT_THROW(parse("ground_to_hang: {sink_crouch: 1.5}\n"), core::InputError);
  EXPECT_THROW(parse("ground_to_hang: {sink_extra: 0.02}\n"), core::InputError);  // gone: had no effect
  EXPECT_THROW(parse("ground_to_hang: {stand_share: 0.2}\n"), core::InputError);   // below unload_share
  EXPECT_THROW(parse("ground_to_hang: {finger_preload: 1.5}\n"), core::InputError);
  EXPECT_THROW(parse("ground_to_hang: {clear_ahead: 0.2}\n"), core::InputError);  // beyond entry_ahead
  EXPECT_THROW(parse("sideways: {}\n"), core::InputError);
  EXPECT_DOUBLE_EQ(parse("hang_to_ground: {reach_time: 0.7}\n").hang_to_ground.reach_time, 0.7);
  EXPECT_THROW(parse("hang_to_ground: {lift_flex: 1.5}\n"), core::InputError);
  EXPECT_THROW(parse("hang_to_ground: {clear_time: 0}\n"), core::InputError);
  EXPECT_THROW(parse("hang_to_ground: {com_gain: -1}\n"), core::InputError);
  EXPECT_THROW(parse("hang_to_ground: {brace_leg_gain: 1.5}\n"), core::InputError);  // a share
  EXPECT_THROW(parse("hang_to_ground: {brace_leg_ramp: 0}\n"), core::InputError);
  EXPECT_DOUBLE_EQ(parse("hang_to_ground: {brace_leg_gain: 1}\n").hang_to_ground.brace_leg_gain, 1.0);
  EXPECT_THROW(parse("hang_to_ground: {face_landing: 1.5}\n"), core::InputError);  // a share
  EXPECT_THROW(parse("hang_to_ground: {side_com_gain: -1}\n"), core::InputError);
  EXPECT_DOUBLE_EQ(parse("hang_to_ground: {face_landing: 0}\n").hang_to_ground.face_landing, 0.0);
}

// The standing balance across the trunk (the one-hand way down): a COM to the left of the soles
// rolls both ankles so that the shanks tip the body to the right (negative roll about the forward
// axis), a trunk rolled with its top to the left rolls both hips back to the right; the signs
// from the URDF's roll axes (x, forward).
TEST(HangTransitions, TheSidewaysBalanceRollsTheAnklesAndHipsBackOverTheFeet) {
  const robots::RobotModel model = robots::defaultRobot();
  const auto& sem = model.semantics();
  StandingBody body(model, 9.81);
  RobotState s;
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    EndEffectorState e;
    e.effector = sem.find(robots::EndEffectorKind::Sole, side);
    ASSERT_NE(e.effector, nullptr);
    e.X_WE.translation() = Eigen::Vector3d(0.0, side == robots::Side::Left ? 0.1 : -0.1, 0.0);
    e.contact.in_contact = true;
    s.end_effectors.push_back(e);
  }
  const StandingBody::SideBalance gains{3.0, 0.0, 1.0, 0.0};
  auto run = [&](const RobotState& st) {
    ControlOutput out;
    out.q_des = Eigen::VectorXd::Zero(model.dof());
    body.balanceSideways(st, gains, 1.0, out);
    return out.q_des;
  };
  s.com = Eigen::Vector3d(0.0, 0.05, 0.6);  // 5 cm to the left, trunk upright
  Eigen::VectorXd q = run(s);
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    EXPECT_NEAR(q[sem.q(side, robots::JointRole::AnkleRoll)], -0.15, 1e-9);
    EXPECT_NEAR(q[sem.q(side, robots::JointRole::HipRoll)], 0.0, 1e-9);
  }
  s.com = Eigen::Vector3d(0.0, 0.0, 0.6);
  s.X_WBase.linear() = Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();  // top left
  q = run(s);
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    EXPECT_NEAR(q[sem.q(side, robots::JointRole::HipRoll)], -0.1, 1e-9);
    EXPECT_NEAR(q[sem.q(side, robots::JointRole::AnkleRoll)], 0.0, 1e-9);
  }
}

TEST(HangTransitions, TheRegistryMakesTheThreeModesAndRefusesBadGoals) {
  const ModeRegistry registry = ModeRegistry::builtIn();
  for (const char* name : {"ground_to_hang", "hang_to_biped", "hang_to_quadruped"})
    EXPECT_TRUE(registry.has(name));
  const auto model = robots::defaultRobot();
  ModeGoal goal;
  goal.model = &model;
  goal.posture = "biped";
  EXPECT_THROW(registry.create("ground_to_hang", goal), core::InputError);  // no branch
  goal.branches = {0};
  goal.posture = "sitting";
  EXPECT_THROW(registry.create("ground_to_hang", goal), core::InputError);
  goal.posture = "quadruped";
  EXPECT_EQ(registry.create("ground_to_hang", goal)->name(), "ground_to_hang");
  EXPECT_EQ(registry.create("hang_to_quadruped", goal)->name(), "hang_to_quadruped");
  // Planner modes are unchanged: the transitions are no route modes.
  const auto route = registry.checkPlannerModes(planner::ModeSet::defaults());
  for (const auto& problem : route) EXPECT_EQ(problem.find("hang"), std::string::npos) << problem;
}

TEST(HangTransitions, ABranchOutOfReachRefusesToStart) {
  // The default world's bars are at 2.0 m: standing below bar1 the hands cannot get above it.
  HangEpisodeSetup s = groundToHang(world::defaultWorld(), "bar1", 1);
  s.start = world::StartSpec::stand({0.0, 0.0}, 0.0);
  const HangEpisodeResult r = runHangEpisode(s);
  EXPECT_FALSE(r.succeeded);
  EXPECT_NE(r.message.find("out of reach"), std::string::npos) << r.message;
}

// Brachiation taking over from the hang ground -> hang leaves on the 1.40 m bank branch: the
// legs are tucked, so straight ones would stand on the ground. The swing's knee floor
// (leg_clearance.hpp) and the approach from the handed-over posture keep the body off the ground
// while the swing builds up.
TEST(HangTransitions, BrachiationSwingsUpFromTheTuckedHangClearOfTheGround) {
  const world::WorldSpec bank = bankWorld();
  HangEpisodeSetup s = groundToHang(bank, "bank", 1);
  s.modes.push_back("brachiation");
  ModeGoal br;
  br.branches = {branchIndex(bank, "bank"), branchIndex(bank, "bar1")};
  br.style = "sidehand";
  s.goals = {s.goal, br};
  s.limit = 16.0;
  bool swinging = false;
  int touching = 0, unhooked = 0;
  double reach_back = 0.0;
  s.observe = [&](const RobotState& st, const ModeController& m) {
    if (m.name() != "brachiation") return;
    swinging = true;
    for (const auto& e : st.end_effectors)
      if (e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact) ++touching;
    if (!st.hook(robots::Side::Left).holding() || !st.hook(robots::Side::Right).holding()) ++unhooked;
    reach_back = std::max(reach_back, -st.com.x());
  };
  const HangEpisodeResult r = runHangEpisode(s);
  ASSERT_TRUE(swinging) << r.message;
  EXPECT_EQ(touching, 0);
  EXPECT_EQ(unhooked, 0);
  EXPECT_GT(reach_back, 0.15);  // the swing has built up (the COM 0.15 m behind the branch)
  EXPECT_LE(r.max_speed_ratio, 1.1) << r.max_speed_joint;
  EXPECT_LE(r.max_self_penetration, 0.005) << r.max_self_penetration_pair;
}

TEST(HangTransitionsDev, DISABLED_Loop) {
  const char* which = std::getenv("HANG_DEV");
  const std::string w = which ? which : "g2h";
  const int n = std::getenv("HANG_SEEDS") ? std::atoi(std::getenv("HANG_SEEDS")) : 20;
  const int first = std::getenv("HANG_FIRST") ? std::atoi(std::getenv("HANG_FIRST")) : 1;
  const bool trace = std::getenv("HANG_TRACE") != nullptr;
  int ok = 0;
  for (int seed = first; seed < first + n; ++seed) {
    HangEpisodeSetup s;
    world::WorldSpec bank = bankWorld();
    if (const char* h = std::getenv("HANG_HEIGHT"))
      bank.branches[branchIndex(bank, "bank")].center.z() = std::atof(h);
    if (w == "g2h") s = groundToHang(bank, "bank", seed);
    if (w == "h2b") s = hangToGround(world::defaultWorld(), "bar1", seed, "hang_to_biped");
    if (w == "h2q") s = hangToGround(world::defaultWorld(), "bar1", seed, "hang_to_quadruped");
    if (w == "g2h2qf" || w == "g2h2bf") {  // at the far bank: the land lies ahead, the river behind
      world::WorldSpec far = bank;
      far.start->position = {2.4, 0.0};
      s = groundToHang(far, "far_bank", seed);
      s.modes.push_back(w == "g2h2bf" ? "hang_to_biped" : "hang_to_quadruped");
      s.limit = 16.0;
    }
    if (w == "g2hbr") {  // onto the bank branch, then brachiation over the river to the far bank
      s = groundToHang(bank, "bank", seed);
      s.modes.push_back("brachiation");
      ModeGoal br;
      for (const char* b : {"bank", "bar1", "bar2", "bar3", "far_bank"})
        br.branches.push_back(branchIndex(bank, b));
      if (const char* st = std::getenv("HANG_STYLE")) br.style = st;
      s.goals = {s.goal, br};
      s.limit = 80.0;
    }
    if (w == "b2q") {  // the ground transition alone, standing below the bank branch
      s = groundToHang(bank, "bank", seed);
      s.modes = {"biped_to_quadruped"};
    }
    if (w == "g2h2b" || w == "g2h2q") {
      s = groundToHang(bank, "bank", seed);
      s.modes.push_back(w == "g2h2b" ? "hang_to_biped" : "hang_to_quadruped");
      s.limit = 14.0;
    }
    double next = 0.0;
    if (trace)
      s.observe = [&](const RobotState& st, const ModeController& m) {
        if (st.t < next) return;
        next += 0.1;
        int soles = 0, pads = 0;
        const auto& L0 = st.hook(robots::Side::Left);
        const auto& R0 = st.hook(robots::Side::Right);
        if (std::getenv("HANG_ROLL")) {
          static const robots::RobotModel mdl = robots::defaultRobot();
          for (const char* j : {"l_hip_roll_joint", "r_hip_roll_joint", "l_ankle_roll_joint",
                                "l_hip_pitch_joint", "l_ankle_pitch_joint", "l_knee_joint"})
            std::printf("  %s %.3f %.3f", j, st.q[mdl.qIndex(j)], st.qd[mdl.qIndex(j)]);
          std::printf("\n");
        }
        if (std::getenv("HANG_FORCE"))
          std::printf("  force L %.1f %.1f %.1f R %.1f %.1f %.1f\n", L0.grasp_force.x(), L0.grasp_force.y(),
                      L0.grasp_force.z(), R0.grasp_force.x(), R0.grasp_force.y(), R0.grasp_force.z());
        if (std::getenv("HANG_SOLES"))
          for (const auto& e : st.end_effectors)
            if (e.effector->kind != robots::EndEffectorKind::Hook)
              std::printf("  %s x %.3f z %.3f cop %.3f in %d\n", e.effector->name.c_str(),
                          e.X_WE.translation().x(), e.X_WE.translation().z(), e.contact.cop.x(),
                          e.contact.in_contact);
        double sole_force = 0.0;
        for (const auto& e : st.end_effectors) {
          if (e.effector->kind == robots::EndEffectorKind::Sole) sole_force += e.contact.normal_force;
          soles += e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact;
          pads += e.effector->kind == robots::EndEffectorKind::Knuckle && e.contact.in_contact;
        }
        const auto& L = st.hook(robots::Side::Left);
        const auto& R = st.hook(robots::Side::Right);
        std::string ph;
        if (auto* g = dynamic_cast<const GroundToHang*>(&m)) ph = g->phase();
        if (auto* h = dynamic_cast<const HangToGround*>(&m)) ph = h->phase();
        if (std::getenv("HANG_Q")) {
          static const robots::RobotModel mdl = robots::defaultRobot();
          std::printf("  q Lp %.3f Le %.3f Rp %.3f Re %.3f Lyaw %.3f hipL %.3f kneeL %.3f ankL %.3f\n",
                      st.q[mdl.qIndex("l_shoulder_pitch_joint")], st.q[mdl.qIndex("l_elbow_joint")],
                      st.q[mdl.qIndex("r_shoulder_pitch_joint")], st.q[mdl.qIndex("r_elbow_joint")],
                      st.q[mdl.qIndex("l_shoulder_yaw_joint")], st.q[mdl.qIndex("l_hip_pitch_joint")],
                      st.q[mdl.qIndex("l_knee_joint")], st.q[mdl.qIndex("l_ankle_pitch_joint")]);
        }
        std::printf(
            "t %.2f %s/%s pitch %.3f base %.3f %.3f %.3f com %.3f %.3f %.3f w %.2f grip L %.3f %.3f %.3f R "
            "%.3f %.3f %.3f hold %d%d arm %d%d soles %d (%.0f N) pads %d\n",
            st.t, m.name().c_str(), ph.c_str(),
            std::atan2(st.X_WBase.linear()(0, 2), st.X_WBase.linear()(2, 2)), st.X_WBase.translation().x(),
            st.X_WBase.translation().y(), st.X_WBase.translation().z(), st.com.x(), st.com.y(), st.com.z(),
            st.w_WBase.norm(), L.grip_point_W.x(), L.grip_point_W.y(), L.grip_point_W.z(), R.grip_point_W.x(),
            R.grip_point_W.y(), R.grip_point_W.z(), L.holding(), R.holding(), L.armed, R.armed, soles, sole_force,
            pads);
      };
    const HangEpisodeResult r = runHangEpisode(s);
    ok += r.succeeded;
    print(w.c_str(), seed, r);
  }
  std::printf("%s: %d of %d\n", w.c_str(), ok, n);
}

}  // namespace
}  // namespace mloco::locomotion::transitions
