#pragma once
// The tunables of the quadruped knuckle-walking mode, read from the embedded, strictly validated
// locomotion/quadruped/quadruped_params.yaml (unknown keys are refused).
namespace mloco::core {
class YamlNode;
}

namespace mloco::locomotion::quadruped {

/// How the knuckle stance is shaped (the stance itself is computed from the model's geometry).
struct StanceParams {
  double leg_extension = 0.86;   ///< hip-to-ankle distance / (thigh + shank), in (0, 1)
  double elbow_flex = 0.06;      ///< [rad]
  double hand_out = 0.04;        ///< knuckles outside the shoulders [m]
  double arm_forward = 0.06;     ///< knuckles ahead of the shoulders [m]
  double foot_forward = 0.04;    ///< soles ahead of the hips [m]
  double min_foot_width = 0.09;  ///< [m] half distance between the soles, bounds
  double max_foot_width = 0.15;
};

struct GaitParams {
  double period = 0.8;  ///< [s]
  double duty = 0.6;    ///< stance share, in (0.5, 1)
  /// [rad] the arms' elbow flex while walking (the rest stance's is StanceParams::elbow_flex): a
  /// flexed elbow lifts the knuckle with less elbow motion, so the swing is slower in the joints.
  double elbow_flex = 0.6;
  double step_height = 0.05;      ///< [m]
  double fore_lift = 0.6;         ///< the knuckles lift this share of step_height (the elbow is fast)
  double speed = 0.3;             ///< default [m/s]
  double max_speed = 0.45;        ///< [m/s]
  double turn_rate = 0.5;         ///< [rad/s]
  double acceleration = 0.4;      ///< [m/s^2]
  double yaw_acceleration = 1.0;  ///< [rad/s^2]
  double ramp_time = 0.5;         ///< [s]
  /// Swing timing from the joint rate limits (swing_timing.hpp): the planned joint rates stay
  /// within rate_budget of the URDF limits; the period grows up to max_period, else the speed falls.
  double rate_budget = 0.9;
  double max_period = 1.2;  ///< [s]
};

struct BalanceParams {
  double attitude_gain = 0.8;
  double attitude_filter = 0.03;  ///< [s]
  double ankle_gain_scale = 0.6;
  double gain_scale = 0.7;                ///< on every joint's PD gains: compliance among the four contacts
  double turn_gain_scale = 0.4;           ///< instead, when turning on the spot (blended by the speed)
  double shoulder_roll_gain_scale = 0.3;  ///< and on the shoulder rolls'
};

struct SteeringParams {
  double heading_gain = 1.5;        ///< [1/s]
  double walk_heading_error = 0.8;  ///< [rad]
  double slow_radius = 0.4;         ///< [m]
  double cross_track_gain = 1.0;    ///< [rad/m]
  double goal_tolerance = 0.08;     ///< [m]
  double heading_tolerance = 0.08;  ///< [rad]
  /// [m] beyond the stance's reach (the farthest knuckle or sole from the COM): the circle a turn
  /// on the spot sweeps; with a wall inside it and the way ahead clear, the robot first walks on
  double turn_clearance = 0.12;
  double clear_speed = 0.1;          ///< [m/s] walking on out of that circle
  double clear_heading_error = 0.4;  ///< [rad] for a turn at least this large (smaller ones steer on)
  /// [m] a goal point (without via points or a final heading) at most this far and behind the
  /// robot (more than pi - walk_heading_error off its heading) is walked to backward instead of
  /// turned to; 0 = never
  double backward_reach = 1.0;
};

/// On rough ground (the world map's rough areas, ahead by `look_ahead`) the gait steps higher and
/// lets the limbs conform instead of levelling the trunk.
struct TerrainParams {
  double rough_step_height = 0.07;  ///< [m]
  double rough_attitude_gain = 0.0;
  double rough_speed = 0.3;  ///< [m/s] at most
  /// On a map with uneven ground (rough areas, ramps or patches), for the whole episode:
  double uneven_gain_scale = 0.7;  ///< instead of BalanceParams::gain_scale
  double uneven_elbow_flex = 0.4;  ///< [rad] instead of GaitParams::elbow_flex
  double look_ahead = 0.3;         ///< [m]
  double blend_time = 0.5;         ///< [s] of the attitude gain's change
  /// [m] A walk with an end (a target, or a distance along a heading) takes the uneven settings
  /// above, and plans its timing for the rough step height, only when uneven ground lies within
  /// the stance's reach (its farthest contact from the root) plus this of its way (the COM at its
  /// start, its via points, its end); a walk without an end, when the map has uneven ground anywhere.
  double path_margin = 0.15;
};

struct QuadrupedParams {
  StanceParams stance;
  TerrainParams terrain;
  GaitParams gait;
  BalanceParams balance;
  SteeringParams steering;

  /// The embedded quadruped_params.yaml.
  static QuadrupedParams defaults();
  /// `base` with the keys of `node` (the `quadruped:` map) applied; InputError naming the key for
  /// an unknown key or a value out of range.
  static QuadrupedParams read(const core::YamlNode& node, QuadrupedParams base);
};

}  // namespace mloco::locomotion::quadruped
