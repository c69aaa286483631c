#pragma once
// Mode "biped": walks on the two soles to a point on the ground (or along a heading) and stops.
//
// Built like the brachiation controller on core's hierarchical behaviour framework: a coordinator
// per gait phase ("stand_up", "swing_left", "swing_right") sends activation and timing to one
// behaviour per limb group ("posture", "left_leg", "right_leg") whose cubic-spline primitives shape
// the posture blend and each swing foot's progress and lift. Under it a dynamic balance layer
// plans the COM as a linear inverted pendulum through its divergent component of motion (DCM, the
// capture point) over the coming footholds, and closes the loop on the measured COM, its velocity
// and the soles' measured centre of pressure: the ankle strategy shifts the commanded COM against
// the DCM error, and the swing foot lands where the predicted end-of-step DCM asks (step
// adjustment). Closed-form leg kinematics turn the commanded pelvis and soles into joint angles;
// the arms swing against the legs. Every length comes from the model (leg lengths, hip spacing,
// foot size, COM height); the tunables are the embedded biped_params.yaml.
//
// The model has no hip yaw: the soles always share the pelvis's yaw, so the mode walks in any
// direction in the ground plane (forward, backward, sideways, diagonally) without turning. It turns
// on the spot only by sliding on both soles: a ratchet of the raised arms' shoulder yaw (slow
// stroke, hard stop, slow return) hands the arms' angular momentum to the body.
#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "core/hierarchical_controller.hpp"
#include "locomotion/biped/biped_params.hpp"
#include "locomotion/biped/leg_kinematics.hpp"
#include "locomotion/mode_controller.hpp"

namespace mloco::locomotion::biped {

/// Where to walk: a point, or a direction (and how far; 0 = no end).
struct WalkGoal {
  bool has_target = false;
  Eigen::Vector2d target{0.0, 0.0};  ///< [m] in W, the COM's goal
  double heading = 0.0;              ///< [rad] in W, without a target
  double distance = 0.0;             ///< [m] along heading; 0 = walk on
  double speed = 0.0;                ///< [m/s]; 0 = params.speed
  std::vector<Eigen::Vector2d> via;  ///< [m] in W, points passed on the way to the target, in order
  double via_radius = 0.3;           ///< [m] a via point counts as passed this near the COM
  /// [rad] in W: at the goal, turn on the spot to this heading (NaN: keep the heading walked in)
  double final_heading = std::numeric_limits<double>::quiet_NaN();
};

/// Figures of the walk so far.
struct WalkStats {
  int steps = 0;                ///< swing phases started
  double max_dcm_error = 0.0;   ///< [m] |measured - reference DCM|
  double max_tilt = 0.0;        ///< [rad] of the trunk from upright
  double walking_since = -1.0;  ///< [s] time the first step started (-1: not yet)
  int turn_strokes = 0;         ///< fast arm strokes of the turn on the spot
  double turn_started = -1.0;   ///< [s] the turn began raising the arms (-1: no turn)
  double turn_ended = -1.0;     ///< [s] the arms were down again
};

class BipedController : public ModeController {
 public:
  explicit BipedController(WalkGoal goal, BipedParams params = BipedParams::defaults());

  const WalkStats& stats() const { return stats_; }
  /// COM height of the walking posture [m] and the pendulum's omega [1/s] (after configure).
  double comHeight() const { return z_c_; }
  double omega() const { return omega_; }
  const BipedParams& params() const { return params_; }

 protected:
  void onConfigure(const ModeContext& context) override;
  Precondition onCanActivate(const RobotState& state) const override;
  void onActivate(const RobotState& state, const Handover& handover) override;
  ModeResult onUpdate(const ControlInput& input, ControlOutput& out) override;

 private:
  enum class Phase { StandUp, Walk, Settle, Turn };
  enum class TurnStage { Raise, Fast, Hold, Return, Lower };

  void buildBehaviours();
  void checkParams() const;
  ModeResult fallCheck(const RobotState& s);
  void beginPhase(double t, const RobotState& s);
  void touchDown(int side, const RobotState& s);
  void settle();
  bool turnNeeded(const RobotState& s) const;
  double headingError(const RobotState& s) const;
  void startTurnStage(TurnStage stage, double t);
  void nextStroke(double t, const RobotState& s);
  void turn(double t, const RobotState& s);
  void startSupport(double t);
  void planFootholds();
  void planStep(const RobotState& s);
  Eigen::Vector2d desiredStep(const RobotState& s) const;
  Eigen::Vector2d foothold(int side, const Eigen::Vector2d& stance, const Eigen::Vector2d& step) const;
  void balance(const ControlInput& in, const RobotState& s);
  void adjustSwing(double left, const RobotState& s, const Eigen::Vector2d& xi);
  Eigen::Vector2d measuredCop(const RobotState& s) const;
  Eigen::Vector3d soleTarget(int side) const;
  void legs(double blend, double t, Eigen::VectorXd& q) const;
  double solePitch(int side) const;
  double levelling(int side, double t) const;
  double trunkTorque(double angle, double rate) const;
  void arms(double blend, Eigen::VectorXd& q) const;
  void supportTorques(const RobotState& s, ControlOutput& out);
  void legTorques(int side, const std::vector<Eigen::Isometry3d>& X, const Eigen::Vector2d& cop,
                  const Eigen::Vector3d& force, ControlOutput& out) const;
  Eigen::Vector2d clampToFoot(int side, const Eigen::Vector2d& p) const;
  Eigen::Vector2d toBody(const Eigen::Vector2d& v) const;
  Eigen::Vector2d toWorld(const Eigen::Vector2d& v) const;

