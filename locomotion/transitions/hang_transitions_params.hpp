#pragma once
// The tunables of the hang transitions (ground -> hang, hang -> ground): the embedded, strictly
// validated locomotion/transitions/hang_transitions_params.yaml (unknown keys are refused).
namespace mloco::core {
class YamlNode;
}

namespace mloco::locomotion::transitions {

/// GroundToHang: phase times [s], reach geometry in the branch frame [m], the folded legs [rad],
/// when the hang counts as still.
struct GroundToHangParams {
  double rise_time = 0.0, forward_time = 0.0;
  double servo_gain = 0.0, servo_rate = 0.0;
  double raise_time = 0.0, hook_time = 0.0, lower_time = 0.0, tuck_time = 0.0, settle_time = 0.0;
  double entry_ahead = 0.0, entry_above = 0.0, hook_ahead = 0.0, sink_crouch = 0.0;
  double tuck_crouch = 0.0;
  double shoulder_gain = 0.0, shoulder_damping = 0.0;
  double gimbal_zone = 0.0, gimbal_gain = 0.0, ankle_feedforward = 0.0, ankle_damping = 0.0;
  double still_rate = 0.0, still_time = 0.0, timeout = 0.0;
  /// A miss: the sink stops once the soles carry less than `unload_share` of the weight for
  /// `unload_time` with a hook still open; the legs go back over `unsink_time`, the hooks open
  /// once the soles carry `stand_share` of it again.
  double unload_share = 0.0, unload_time = 0.0, unsink_time = 0.0, stand_share = 0.0;
  double finger_preload = 0.0;  ///< a miss's back-out: share of a finger's effort pressing it open
  double below_axis = 0.0;  ///< [m] the grip points this far below the branch axis: past it, a miss
  double level_tolerance = 0.0;  ///< [m] the grip points this near entry_above: the hands move ahead
  double clear_ahead = 0.0;  ///< [m] both grip points this far ahead of the axis: the arms come down
};

/// HangToGround: phase times [s], leg flexes [rad], the static-stability test.
struct HangToGroundParams {
  double reach_time = 0.0, land_flex = 0.0, absorb_flex = 0.0, absorb_time = 0.0;
  double forward_time = 0.0, down_time = 0.0;
  double lift_flex = 0.0, lift_time = 0.0, clear_ahead = 0.0, clear_above = 0.0, clear_time = 0.0;
  double lift_above = 0.0;
  double servo_gain = 0.0, servo_rate = 0.0;
  double com_gain = 0.0, com_damping = 0.0, trunk_gain = 0.0, trunk_damping = 0.0, balance_ramp = 0.0;
  double hip_com_gain = 0.0, steady_time = 0.0, place_after = 0.0;
  double ankle_feedforward = 0.0, ankle_damping = 0.0, gimbal_zone = 0.0, gimbal_gain = 0.0;
  double still_speed = 0.0, still_rate = 0.0, still_time = 0.0, support_margin = 0.0, timeout = 0.0;
  double brace_min_time = 0.0, brace_time = 0.0, brace_speed = 0.0, brace_rate = 0.0;
  double wait_time = 0.0, turn_speed = 0.0, still_amplitude = 0.0;
  double brace_leg_gain = 1.0, brace_leg_ramp = 0.0;  ///< the legs' gains at a one-hand touchdown
  /// The one-hand way down (a side-hand swing is across the trunk): the standing balance in the
  /// frontal plane too (StandingBody::SideBalance).
  double side_com_gain = 0.0, side_com_damping = 0.0, side_trunk_gain = 0.0, side_trunk_damping = 0.0;
  /// The one-hand wait: share [0, 1] of the turn that faces the trunk along the landing direction
  /// (the holding shoulder's yaw turns the body about the arm), so the swing becomes sagittal.
  double face_landing = 0.0;
};

struct HangTransitionsParams {
  GroundToHangParams ground_to_hang;
  HangToGroundParams hang_to_ground;

  /// The embedded hang_transitions_params.yaml.
  static HangTransitionsParams defaults();
  /// `base` with the keys of `node` (the whole file's map) applied; unknown keys are refused,
  /// every value checked (InputError naming the field).
  static HangTransitionsParams read(const core::YamlNode& node, HangTransitionsParams base);
};

}  // namespace mloco::locomotion::transitions
