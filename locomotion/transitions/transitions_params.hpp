#pragma once
// Tunables of the ground transitions (biped_to_quadruped, quadruped_to_biped, get_up): the embedded
// locomotion/transitions/transitions_params.yaml, strictly read (unknown keys refused). The
// postures themselves come from the model; these shape the motion between them.
#include <string>

namespace mloco::core {
class YamlNode;
}

namespace mloco::locomotion::transitions {

/// When a transition has succeeded: its end posture held statically.
struct SettleParams {
  double time = 0.5;             ///< [s] held this long
  double max_com_speed = 0.05;   ///< [m/s]
  double max_joint_rate = 0.5;   ///< [rad/s]
  double support_margin = 0.02;  ///< [m] COM ground point outside the contacts' hull, at most
  double timeout = 1.5;          ///< [s] after the last phase
};

struct BipedToQuadrupedParams {
  double lean_time = 1.2;
  double arm_lead = 0.35;     ///< share of the lean the arms finish early, in [0, 0.9]
  double reach_below = 0.03;  ///< [m]
  double step_time = 0.5;
  double step_height = 0.03;  ///< [m]
  double max_tilt = 1.2;      ///< [rad]
};

struct QuadrupedToBipedParams {
  double step_shift = 0.04;  ///< [m]
  double step_time = 0.5;
  double step_height = 0.03;  ///< [m]
  double shift_time = 1.0;
  double crouch_extension = 0.7;  ///< in (0.3, 0.99)
  double rise_time = 1.0;
  double ankle_gain_scale = 0.5;  ///< on the ankles' PD gains while rising and settling
  double balance_gain = 1.0;      ///< [rad/m] ankle pitch per COM error over the soles
  double balance_damping = 0.3;   ///< [rad s/m] ankle pitch per COM speed
  double max_tilt = 1.2;
};

struct GetUpParams {
  double push_time = 1.2;
  double push_pitch = 1.1;    ///< [rad] trunk from vertical after the push
  double hip_height = 0.06;   ///< [m] root above the ground while the legs lie
  double hand_ahead = 0.1;    ///< [m] knuckles ahead of the shoulders
  double reach_below = 0.03;  ///< [m]
  double tuck_time = 1.5;
  double tuck_pitch = 1.6;      ///< [rad] trunk from vertical with the legs folded under
  double tuck_extension = 0.7;  ///< hip-to-ankle distance / leg length, folded
  double stance_time = 1.2;
  double roll_time = 1.0;  ///< [s] of the roll's plant and of its push
  double overhead = 2.9;   ///< [rad] shoulder pitch of the arm that goes overhead while rolling
  double plant_hip = 1.0;  ///< [rad] hip flexion and knee flexion of the leg that plants its sole
  double plant_knee = 2.0;
  double push_hip = 0.2;  ///< [rad] hip extension and knee flexion when that leg has pushed
  double push_knee = 1.0;
  double far_hip = 0.3;        ///< [rad] hip extension of the other leg (its toes pointed)
  double over_time = 0.6;      ///< [s] the arm forward and the leg straight, on the side
  double over_elbow = 0.2;     ///< [rad]
  double release_time = 0.8;   ///< [s] the arm folds off the ground
  double release_elbow = 1.8;  ///< [rad]
  double release_yaw = 0.3;    ///< [rad] shoulder yaw, outward
  double front_angle = 0.8;    ///< [rad] turn from face down up to which the body counts as on its front
  double back_angle = 2.4;     ///< [rad] turn from face down from which it counts as on its back
  double face_down_angle =
      0.8;                  ///< [rad] after a roll the push starts once the turn from face down is below this
  double half_angle = 1.3;  ///< [rad] turn from face down below which a side counts as half-way to the front
  double side_time = 1.0;   ///< [s] on a side: the upper limbs forward, the lower arm overhead
  /// [rad] trunk tilt from vertical up to which a body with both soles and a knuckle down still
  /// stands (a "fall" that was a link touching a wall): only the stance phase
  double standing_tilt = 1.2;
  double gain_scale = 1.0;
  /// Attempts in all: after one that fails (the face not down for the push, the stance not
  /// settling) the next starts from how the body lies then.
  int attempts = 1;
};

struct TransitionsParams {
  double rate_budget = 0.6;  ///< in (0, 1]
  SettleParams settle;
  BipedToQuadrupedParams biped_to_quadruped;
  QuadrupedToBipedParams quadruped_to_biped;
  GetUpParams get_up;

  /// The embedded transitions_params.yaml.
  static TransitionsParams defaults();
  /// `base` with the keys of `node` (the `transitions:` map) applied; InputError naming the key
  /// for an unknown key or a value out of range.
  static TransitionsParams read(const core::YamlNode& node, TransitionsParams base);
};

}  // namespace mloco::locomotion::transitions
