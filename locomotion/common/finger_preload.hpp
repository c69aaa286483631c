#pragma once
// The hooks' fingers commanded open are pressed against their open stop (ODE's stop constraint
// holds them there), so an impact on the palm or the finger (the hand meeting a branch, a fall)
// carries the finger along with the hand instead of swinging it on its light joint. Brachiation
// (grasp.finger_preload) and ground_to_hang's back-out (finger_preload) both call this.
#include "locomotion/mode_controller.hpp"
#include "robots/robot_model.hpp"

namespace mloco::locomotion {

/// Adds -`share` of each finger's effort limit to its feed-forward when its desired position is at
/// (or below) its open stop (the joint's lower limit).
inline void pressFingersOpen(const robots::RobotModel& model, double share, ControlOutput& out) {
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const int j = model.semantics().q(side, robots::JointRole::Gripper);
    if (j < 0) continue;
    const robots::Joint& finger = model.joints()[model.movableJoints()[j]];
    if (out.q_des[j] <= finger.lower) out.tau_ff[j] -= share * finger.effort;
  }
}

}  // namespace mloco::locomotion
