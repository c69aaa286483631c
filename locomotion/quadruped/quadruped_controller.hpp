#pragma once
// Mode "quadruped": knuckle-walking on both knuckles and both soles, by joint torques through the
// PD layer only. Built from core's hierarchical behaviour controller: one behaviour coordinator per
// gait phase of a trot ("pair_a": left fore and right hind swing, "pair_b": right fore and left
// hind), behaviours per limb group (the swinging pair's lift and stride, the standing pair's
// stance), each a cubic-spline primitive shaped by its activation and timing coefficients (paper
// eq. 1-4). The primitives give each limb a normalised stride position and a lift; the controller
// scales them into knuckle and sole positions about the knuckle stance (knuckle_stance.hpp) for
// the commanded speed and yaw rate, adds balance feedback from the RobotState (the trunk's
// measured tilt levels it by lengthening the limbs on the low side; the stance puts the COM on the
// support diagonals), and solves each limb's inverse kinematics. Steering: to a goal point (turn
// on the spot when it lies far off the heading, then along an arc), or along a heading for a
// distance (backward for a negative distance: facing the heading, the same trot with the strides
// reversed; also to a goal point close behind), then an optional final heading. Fails with Fell
// when the trunk tilts too far.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/hierarchical_controller.hpp"
#include "locomotion/mode_controller.hpp"
#include "locomotion/mode_registry.hpp"
#include "locomotion/quadruped/knuckle_stance.hpp"
#include "locomotion/quadruped/quadruped_params.hpp"
#include "locomotion/quadruped/swing_timing.hpp"
#include "locomotion/walking/fall_detector.hpp"

namespace mloco::locomotion::quadruped {

/// The learnable coefficients of the gait (paper: activation r and relative timing tau), in this
/// order: swing lift r, swing stride r, swing lift tau. 1 = as designed.
constexpr int kCoefficients = 3;

class QuadrupedController : public ModeController {
 public:
  /// Walks to the ground goal of `goal` (has_target/target, or heading/distance; final_heading;
  /// speed, 0 = the params' default). InputError for a speed beyond the params' max_speed.
  explicit QuadrupedController(const ModeGoal& goal, QuadrupedParams params = QuadrupedParams::defaults(),
                               Eigen::VectorXd coefficients = Eigen::VectorXd::Ones(kCoefficients));

  /// The knuckle stance of `model` for the default params (the start posture of the mode).
  static Stance defaultStance(const robots::RobotModel& model);
  const Stance& stance() const { return stance_; }
  /// The commanded forward speed [m/s] and yaw rate [rad/s] of the latest update.
  double commandedSpeed() const { return v_; }
  double commandedYawRate() const { return w_; }
  /// The gait timing planned from the joint rate limits at configure (swing_timing.hpp).
  const GaitTiming& timing() const { return timing_; }

 protected:
  void onConfigure(const ModeContext& context) override;
  Precondition onCanActivate(const RobotState& state) const override;
  void onActivate(const RobotState& state, const Handover& handover) override;
  ModeResult onUpdate(const ControlInput& input, ControlOutput& out) override;