  WalkGoal goal_;
  BipedParams params_;
  const robots::RobotModel* model_ = nullptr;
  BipedGeometry geo_;
  double dt_ = 0.001;
  double z_c_ = 0.0, omega_ = 0.0, decay_ = 0.0;  ///< COM height, sqrt(g/z_c), e^{-omega T}
  double width_ = 0.0, min_width_ = 0.0;          ///< nominal and least sole spacing [m]
  double pelvis_height_ = 0.0;                    ///< root above the ground, walking [m]
  std::unique_ptr<core::HierarchicalController> hc_;
  WalkStats stats_;

  // Activation state.
  Handover from_;
  Eigen::VectorXd ik_start_;                    ///< the legs' first IK solution (blend offset)
  double ground_ = 0.0;                         ///< [m] under the pelvis: the soles' mean height, filtered
  std::array<double, 2> foot_z_{0.0, 0.0};      ///< [m] height of each planted sole, sensed at touch-down
  double grade_ = 0.0;                          ///< ground rise per metre along the heading, estimated
  double swing_z_ = 0.0;                        ///< [m] the swing sole's target height
  std::array<double, 2> foot_pitch_{0.0, 0.0};  ///< [rad] of each planted sole about the body's y axis
  double swing_pitch_ = 0.0;                    ///< [rad] the swing sole's at its target
  double start_height_ = 0.0;                   ///< root height at the handover [m]
  Eigen::Vector2d com_start_{0.0, 0.0};
  Eigen::Vector2d goal_point_{0.0, 0.0};
  bool has_end_ = false;
  std::size_t next_via_ = 0;  ///< the goal's first via point not passed yet

  // Gait state.
  Phase phase_ = Phase::StandUp;
  double phase_start_ = 0.0;
  double yaw_ = 0.0;  ///< pelvis yaw, measured [rad]
  int stance_ = -1;   ///< side index on the ground alone, -1 both
  int last_stance_ = 1;
  std::array<Eigen::Vector2d, 2> feet_;  ///< planted (or lift-off) sole points in W
  Eigen::Vector2d swing_nominal_{0.0, 0.0}, swing_target_{0.0, 0.0}, adjust_{0.0, 0.0};
  Eigen::Vector2d step_{0.0, 0.0};     ///< the step vector in body axes [m]
  std::vector<Eigen::Vector2d> plan_;  ///< CoP points: this phase, then the coming ones
  Eigen::Vector2d xi_end_{0.0, 0.0}, xi_ref_{0.0, 0.0}, x_ref_{0.0, 0.0}, x_cmd_{0.0, 0.0};
  Eigen::Vector2d com_offset_{0.0, 0.0};  ///< COM minus root, horizontal, filtered
  Eigen::Vector2d xi_jump_{0.0, 0.0};     ///< reference DCM step at a replan, decaying [m]
  bool replanned_ = false;
  Eigen::Vector2d tilt_{0.0, 0.0};               ///< trunk roll, pitch in the yaw frame [rad]
  Eigen::Vector2d trunk_rate_{0.0, 0.0};         ///< their rates (approx.) [rad/s]
  std::array<double, 2> landed_at_{-1.0, -1.0};  ///< [s] when each sole last touched down
  Eigen::Vector2d cop_des_{0.0, 0.0};            ///< the CoP the support torques ask for [m] in W
  double weight_ = 0.0;                          ///< the soles' total load, slowly filtered [N]
  double share_ = 0.5;                           ///< of the load on the left sole
  bool stopping_ = false;
  Eigen::VectorXd q_prev_, qd_filt_;

  // Turn on the spot.
  TurnStage turn_stage_ = TurnStage::Raise;
  double stage_start_ = 0.0;
  double arm_end_ = -1.0;     ///< the arms' yaw at the end they rest at, in units of turn_stroke (+-1)
  double stroke_dir_ = 1.0;   ///< the fast stroke's direction (+1: the body turns left)
  double arm_raise_ = 0.0;    ///< 0..1 blend into the raised, straight arms
  double arm_yaw_off_ = 0.0;  ///< [rad] shoulder yaw of both arms
  double stroke_rate_ = 0.0;  ///< [rad/s] the coming fast stroke's end rate
  double stroke_yaw_ = 0.0;   ///< [rad] the body's yaw when the last fast stroke began
  double stroke_gain_ = 0.0;  ///< [rad per (rad/s)^2] turn per fast stroke over its rate squared, measured
  bool turn_done_ = false;
};

}  // namespace mloco::locomotion::biped
