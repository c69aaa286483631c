#pragma once
// The gait's timing planned from the model so that the planned joint rates respect the motors:
// every limb's swing (the stride and lift splines of the gait) and stance are sampled, each sample
// solved by the limb's inverse kinematics, and the joint rates of that path compared with the
// URDF velocity limits. The period is lengthened (up to `max_period`) until the fastest planned
// joint stays within `rate_budget` of its limit; if no period does, the walking speed is lowered
// until one does. The duty stays as designed.
#include "locomotion/quadruped/knuckle_stance.hpp"
#include "locomotion/quadruped/quadruped_params.hpp"

namespace mloco::locomotion::quadruped {

struct GaitTiming {
  double period = 0.0;           ///< [s]
  double duty = 0.0;             ///< stance share of a limb's cycle
  double speed = 0.0;            ///< largest forward speed the timing allows [m/s]
  double peak_rate_ratio = 0.0;  ///< fastest planned joint rate over its limit, at `speed`
  int peak_joint = -1;           ///< its q index
};

/// Fastest planned joint rate over its limit for walking at `speed` [m/s] and `yaw_rate` [rad/s]
/// with `period` and `duty`, a sole lifted `step_height` (a knuckle fore_lift of it); `joint`
/// receives its q index.
double plannedRateRatio(const QuadrupedKinematics& kin, const Stance& stance, const GaitParams& gait,
                        double period, double duty, double step_height, double speed, double yaw_rate,
                        int* joint = nullptr);

/// The timing for walking at up to `speed` (and turning at up to gait.turn_rate) with steps up to
/// `step_height` high; see the file comment.
GaitTiming planGaitTiming(const QuadrupedKinematics& kin, const Stance& stance, const GaitParams& gait,
                          double step_height, double speed);

}  // namespace mloco::locomotion::quadruped