 private:
  /// The period, duty and speed from the joint rate limits (swing_timing.hpp).
  void planTiming();
  void buildGait();
  void schedule(double t);
  /// Whether the ground at and `look_ahead` ahead of the COM is rough by the map.
  bool roughAhead(const RobotState& state) const;
  /// Target speed and yaw rate from the goal; sets done_ when the goal is reached.
  void steer(const RobotState& state, double& v, double& w);
  /// Whether the goal point lies close behind (steering.backward_reach): walked to backward.
  bool goalJustBehind(const RobotState& state) const;
  /// The distance [m] from p to the nearest wall's face (infinite without walls).
  double wallDistance(const Eigen::Vector2d& p) const;
  /// Whether a turn on the spot at the COM would sweep into a wall while the way ahead (along
  /// `heading`, the body's half width either side) is clear: then it walks on out of the circle.
  bool walkOutOfSweep(const Eigen::Vector2d& com, const Eigen::Vector2d& heading) const;
  void limbTargets(const RobotState& state, double dt, Eigen::VectorXd& q);
  /// The height [m] of the ground the world holds at `p` (flat ground, patches, ramps; the
  /// highest), or nullopt where it holds none.
  std::optional<double> groundHeight(const Eigen::Vector2d& p) const;
  /// Per limb, how much higher [m] the ground under it lies than the mean under the four (the
  /// limbs reach it: slopes and steps of the world).
  std::array<double, kLimbs> groundOffsets(const RobotState& state) const;
  /// The toe-up pitch [rad] a sole takes to lie on the world's ground at its target (the level
  /// frame's `target`): the grade under its length along the heading; 0 for the knuckles.
  double solePitch(const RobotState& state, int l, const Eigen::Vector3d& target) const;
  /// The gain scales: compliance among the four contacts, softer ankles and shoulder rolls.
  void gains(ControlOutput& out) const;

  ModeGoal goal_;
  QuadrupedParams params_;
  Eigen::VectorXd coefficients_;
  double speed_ = 0.0;
  std::unique_ptr<QuadrupedKinematics> kin_;
  std::unique_ptr<walking::FallDetector> fall_;
  std::unique_ptr<core::HierarchicalController> gait_;
  Stance stance_;
  GaitTiming timing_;
  GaitParams designed_gait_;  ///< the params' gait, before planTiming
  Handover from_;
  Eigen::VectorXd q_gait_, q_prev_;
  bool has_prev_ = false;
  double gait_start_ = 0.0, phase_start_ = 0.0;
  int phase_ = 0;
  double v_ = 0.0, w_ = 0.0;
  double roll_ = 0.0, pitch_ = 0.0;
  /// The stance, gains and timing for uneven ground (`uneven`) and for rough ground's step height
  /// (`rough`), and the gait built on them.
  void setUpGait(bool uneven, bool rough);
  /// The walk's way (the COM, its via points, its end), empty for a walk without an end.
  std::vector<Eigen::Vector2d> way(const RobotState& state) const;
  /// Whether uneven ground (rough areas, patches, ramps; only rough areas with `rough_only`) lies
  /// within TerrainParams::path_margin of `way`.
  bool unevenNear(const std::vector<Eigen::Vector2d>& way, bool rough_only) const;
  bool uneven_ = false, rough_gait_ = false;  ///< what the gait is set up for
  std::vector<world::Rect> rough_;  ///< the map's rough areas
  /// The world's flat ground, raised patches and ramps (with their footing bases), for the height
  /// of the ground under each limb.
  world::GroundSpec ground_;
  std::vector<world::PatchSpec> patches_;
  std::vector<std::pair<world::RampSpec, double>> ramps_;
  std::vector<world::WallSpec> walls_;  ///< the map's walls
  double sweep_radius_ = 0.0;           ///< [m] of a turn on the spot (steering.turn_clearance)
  double half_width_ = 0.0;             ///< [m] of the stance, with the same clearance
  bool on_rough_ = false;               ///< the robot is on (or about to be on) rough ground
  double attitude_gain_ = 0.0;          ///< in force, blended between flat and rough
  double walk_gain_ = 1.0;  ///< the walking PD gain scale (balance's, or terrain's on uneven maps)
  bool filter_started_ = false;
  Eigen::Vector2d origin_{0.0, 0.0};  ///< where a heading goal's line starts [m]
  bool arrived_ = false;              ///< at the goal point or distance: turning or stopping
  std::size_t next_via_ = 0;          ///< the goal's first via point not passed yet
  double sense_ = 1.0;  ///< 1 walking forward, -1 backward (a negative goal distance, a goal just behind)
  bool done_ = false;
};

}  // namespace mloco::locomotion::quadruped
