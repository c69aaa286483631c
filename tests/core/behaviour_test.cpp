#include "core/behaviour.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "core/behaviour_coordinator.hpp"
#include "core/errors.hpp"
#include "core/hierarchical_controller.hpp"

namespace mloco::core {
namespace {

// Primitive (0,0), (1,2), (2,1), natural: M1 = -4.5, so y(0.5) = 1.28125, y'(0.5) = 2.1875.
CubicSpline bumpPrimitive() {
  return CubicSpline::natural({0.0, 1.0, 2.0}, {0.0, 2.0, 1.0});
}

Activation activation(double start, double duration, double r, TimingShift shift = {}) {
  Activation a;
  a.phase_start = start;
  a.phase_duration = duration;
  a.r = r;
  a.shift = shift;
  return a;
}

TEST(ShapePrimitiveTest, UnitCoefficientsReproduceThePrimitive) {
  const auto y = bumpPrimitive();
  const auto a = activation(3.0, 2.0, 1.0);
  for (double s : {0.0, 0.5, 1.0, 1.7}) {
    const auto sp = shapePrimitive(y, a, 3.0 + s);
    EXPECT_NEAR(sp.position, y.value(s), 1e-12) << s;
    EXPECT_NEAR(sp.velocity, y.derivative(s), 1e-12) << s;
  }
}

TEST(ShapePrimitiveTest, LinearPrimitiveIsItsOwnBaseLineSoRDoesNotChangeIt) {
  const auto y = CubicSpline::natural({0.0, 2.0}, {0.0, 2.0});  // y(s) = s
  const auto sp = shapePrimitive(y, activation(1.0, 2.0, 2.0), 1.5);
  EXPECT_NEAR(sp.position, 0.5, 1e-12);
  EXPECT_NEAR(sp.velocity, 1.0, 1e-12);
}

TEST(ShapePrimitiveTest, AmplitudeScalesAboutTheBaseLine) {
  // At s = 0.5 the base line (0 -> 1 over 2 s) is 0.25: yd = 0.25 + 2 (1.28125 - 0.25).
  const auto sp = shapePrimitive(bumpPrimitive(), activation(0.0, 2.0, 2.0), 0.5);
  EXPECT_NEAR(sp.position, 2.3125, 1e-12);
  // Velocity: b' = 0.5, yd' = 0.5 + 2 (2.1875 - 0.5).
  EXPECT_NEAR(sp.velocity, 3.875, 1e-12);
  // The end points are the primitive's, whatever r is.
  EXPECT_NEAR(shapePrimitive(bumpPrimitive(), activation(0.0, 2.0, 2.0), 0.0).position, 0.0, 1e-12);
  EXPECT_NEAR(shapePrimitive(bumpPrimitive(), activation(0.0, 2.0, 2.0), 2.0).position, 1.0, 1e-12);
  // r = 0 leaves the base line.
  EXPECT_NEAR(shapePrimitive(bumpPrimitive(), activation(0.0, 2.0, 0.0), 1.0).position, 0.5, 1e-12);
}

TEST(ShapePrimitiveTest, RelativeTimingShiftsTheWholeWindow) {
  // tau = 1.25, duration 2 s: both ends shift by 0.5 s -> window [1.5, 3.5] for t_st = 1.
  const auto shift = TimingShift::relative(1.25, 2.0);
  EXPECT_DOUBLE_EQ(shift.start, 0.5);
  EXPECT_DOUBLE_EQ(shift.end, 0.5);
  const auto a = activation(1.0, 2.0, 1.0, shift);
  EXPECT_DOUBLE_EQ(a.windowStart(), 1.5);
  EXPECT_DOUBLE_EQ(a.windowEnd(), 3.5);
  const auto y = bumpPrimitive();
  EXPECT_NEAR(shapePrimitive(y, a, 2.0).position, 1.28125, 1e-12);
  EXPECT_NEAR(shapePrimitive(y, a, 2.0).velocity, 2.1875, 1e-12);
  // Hold the start value before the window, the end value after it, at rest.
  EXPECT_DOUBLE_EQ(shapePrimitive(y, a, 1.2).position, 0.0);
  EXPECT_DOUBLE_EQ(shapePrimitive(y, a, 1.2).velocity, 0.0);
  EXPECT_DOUBLE_EQ(shapePrimitive(y, a, 3.6).position, 1.0);
  EXPECT_DOUBLE_EQ(shapePrimitive(y, a, 3.6).velocity, 0.0);
}

TEST(ShapePrimitiveTest, AbsoluteEndShiftStretchesTheWindow) {
  // Window [0, 4] for a 2 s primitive: time runs at half speed, eq. (2).
  const auto a = activation(0.0, 2.0, 1.0, TimingShift::absolute(0.0, 2.0));
  const auto sp = shapePrimitive(bumpPrimitive(), a, 1.0);
  EXPECT_NEAR(sp.position, 1.28125, 1e-12);
  EXPECT_NEAR(sp.velocity, 2.1875 * 0.5, 1e-12);
  // With r = 2: base line 0.25 at t = 1 (slope 1/4), yd = 0.25 + 2 (1.28125 - 0.25).
  const auto a2 = activation(0.0, 2.0, 2.0, TimingShift::absolute(0.0, 2.0));
  const auto sp2 = shapePrimitive(bumpPrimitive(), a2, 1.0);
  EXPECT_NEAR(sp2.position, 2.3125, 1e-12);
  EXPECT_NEAR(sp2.velocity, 0.25 + 2.0 * (1.09375 - 0.25), 1e-12);
}

TEST(ShapePrimitiveTest, VelocityIsTheDerivativeOfPosition) {
  const auto a = activation(0.2, 2.0, 1.7, TimingShift::absolute(0.1, -0.3));
  const auto y = bumpPrimitive();
  for (double t : {0.5, 1.0, 1.4, 1.8}) {
    const double h = 1e-6;
    const double numeric =
        (shapePrimitive(y, a, t + h).position - shapePrimitive(y, a, t - h).position) / (2 * h);
    EXPECT_NEAR(shapePrimitive(y, a, t).velocity, numeric, 1e-6) << t;
  }
}

TEST(ShapePrimitiveTest, CollapsedWindowIsRejected) {
  EXPECT_THROW(validateActivation(activation(0.0, 1.0, 1.0, TimingShift::absolute(0.5, -0.5)), "x"), Error);
  EXPECT_THROW(validateActivation(activation(0.0, 1.0, std::numeric_limits<double>::quiet_NaN()), "x"),
               Error);
  EXPECT_NO_THROW(validateActivation(activation(0.0, 1.0, -0.5, TimingShift::relative(0.2, 1.0)), "x"));
}

/// Counts the hook calls.
class CountingBehaviour : public BehaviourController {
 public:
  using BehaviourController::BehaviourController;
  int starts = 0, runs = 0, halts = 0;

