#pragma once
// The tunables of the biped walking mode, from the embedded locomotion/biped/biped_params.yaml
// (strictly validated: unknown keys and out-of-range values are refused, naming the field).
#include <string>

namespace mloco::core {
class YamlNode;
}

namespace mloco::locomotion::biped {

struct BipedParams {
  double ramp_time = 0.0;        ///< [s] handed-over posture to walking posture, > 0
  double leg_extension = 0.0;    ///< hip-ankle distance / (thigh + shank), in (0.5, 0.99)
  double step_time = 0.0;        ///< [s] one single-support phase, > 0
  double lift_height = 0.0;      ///< [m] swing clearance, > 0
  double speed = 0.0;            ///< [m/s] default walking speed, > 0
  double max_step_length = 0.0;  ///< [m] along the heading, > 0
  double max_side_step = 0.0;    ///< [m] sideways per step, >= 0
  double max_step_change = 0.0;  ///< [m] step-to-step change of the step vector, > 0
  double foot_gap = 0.0;         ///< [m] least lateral gap between the soles, >= 0
  double step_width = 0.0;       ///< [m] sole-centre spacing across the heading; 0 = the hip spacing
  double ankle_gain = 0.0;       ///< COM shift per DCM error, >= 0
  double cop_gain = 0.0;         ///< [1/s] DCM error feedback into the desired CoP, >= 0
  double trunk_stiffness = 0.0;  ///< hip torque per trunk tilt, in units of weight x COM height per rad, >= 0
  double trunk_damping = 0.0;    ///< the same per tilt rate [s], >= 0
  double step_gain = 0.0;        ///< swing target shift per predicted DCM error, >= 0
  double max_step_adjust = 0.0;  ///< [m] per axis, >= 0
  double freeze_fraction = 0.0;  ///< of the swing, in (0, 1]
  double arm_swing = 0.0;        ///< [rad], >= 0
  double arm_abduction = 0.0;    ///< [rad], >= 0
  double elbow_bend = 0.0;       ///< [rad] the elbows are held at, in [0, 2.4]
  double arm_yaw = 0.0;          ///< [rad] shoulder yaw turning the forearms in, in [0, 1]
  double sole_grade = 0.0;       ///< weight of the loaded sole's pitch in the ground grade, in [0, 1]
  double goal_tolerance = 0.0;   ///< [m], > 0
  double settle_time = 0.0;      ///< [s], > 0
  double fall_tilt = 0.0;        ///< [rad], in (0, pi/2)
  double fall_height = 0.0;      ///< ratio, in (0, 1)
  // Turning on the spot: a ratchet of the raised arms' shoulder yaw (docs/biped-walking.md).
  double turn_arm_roll = 0.0;      ///< [rad] shoulder roll raising the straight arms out sideways, in [0, 2]
  double turn_stroke = 0.0;        ///< [rad] shoulder yaw either side of the middle of a stroke, in (0, 1.2]
  double turn_arm_rate = 0.0;      ///< [rad/s] shoulder yaw rate at the end of the fast stroke, > 0
  double turn_brake_time = 0.0;    ///< [s] the fast stroke's stop, > 0
  double turn_return_time = 0.0;   ///< [s] the slow return stroke, > 0
  double turn_hold_time = 0.0;     ///< [s] after the stop, while the body slides and comes to rest, >= 0
  double heading_tolerance = 0.0;  ///< [rad] of the final heading at which the turn ends, > 0

  /// The embedded locomotion/biped/biped_params.yaml.
  static BipedParams defaults();
  /// `base` with the keys of `node` (the `biped:` map) applied; unknown keys and values out of
  /// range are refused (core::InputError naming `biped.<key>`).
  static BipedParams read(const core::YamlNode& node, BipedParams base);
  /// Parses a whole parameter file's text (one `biped:` map) over the defaults.
  static BipedParams parse(const std::string& text, const std::string& source);
};

}  // namespace mloco::locomotion::biped
