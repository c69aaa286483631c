#pragma once
// Brachiation by the hierarchical behaviour controller (paper Fig. 10): coordinator "preliminary
// swing" (leg swing, body rotation 1) pumps the pendulum until its amplitude suffices; coordinator
// "locomotion" (leg stretch, body rotation 2, body lift, arm reaching; primitives from
// brachiation_params.yaml) carries the free hand to the next branch. The free gripper is armed so it
// closes when the hand reaches the branch; the trailing hand lets go only after the free arm's force
// sensor confirms the catch. With several gaps a "secondary swing" (the latter half of the
// preliminary swing) follows each catch. A mode on the locomotion contract (mode_controller.hpp).
#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/hierarchical_controller.hpp"
#include "locomotion/brachiation/brachiation_params.hpp"
#include "locomotion/mode_controller.hpp"
#include "world/hook_geometry.hpp"

namespace mloco::locomotion::brachiation {

/// The six learned coefficients (r3, r4, r5, r6, t3, t4) of the locomotion coordinator.
constexpr int kCoefficientCount = 6;
/// Learner entry i -> behaviour and kind, as the parameters name them.
std::vector<std::string> coefficientNames(const BrachiationParams& params = BrachiationParams::defaults());

/// One gap: from the branch both (or the support) hand(s) hold to the next branch.
struct Gap {
  int from_branch = -1;
  int to_branch = -1;
  robots::Side support = robots::Side::Right;  ///< side that stays
  robots::Side free = robots::Side::Left;      ///< side that reaches
};

/// The gaps between consecutive `branches` (world indices), hands alternating, `first_free`
/// reaching first.
std::vector<Gap> gapsAlong(const std::vector<int>& branches, robots::Side first_free);

/// Events of one episode, in simulated time [s] (NaN when it did not happen).
struct BrachiationEvents {
  std::vector<double> release;     ///< free hand opened, per gap
  std::vector<double> catch_time;  ///< free hand closed on the target, per gap
  std::vector<double> confirmed;   ///< force sensor confirmed, trailing hand opened, per gap
  double locomotion_start = 0.0;   ///< first locomotion coordinator start
};

class BrachiationController : public ModeController {
 public:
  /// `gaps` in order; `coefficients[g]` are the six coefficients of gap g (all 1 = as designed).
  BrachiationController(Style style, std::vector<Gap> gaps, std::vector<Eigen::VectorXd> coefficients,
                        const BrachiationParams& params = BrachiationParams::defaults());

  /// The gap whose swing has just reached the required amplitude (its locomotion starts at the
  /// next update), -1 otherwise. A learning run snapshots the simulation at this point.
  int readyGap() const { return ready_gap_; }
  /// What a run that passes the point where a swing became ready has in force there: the desired
  /// joint positions [rad], the knee floor per gap and the floor in force then [rad].
  struct ReadyPoint {
    Eigen::VectorXd q_des;
    std::vector<double> knee_floors;
    double floor_now = 0.0;
    bool at_catch = false;  ///< the locomotion starts at a catch's confirmation (no secondary swing)
  };
  /// Skips the swing: locomotion of gap `gap` starts at time t from `at` (used after restoring a
  /// snapshot taken when readyGap() == gap, with the readyPoint() of that run), so that the trial
  /// is the motion of the run through that point. Earlier gaps count as done. Call before
  /// activation.
  void startLocomotionAt(double t, const ReadyPoint& at, int gap = 0);
  /// When the last swing became ready.
  const ReadyPoint& readyPoint() const { return ready_; }
  const Eigen::VectorXd& readyDesired() const { return ready_.q_des; }
  /// Replaces the coefficients of gap g (before its locomotion starts).
  void setCoefficients(int gap, const Eigen::VectorXd& r);

  int gapsDone() const { return gaps_done_; }
  const BrachiationEvents& events() const { return events_; }
  const std::vector<Gap>& gaps() const { return gaps_; }
  /// Back-extreme swing angles measured by the tracker during the swings [rad].
  const std::vector<double>& swingAmplitudes() const { return amplitudes_; }
  const core::HierarchicalController& behaviours() const { return *hc_; }

 protected:
  void onConfigure(const ModeContext& context) override;
  Precondition onCanActivate(const RobotState& state) const override;
  void onActivate(const RobotState& state, const Handover& handover) override;
  ModeResult onUpdate(const ControlInput& input, ControlOutput& out) override;

