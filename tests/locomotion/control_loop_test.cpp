// The mode contract and the one control loop, driven through the base class with the trivial
// hold-posture mode (hanging and standing), plus the robot state the loop computes.
#include "locomotion/control_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "locomotion/hold/hold_posture.hpp"
#include "locomotion/mode_registry.hpp"
#include "robots/robot_simulation.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion {
namespace {

using robots::Side;

struct Episode {
  robots::RobotModel model = robots::defaultRobot();
  world::WorldSpec world = world::defaultWorld();
  robots::StartPose pose;
  std::unique_ptr<robots::RobotSimulation> sim;

  explicit Episode(const world::StartSpec& start) {
    pose = robots::resolveStart(model, world, start);
    sim = std::make_unique<robots::RobotSimulation>(world, model, pose);
  }
  ModeContext context() const { return {&model, &world, sim->timestep()}; }
};

world::StartSpec hangStart(std::vector<world::Hand> hands) {
  return world::StartSpec::hang("bar1", std::move(hands));
}

/// Holds the start pose through the loop for `seconds`.
struct HoldResult {
  bool diverged = false;
  double max_joint_error = 0.0;  ///< [rad]
  double max_effort_ratio = 0.0;
  double pelvis_drop = 0.0;  ///< [m], start height minus lowest height
  std::array<bool, 2> holding{};
  double sole_load = 0.0;  ///< [N], vertical, both soles, at the end
  std::array<Eigen::Vector3d, 2> sole_cop;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
};

HoldResult hold(const world::StartSpec& start, double seconds) {
  Episode e(start);
  hold::HoldPosture mode(e.pose.q, e.pose.holding);
  mode.configure(e.context());
  ControlLoop loop(*e.sim);
  loop.switchTo(mode);
  HoldResult r;
  const double z0 = e.sim->robot().linkPose(0).translation().z();
  double lowest = z0;
  TickHooks hooks;
  hooks.after_step = [&](const world::StepResult&) {
    if (e.sim->time() > 1.0)
      r.max_joint_error =
          std::max(r.max_joint_error, (e.sim->robot().positions() - e.pose.q).cwiseAbs().maxCoeff());
    lowest = std::min(lowest, e.sim->robot().linkPose(0).translation().z());
  };
  r.diverged = loop.run(seconds, hooks).end == LoopEnd::Diverged;
  loop.control();  // the state after the last step
  r.max_effort_ratio = e.sim->maxEffortRatio();
  r.pelvis_drop = z0 - lowest;
  for (Side side : {Side::Left, Side::Right}) {
    r.holding[robots::sideIndex(side)] = loop.state().hook(side).holding();
    const EndEffectorState* sole = loop.state().endEffector(robots::EndEffectorKind::Sole, side);
    r.sole_load += sole->contact.force.z();
    r.sole_cop[robots::sideIndex(side)] = sole->contact.cop;
  }
  r.com = loop.state().com;
  return r;
}

TEST(HoldThroughTheLoop, HangingFromOneHandIsHeldForTenSeconds) {
  const HoldResult r = hold(hangStart({world::Hand::Right}), 10.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_FALSE(r.holding[0]);
  EXPECT_TRUE(r.holding[1]);
  EXPECT_LT(r.pelvis_drop, 0.05);
  EXPECT_LT(r.max_joint_error, 0.15);
  EXPECT_LT(r.max_effort_ratio, 1.0);
}

TEST(HoldThroughTheLoop, HangingFromTwoHandsIsHeldForTenSeconds) {
  const HoldResult r = hold(hangStart({world::Hand::Left, world::Hand::Right}), 10.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_TRUE(r.holding[0]);
  EXPECT_TRUE(r.holding[1]);
  EXPECT_LT(r.pelvis_drop, 0.05);
  EXPECT_LT(r.max_joint_error, 0.1);
  EXPECT_LT(r.max_effort_ratio, 1.0);
}

TEST(HoldThroughTheLoop, StandingIsHeldAndTheSolesSenseTheWeightUnderTheCom) {
  const HoldResult r = hold(world::StartSpec::stand({-1.0, 0.0}), 10.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_LT(r.pelvis_drop, 0.05);
  EXPECT_LT(r.max_joint_error, 0.1);
  EXPECT_LT(r.max_effort_ratio, 1.0);
  // The soles carry the robot's weight; the centres of pressure straddle the COM.
  EXPECT_NEAR(r.sole_load, 20.0 * 9.81, 0.1 * 20.0 * 9.81);
  const Eigen::Vector3d mid = 0.5 * (r.sole_cop[0] + r.sole_cop[1]);
  EXPECT_NEAR(mid.x(), r.com.x(), 0.03);
  EXPECT_NEAR(mid.y(), r.com.y(), 0.02);
  EXPECT_GT(r.sole_cop[0].y(), r.com.y() + 0.04);  // left sole on the left
  EXPECT_LT(r.sole_cop[1].y(), r.com.y() - 0.04);
  EXPECT_NEAR(r.sole_cop[0].z(), 0.0, 0.01);  // on the ground
}

/// A mode that records which hooks ran, to drive the contract from outside.
class ProbeMode : public ModeController {
 public:
  explicit ProbeMode(double fail_at = 1e9) : ModeController("probe"), fail_at_(fail_at) {}
  int updates = 0;
  Handover received;

 protected:
  void onConfigure(const ModeContext&) override {}
  Precondition onCanActivate(const RobotState& s) const override {
    return s.hook(Side::Right).holding() ? Precondition::yes() : Precondition::no("right hook open");
  }
  void onActivate(const RobotState&, const Handover& h) override { received = h; }
  ModeResult onUpdate(const ControlInput& in, ControlOutput& out) override {
    ++updates;
    out.q_des = received.q_des;
    if (in.t >= fail_at_) return ModeResult::failed(FailureReason::Timeout, "probe timed out");
    return ModeResult::running();
  }

 private:
  double fail_at_;
};

TEST(ModeContract, TheLifecycleIsEnforced) {
  Episode e(hangStart({world::Hand::Right}));
  ProbeMode mode;
  ControlLoop loop(*e.sim);
  EXPECT_EQ(mode.lifecycle(), ModeLifecycle::Unconfigured);
  // Unconfigured: no activation, no switch.
  EXPECT_THROW(mode.activate(loop.state(), Handover{}), core::Error);
  EXPECT_THROW(loop.switchTo(mode), core::Error);
  mode.configure(e.context());
  EXPECT_EQ(mode.lifecycle(), ModeLifecycle::Inactive);
  ControlOutput out;
  ControlInput in;
  in.state = &loop.state();
  EXPECT_THROW(mode.update(in, out), core::Error);  // not active
  EXPECT_THROW(mode.deactivate(0.0), core::Error);
  loop.switchTo(mode);
  loop.control();
  EXPECT_EQ(mode.lifecycle(), ModeLifecycle::Active);
  EXPECT_EQ(mode.updates, 1);
  EXPECT_THROW(mode.configure(e.context()), core::Error);  // not while active
  const Handover h = mode.deactivate(0.0);
  EXPECT_EQ(mode.lifecycle(), ModeLifecycle::Inactive);
  EXPECT_EQ(h.q_des, e.pose.q);  // the commands in force: the measured start posture
  try {
    mode.update(in, out);
    FAIL() << "expected an internal error";
  } catch (const core::Error& err) {
    EXPECT_EQ(err.code(), core::ExitCode::Internal);
  }
}

TEST(ModeContract, AModeThatCannotTakeOverFailsWithPreconditionLost) {
  Episode e(hangStart({world::Hand::Left}));  // the probe needs the right hook
  ProbeMode mode;
  mode.configure(e.context());
  ControlLoop loop(*e.sim);
  loop.switchTo(mode);
  const LoopResult r = loop.run(1.0);
  EXPECT_EQ(r.end, LoopEnd::ModeFailed);
  EXPECT_NE(r.message.find("right hook open"), std::string::npos) << r.message;
  EXPECT_EQ(mode.lifecycle(), ModeLifecycle::Inactive);
  EXPECT_EQ(mode.updates, 0);
}

TEST(ModeContract, AFailureIsFinalAndStopsTheLoopBeforeItsStep) {
  Episode e(hangStart({world::Hand::Right}));
  ProbeMode mode(0.05);
  mode.configure(e.context());
  ControlLoop loop(*e.sim);
  loop.switchTo(mode);
  const LoopResult r = loop.run(1.0);
  EXPECT_EQ(r.end, LoopEnd::ModeFailed);
  EXPECT_EQ(mode.result().reason, FailureReason::Timeout);
  EXPECT_NEAR(e.sim->time(), 0.05, 1e-9);                    // the failing tick did not step
  EXPECT_EQ(loop.control().reason, FailureReason::Timeout);  // and stays failed
}

TEST(ModeContract, ASwitchHandsOverTheCommandsWithoutAJump) {
  Episode e(hangStart({world::Hand::Right}));
  // The hold mode is handed a bent elbow and ramps from it to the hanging posture.
  Eigen::VectorXd bent = e.pose.q;
  const int elbow = e.model.semantics().q(Side::Right, robots::JointRole::Elbow);
  bent[elbow] = 0.6;
  hold::HoldPosture first(bent, {Side::Right});
  hold::HoldPosture second(e.pose.q, {Side::Right});
  first.configure(e.context());
  second.configure(e.context());
  ControlLoop loop(*e.sim);
  loop.switchTo(first);
  loop.run(0.6);
  const double before = loop.output().q_des[elbow];
  EXPECT_NEAR(before, 0.6, 1e-9);
  loop.switchTo(second);
  double largest_change = 0.0, last = before;
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult&) {
    largest_change = std::max(largest_change, std::abs(loop.output().q_des[elbow] - last));
    last = loop.output().q_des[elbow];
    return TickAction::Continue;
  };
  loop.run(1.4, hooks);
  EXPECT_EQ(loop.mode(), &second);
  EXPECT_EQ(first.lifecycle(), ModeLifecycle::Inactive);
  EXPECT_NEAR(last, e.pose.q[elbow], 1e-9);           // it arrived
  EXPECT_LT(largest_change, 0.6 * 2.0 / 0.5 * 1e-3);  // at most twice the mean rate of the ramp per tick
}

TEST(ModeContract, NonFiniteCommandsNeverReachTheMotors) {
  Episode e(hangStart({world::Hand::Right}));
  Eigen::VectorXd bad = e.pose.q;
  bad[0] = std::nan("");
  hold::HoldPosture mode(bad, {Side::Right});
  mode.configure(e.context());
  ControlLoop loop(*e.sim);
  loop.switchTo(mode);
  const LoopResult r = loop.run(0.1);
  EXPECT_EQ(r.end, LoopEnd::ModeFailed);
  EXPECT_EQ(mode.result().reason, FailureReason::Diverged);
  EXPECT_TRUE(loop.output().q_des.allFinite());
}

TEST(ModeRegistry, BuiltInModesAndThePlannersModeSet) {
  const ModeRegistry r = ModeRegistry::builtIn();
  EXPECT_TRUE(r.has("hold"));
  EXPECT_TRUE(r.has("brachiation"));
  const auto problems = r.checkPlannerModes(planner::ModeSet::defaults());
  // Every planner mode has a controller: brachiation, biped and quadruped.
  EXPECT_TRUE(r.has("biped"));
  EXPECT_TRUE(r.has("quadruped"));
  EXPECT_TRUE(problems.empty()) << problems.front();
  const robots::RobotModel model = robots::defaultRobot();
  const world::WorldSpec world = world::defaultWorld();
  ModeGoal goal;
  goal.model = &model;
  goal.world = &world;
  goal.branches = {0, 1};
  EXPECT_EQ(r.create("brachiation", goal)->name(), "brachiation");
  EXPECT_EQ(r.create("hold", goal)->name(), "hold");
  EXPECT_THROW(r.create("swimming", goal), core::InputError);
  goal.branches = {0};
  EXPECT_THROW(r.create("brachiation", goal), core::InputError);
}

}  // namespace
}  // namespace mloco::locomotion
