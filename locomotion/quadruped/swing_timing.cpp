#include "locomotion/quadruped/swing_timing.hpp"

#include <algorithm>
#include <cmath>

#include "core/cubic_spline.hpp"

namespace mloco::locomotion::quadruped {
namespace {

constexpr int kSamples = 48;          ///< per swing and per stance
constexpr double kSpeedStep = 0.97;   ///< speed candidates: the wanted speed times powers of this
constexpr double kPeriodStep = 0.05;  ///< [s] period candidates from the designed period

/// The joints of limb `l` for a stride position `s` in [-1, 1] and a lift `z` [m] (as the gait's
/// limbTargets, without the balance feedback).
void limbJoints(const QuadrupedKinematics& kin, const Stance& stance, int l, double s, double z,
                const Eigen::Vector2d& half_stride, Eigen::VectorXd& q) {
  Eigen::Vector3d target = stance.contact[l];
  target.head<2>() += s * half_stride;
  target.z() += z;
  const Eigen::Matrix3d R_T =
      Eigen::AngleAxisd(stance.pitch, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
  kin.solve(l, R_T * target, stance.pitch, q);
}

/// Largest |dq_j / dt| / velocity_j of limb `l` between consecutive samples.
double limbRatio(const QuadrupedKinematics& kin, const Eigen::VectorXd& a, const Eigen::VectorXd& b, int l,
                 double dt, int& joint) {
  double worst = 0.0;
  for (int k : kin.limb(l).q) {
    if (k < 0) continue;
    const robots::Joint& j = kin.model().joints()[kin.model().movableJoints()[k]];
    if (j.velocity <= 0.0) continue;
    const double r = std::abs(b[k] - a[k]) / dt / j.velocity;
    if (r > worst) {
      worst = r;
      joint = k;
    }
  }
  return worst;
}

}  // namespace

double plannedRateRatio(const QuadrupedKinematics& kin, const Stance& stance, const GaitParams& gait,
                        double period, double duty, double step_height, double speed, double yaw_rate,
                        int* joint) {
  const double t_stance = duty * period, t_swing = period - t_stance, d = 0.5 * period;
  const double slope = -2.0 / t_stance, s_other = 1.0 + slope * (d - t_swing);
  const auto stride =
      core::CubicSpline::clamped({0.0, 0.5 * t_swing, t_swing, d}, {-1.0, 0.0, 1.0, s_other}, slope, slope);
  const auto lift = core::CubicSpline::clamped({0.0, 0.5 * t_swing, t_swing}, {0.0, 1.0, 0.0}, 0.0, 0.0);
  double worst = 0.0;
  int worst_joint = -1;
  Eigen::VectorXd qa = stance.q, qb = stance.q;
  for (int l = 0; l < kLimbs; ++l) {
    const Eigen::Vector3d& p0 = stance.contact[l];
    const Eigen::Vector2d half =
        0.5 * t_stance * Eigen::Vector2d(speed - yaw_rate * p0.y(), yaw_rate * p0.x());
    const double h = step_height * (isFore(l) ? gait.fore_lift : 1.0);
    // The swing, then the stance (straight back from the front of the stride).
    const double dt_swing = t_swing / kSamples, dt_stance = t_stance / kSamples;
    limbJoints(kin, stance, l, -1.0, 0.0, half, qa);
    for (int i = 1; i <= kSamples; ++i) {
      const double t = i * dt_swing;
      limbJoints(kin, stance, l, stride.value(t), h * lift.value(t), half, qb);
      int j = -1;
      const double r = limbRatio(kin, qa, qb, l, dt_swing, j);
      if (r > worst) worst = r, worst_joint = j;
      qa = qb;
    }
    for (int i = 1; i <= kSamples; ++i) {
      limbJoints(kin, stance, l, 1.0 - 2.0 * i / kSamples, 0.0, half, qb);
      int j = -1;
      const double r = limbRatio(kin, qa, qb, l, dt_stance, j);
      if (r > worst) worst = r, worst_joint = j;
      qa = qb;
    }
  }
  if (joint) *joint = worst_joint;
  return worst;
}

GaitTiming planGaitTiming(const QuadrupedKinematics& kin, const Stance& stance, const GaitParams& gait,
                          double step_height, double speed) {
  // A longer period slows the swing's lift (the stride over the swing time, speed * duty /
  // (1 - duty), does not change with it); a lower speed slows both. The duty stays as designed:
  // both pairs share the ground for the same share of the cycle. The first timing within the
  // budget, by speed (fastest first), then by period (shortest first).
  GaitTiming best;
  for (double v = speed; v > 0.05 * speed; v *= kSpeedStep) {
    best.peak_rate_ratio = 1e9;
    for (double period = gait.period; period <= gait.max_period + 1e-9; period += kPeriodStep) {
      int j = -1;
      const double walk = plannedRateRatio(kin, stance, gait, period, gait.duty, step_height, v, 0.0, &j);
      const double turn =
          plannedRateRatio(kin, stance, gait, period, gait.duty, step_height, 0.0, gait.turn_rate);
      const double worst = std::max(walk, turn);
      if (worst < best.peak_rate_ratio) best = {period, gait.duty, v, worst, j};
      if (worst <= gait.rate_budget) return best;
    }
  }
  return best;
}

}  // namespace mloco::locomotion::quadruped