 private:
  enum class Phase { Swing, Locomotion, Caught, Done, Failed };
  struct Tick;  ///< what one update knows and has commanded so far
  /// The designed swing cycle of gap `gap` for a hip, knee or shoulder yaw (over one period).
  core::CubicSpline swingCurve(int gap, robots::JointRole role) const;
  /// Joint j's primitive over [0, T]: from the desired position and velocity in force into
  /// `curve` from its time `from` [s] on.
  core::CubicSpline blendInto(int j, const core::CubicSpline& curve, double from, double T) const;
  /// Starts a swing cycle of the current gap at t [s] from the fraction `from` of the cycle,
  /// blending from the desired positions in force when `blend` (else the designed cycle).
  void startSwingCycle(double t, double from, bool blend);
  /// The "approach" coordinator from q0_ to the preliminary swing's first posture; its duration [s]
  /// (0: none needed).
  double buildApproach();
  /// The leg swing's hip pitch of gap `gap` at cycle phase `phase` [rad].
  double swingHip(int gap, double phase) const;
  /// Per gap, the knee floor below low branches (leg_clearance.hpp) [rad]; empty with `why` set
  /// when a branch is too low to swing below at all.
  std::vector<double> kneeFloors(const RobotState& state, std::string* why) const;
  Eigen::Vector3d gripOn(int branch, const Eigen::Vector3d& grip, int held) const;
  void applyKneeFloor(double dt, ControlOutput& out);
  void buildLocomotion(int gap);
  /// Behaviour "open_hook" of coordinator `c`: gap `gap`'s free finger from its desired position
  /// to its open stop, when it is not there (grasp.finger_open_rate).
  void addOpenHook(int gap, core::BehaviourCoordinator& c);
  /// Gap `gap`'s coefficient of `kind` for `behaviour` (its base name); 1 when none is learned.
  double coefficient(int gap, const std::string& behaviour, core::CoefficientRef::Kind kind) const;
  /// Joint j's primitive `y` for a window opening s0 [s] before its coordinator starts (tau < 1)
  /// with activation r: unchanged, except that from the start it departs from y(0) at rest.
  core::CubicSpline retimedFrom(int j, const core::CubicSpline& y, double s0, double r) const;
  /// Shoulder pitch and elbow [rad] at which the arm that let go (gap `gap`'s free arm) holds its
  /// open hook straight below the support's branch, the style's `free_hook_clearance` clear of it.
  Eigen::Vector2d freeArmFold(int gap) const;
  /// What "from" means past a primitive's first knot for joint `role` on `side` in gap `gap`: the
  /// start value `start` [rad], or for a later gap's folded free arm the straight hanging posture.
  double restingAt(int gap, robots::Side side, robots::JointRole role, double start) const;
  void buildArmReturn(int gap);
  void beginLocomotion(double t);
  bool swingExtreme(const RobotState& state, double* amplitude);
  ModeResult updateSwing(Tick& tick);
  ModeResult updateLocomotion(Tick& tick);
  ModeResult updateCaught(Tick& tick);
  void beginNextGap(double t);
  /// Swing angle of the body about the hand that has just caught [rad] (< 0: behind the branch).
  double swingAngleAbout(const RobotState& state, robots::Side hand) const;
  /// The next gap's locomotion from the confirmation of this catch on (the style's continue_at_catch):
  /// the tick becomes the next gap's ready point, as after a secondary swing.
  void continueAtCatch(Tick& tick);
  /// The free arm's inverse-kinematics correction of the reach (ReachServo), or its fade-out.
  void updateServo(const Tick& tick);
  /// Joint correction [rad] that moves the target branch toward the middle of the free hook.
  Eigen::Vector2d servoStep(const RobotState& state, const ReachServo& rs) const;
  /// Joint errors (shoulder pitch, elbow) that bring the hook's grip point to goal across axis.
  Eigen::Vector2d reachStep(const RobotState& state, int hook_link, std::array<int, 2> joints,
                            const Eigen::Vector3d& goal, const Eigen::Vector3d& axis, double damping) const;
  int q(robots::Side side, robots::JointRole role) const { return semantics_->q(side, role); }
  double duration() const { return params_.design(style_).duration; }

  Style style_;
  std::vector<Gap> gaps_;
  std::vector<Eigen::VectorXd> coefficients_;
  BrachiationParams params_;
  const robots::RobotSemantics* semantics_ = nullptr;
  const world::WorldSpec* world_ = nullptr;
  std::array<int, 2> hand_marker_{-1, -1};  ///< tracker marker at each hook
  const robots::RobotModel* model_ = nullptr;
  std::array<int, 2> hook_link_{-1, -1};       ///< link of each hook's grip frame
  std::array<world::HookGeometry, 2> hooks_;   ///< each hook's enclosure
  Eigen::VectorXd velocity_limit_;             ///< per joint [rad/s]
  Eigen::VectorXd servo_offset_, servo_rate_;  ///< reach correction added to the desired [rad], [rad/s]
  Eigen::VectorXd fade_from_;                  ///< offset when its fade-out began
  double fade_start_ = -1.0;                   ///< [s]; < 0: not fading
  Eigen::VectorXd q0_;
  std::unique_ptr<core::HierarchicalController> hc_;

  Phase phase_ = Phase::Swing;
  int gap_ = 0;
  int gaps_done_ = 0;
  int ready_gap_ = -1;
  int pending_gap_ = 0;
  bool start_pending_ = false;
  double pending_start_ = 0.0;
  ReadyPoint ready_;
  double loco_start_ = 0.0;
  double force_since_ = -1.0;
  double caught_at_ = -1.0;
  int cycles_ = 0;
  int swing_cycle_ = 0;     ///< swing cycles started in this gap
  std::string swing_name_;  ///< the coordinator of the current swing cycle
  bool returning_ = false;  ///< this gap's arm_return coordinator exists
  bool armed_ = false;
  std::size_t frames_seen_ = 0;
  double last_extreme_ = -1e9;
  mutable std::vector<double> knee_floor_;  ///< per gap [rad] (set when activation is checked)
  double floor_now_ = 0.0;                  ///< [rad] the floor in force, moving toward the gap's
  double swing_from_ = 0.0;                 ///< [s] when the preliminary swing starts (after the approach)
  std::vector<double> theta_;               ///< swing angle per tracker frame of the current swing [rad]
  std::vector<double> amplitudes_;
  BrachiationEvents events_;
};

}  // namespace mloco::locomotion::brachiation