 protected:
  BehaviourStatus onStart(double t) override {
    ++starts;
    return BehaviourController::onStart(t);
  }
  BehaviourStatus onRunning(double t) override {
    ++runs;
    return BehaviourController::onRunning(t);
  }
  void onHalted(double) override { ++halts; }
};

std::unique_ptr<CountingBehaviour> behaviour(const std::string& name, int actuator, CubicSpline primitive) {
  auto b = std::make_unique<CountingBehaviour>(name);
  b->addPrimitive(actuator, std::move(primitive));
  return b;
}

TEST(HierarchicalControllerTest, HoldsBeforeDuringAndAfterAndReportsActivity) {
  HierarchicalController c(Eigen::Vector2d(0.3, -0.2));
  auto& swing = c.addCoordinator("swing", 2.0);
  auto& leg = static_cast<CountingBehaviour&>(swing.drive(behaviour("leg", 0, bumpPrimitive())));
  swing.setActivation("leg", 2.0);
  c.startCoordinator("swing", 1.0);

  c.update(0.5);  // scheduled, not yet started
  EXPECT_DOUBLE_EQ(c.desiredPositions()[0], 0.3);
  EXPECT_TRUE(c.activeBehaviours().empty());
  c.update(1.5);  // s = 0.5
  EXPECT_NEAR(c.desiredPositions()[0], 2.3125, 1e-12);
  EXPECT_NEAR(c.desiredVelocities()[0], 3.875, 1e-12);
  EXPECT_DOUBLE_EQ(c.desiredPositions()[1], -0.2);  // undriven actuator holds
  EXPECT_DOUBLE_EQ(c.desiredVelocities()[1], 0.0);
  EXPECT_EQ(c.activeBehaviours(), std::vector<std::string>{"leg"});
  c.update(2.0);
  c.update(3.0);  // window end: final value, behaviour done
  EXPECT_NEAR(c.desiredPositions()[0], 1.0, 1e-12);
  EXPECT_FALSE(c.isActive("leg"));
  EXPECT_TRUE(c.coordinatorFinished("swing"));
  c.update(4.0);
  EXPECT_NEAR(c.desiredPositions()[0], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.desiredVelocities()[0], 0.0);
  EXPECT_EQ(leg.starts, 1);
  EXPECT_EQ(leg.runs, 2);
  EXPECT_EQ(leg.halts, 0);
}

TEST(HierarchicalControllerTest, CoefficientsOfSeveralCoordinatorsMultiply) {
  HierarchicalController c(Eigen::VectorXd::Zero(1));
  auto& swing = c.addCoordinator("swing", 2.0);
  swing.drive(behaviour("leg", 0, CubicSpline::natural({0.0, 1.0, 2.0}, {0.0, 1.0, 0.0})));
  swing.setActivation("leg", 1.5);
  auto& gain = c.addCoordinator("gain", 1.0);
  gain.modulate("leg", 2.0);
  EXPECT_DOUBLE_EQ(c.effectiveActivation("leg"), 3.0);
  c.startCoordinator("swing", 0.0);
  c.update(1.0);  // base line 0, primitive 1 -> 3 * 1
  EXPECT_NEAR(c.desiredPositions()[0], 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.behaviour("leg").activation().r, 3.0);
}

TEST(HierarchicalControllerTest, EventStartPreemptsSharedActuatorsAndShiftsWindow) {
  HierarchicalController c(Eigen::VectorXd::Zero(2));
  auto& swing = c.addCoordinator("swing", 2.0);
  auto& leg = static_cast<CountingBehaviour&>(swing.drive(behaviour("leg_swing", 0, bumpPrimitive())));
  auto& arm = static_cast<CountingBehaviour&>(swing.drive(behaviour("arm_hold", 1, bumpPrimitive())));
  auto& loco = c.addCoordinator("locomotion", 1.0);
  loco.drive(behaviour("leg_stretch", 0, CubicSpline::natural({0.0, 1.0}, {5.0, 6.0})));
  loco.setRelativeTiming("leg_stretch", 1.2);  // window [t_st + 0.2, t_st + 1.2]
  c.startCoordinator("swing", 0.0);
  double t = 0.0;
  for (; t < 0.74; t += 0.25) c.update(t);
  // The owner decides at run time that locomotion starts now (e.g. the swing energy suffices).
  c.startCoordinator("locomotion", t);
  EXPECT_DOUBLE_EQ(c.coordinatorStartTime("locomotion"), 0.75);
  c.update(t);
  EXPECT_EQ(leg.halts, 1);  // shared actuator 0: preempted
  EXPECT_EQ(arm.halts, 0);  // actuator 1 stays with the swing
  EXPECT_EQ(c.activeBehaviours(), (std::vector<std::string>{"arm_hold", "leg_stretch"}));
  EXPECT_DOUBLE_EQ(c.desiredPositions()[0], 5.0);  // before its shifted window: start value
  c.update(0.75 + 0.2 + 0.5);
  EXPECT_NEAR(c.desiredPositions()[0], 5.5, 1e-12);
  EXPECT_NEAR(c.desiredVelocities()[0], 1.0, 1e-12);
  c.update(3.0);
  EXPECT_NEAR(c.desiredPositions()[0], 6.0, 1e-12);
  EXPECT_TRUE(c.activeBehaviours().empty());
}

TEST(HierarchicalControllerTest, RestartRunsTheCoordinatorAgain) {
  HierarchicalController c(Eigen::VectorXd::Zero(1));
  auto& swing = c.addCoordinator("swing", 1.0);
  auto& leg = static_cast<CountingBehaviour&>(
      swing.drive(behaviour("leg", 0, CubicSpline::natural({0.0, 0.5, 1.0}, {0.0, 1.0, 0.0}))));
  c.startCoordinator("swing", 0.0);
  c.update(0.0);
  c.update(0.5);
  EXPECT_NEAR(c.desiredPositions()[0], 1.0, 1e-12);
  c.startCoordinator("swing", 0.75);  // periodic pumping: next cycle before this one ended
  c.update(0.75);
  EXPECT_EQ(leg.halts, 1);
  EXPECT_EQ(leg.starts, 2);
  c.update(1.25);
  EXPECT_NEAR(c.desiredPositions()[0], 1.0, 1e-12);
  EXPECT_TRUE(c.isActive("leg"));
  c.stopCoordinator("swing", 1.3);
  EXPECT_EQ(leg.halts, 2);
  c.update(1.5);
  EXPECT_NEAR(c.desiredPositions()[0], 1.0, 1e-12);  // held at the last desired value
}

TEST(HierarchicalControllerTest, LearnerVectorMapsOntoCoordinatorCoefficients) {
  HierarchicalController c(Eigen::VectorXd::Zero(2));
  auto& loco = c.addCoordinator("locomotion", 2.0);
  loco.drive(behaviour("leg_stretch", 0, bumpPrimitive()));
  loco.drive(behaviour("arm_reaching", 1, bumpPrimitive()));
  using K = CoefficientRef::Kind;
  const std::vector<CoefficientRef> refs{
      {"leg_stretch", K::Activation}, {"arm_reaching", K::Activation}, {"leg_stretch", K::RelativeTiming}};
  applyCoefficients(loco, refs, Eigen::Vector3d(2.0, 0.5, 1.25));
  EXPECT_DOUBLE_EQ(loco.activation("leg_stretch"), 2.0);
  EXPECT_DOUBLE_EQ(loco.activation("arm_reaching"), 0.5);
  EXPECT_DOUBLE_EQ(loco.timing("leg_stretch").start, 0.5);
  EXPECT_DOUBLE_EQ(loco.timing("arm_reaching").start, 0.0);
  c.startCoordinator("locomotion", 0.0);
  c.update(1.0);  // leg: window [0.5, 2.5], s = 0.5 -> 2.3125 (as AmplitudeScalesAboutTheBaseLine)
  EXPECT_NEAR(c.desiredPositions()[0], 2.3125, 1e-12);
  EXPECT_THROW(applyCoefficients(loco, refs, Eigen::Vector2d(1.0, 1.0)), Error);
}

TEST(HierarchicalControllerTest, RejectsInconsistentDesigns) {
  HierarchicalController c(Eigen::VectorXd::Zero(2));
  auto& swing = c.addCoordinator("swing", 1.0);
  swing.drive(behaviour("a", 0, bumpPrimitive()));
  EXPECT_THROW(swing.drive(behaviour("b", 0, bumpPrimitive())), Error);  // same actuator
  EXPECT_THROW(swing.drive(behaviour("c", 2, bumpPrimitive())), Error);  // out of range
  EXPECT_THROW(swing.setActivation("nope", 1.0), Error);
  EXPECT_THROW(swing.setTiming("a", TimingShift::absolute(0.6, -0.6)), Error);
  EXPECT_THROW(c.addCoordinator("swing", 1.0), Error);
  EXPECT_THROW(c.addCoordinator("zero", 0.0), Error);
  auto& other = c.addCoordinator("other", 1.0);
  other.modulate("ghost", 2.0);
  EXPECT_THROW(c.startCoordinator("swing", 0.0), Error);  // modulates an undriven name
  EXPECT_THROW(c.startCoordinator("missing", 0.0), Error);
}

}  // namespace
}  // namespace mloco::core
