#pragma once
// Modes "hang_to_biped" and "hang_to_quadruped": from hanging on one or both hooks, onto the feet
// in the biped stance (the semantics' `stand`) or the knuckle stance. Phases (coordinators of a
// hierarchical behaviour controller, one behaviour per limb group):
//
//   wait    one hand on the branch to come down from (the hang a brachiation's last catch
//           leaves, still swinging; a hook on another branch lets go at the start): the free arm
//           folds and turns down to horizontal in front, clear of the branch, and the holding
//           shoulder's yaw turns the trunk to face the landing direction; the reach starts
//           where the swing turns behind the holding hook (or at once when it is still)
//   reach   still holding: the legs unfold into the landing posture (crouch family hip -c,
//           knee 2c, ankle -c, slightly flexed), plumb below the hips whatever the trunk's pitch
//           (and, one hand holding, its roll)
//   brace   one hand holding at touchdown: the hand keeps holding while the legs stop where they
//           are (their gains lowered for a moment: they give) and the balance brings the COM over
//           the soles (the feet, planted ahead of the swinging body, brake it); once the stand is
//           still, the hook has lost the branch, or after `brace_time`, the release as below; a
//           hand that came off the branch in it skips `lift` and `clear`
//   release the hooks open as soon as a sole touches the ground, else at the end of the reach
//           (the robot drops onto its feet; then `absorb`: the legs give into a crouch)
//   steady  a low branch (soles down while holding): the legs stop pushing for a moment
//   lift    the legs extend until the grip points are in the hook's passage over the branch
//           (not higher: the forearm's end would catch it from below), the hands servoed on their
//           measured grip points so they do not drift back into it
//   clear   the servo takes the hands forward, out of the passage, ahead of the branch
//   forward arms down to horizontal in front (the only way past the shoulders' limits)
//   recover arms down and legs up into the stand
// After the release the COM is balanced on the measured state (StandingBody: ankle feed-forward
// and damping, ankle and hip strategy; from a one-hand hang across the trunk too). hang_to_quadruped then hands the still stand to an
// embedded biped_to_quadruped, which places the knuckles (its phases, its end test).
//
// hang_to_biped succeeds when the stand is statically stable for `still_time`: both soles on the
// ground, the COM over the support polygon of their centres of pressure, COM and trunk at rest;
// hang_to_quadruped when biped_to_quadruped succeeds. Fell when the trunk tips over, Timeout
// after `timeout` while landing (the wait and the brace not counted).
#include <Eigen/Core>
#include <memory>
#include <string>

#include "locomotion/mode_controller.hpp"
#include "locomotion/transitions/hang_phases.hpp"
#include "locomotion/transitions/hang_transitions_params.hpp"

namespace mloco::locomotion::transitions {

/// Whether the robot stands still on its support: the given end effector kinds in contact on both
/// sides, the COM's ground projection within `margin` [m] of the convex hull of their centres of
/// pressure, the COM slower than `speed` [m/s], the trunk slower than `rate` [rad/s].
bool staticallyStable(const RobotState& s, bool knuckles, double margin, double speed, double rate);

class HangToGround : public ModeController {
 public:
  /// `quadruped`: end in the knuckle stance ("hang_to_quadruped"), else in the stand.
  explicit HangToGround(bool quadruped,
                        HangToGroundParams params = HangTransitionsParams::defaults().hang_to_ground);
  /// The phase running ("" before the start).
  std::string phase() const { return phases_ ? phases_->phase() : std::string(); }
  /// World branch index to come down from (the route's last); a hook holding another branch lets
  /// go at the start. -1 (default): the branch a hook holds.
  void setBranch(int branch) { wanted_branch_ = branch; }
  /// A point on the ground [m] on the side of the branch to land on (the route's way on);
  /// without one, the side the trunk faces.
  void setLandingTarget(const Eigen::Vector2d& p) {
    landing_target_ = p;
    has_landing_ = true;
  }

 protected:
  void onConfigure(const ModeContext& context) override;
  Precondition onCanActivate(const RobotState& state) const override;
  void onActivate(const RobotState& state, const Handover& handover) override;
  ModeResult onUpdate(const ControlInput& input, ControlOutput& out) override;

 private:
  void startPhase(const std::string& name, double t, const RobotState& s);
  /// How far hook `side`'s grip point is ahead of the branch axis [m] (across it, facing side).
  double handAhead(const RobotState& s, int side) const;
  /// Whether both grip points are `clear_above` over the branch axis (the open hooks off it).
  bool handsAbove(const RobotState& s) const;
  /// The leg crouch that lifts the grip points to `lift_above` over the branch axis.
  double liftCrouch(const RobotState& s) const;
  void servoHands(const ControlInput& in, ControlOutput& out);
  Eigen::VectorXd legsFlexed(Eigen::VectorXd q, double flex) const;
  bool touchdown(const RobotState& s) const;
  /// Opens the hooks that hold a branch other than `branch_` (at the start).
  void openOtherHooks(const RobotState& s, ControlOutput& out) const;
  /// The one-hand way down: whether the braced stand may let go (COM over the soles and slow).
  bool braced(const RobotState& s) const;
  /// Horizontal unit normal of the branch towards the landing side.
  Eigen::Vector3d landingDirection(const RobotState& s) const;
  /// A one-hand hang: whether the reach may start (the swing turns behind the hook, or is still).
  bool swingTurnsBack(const RobotState& s) const;
  /// The one-hand wait: the holding shoulder's yaw target that turns the trunk to face the landing
  /// direction (`face_landing` of the turn).
  void faceLanding(const RobotState& s);
  /// The elbow flexion [rad] that folds the arm of `side` to half its length (model links).
  double foldedElbow(robots::Side side, int hook, int shoulder) const;
  /// The one-hand touchdown: the legs' hip pitch, knee and ankle pitch PD gains scaled down to
  /// `brace_leg_gain` for `brace_min_time` (ramped in and out), so the legs give instead of
  /// stopping the swinging body on stiff legs, whose push drives the holding hand up out of its
  /// hook's mouth (the hook's slip limit).
  void softenLegs(const ControlInput& in, ControlOutput& out) const;
  /// The release into the low-branch sequence (or the drop from a high one).
  void releaseHooks(const ControlInput& in, ControlOutput& out, bool down);
  /// The landing into the stand (every phase above).
  ModeResult land(const ControlInput& in, ControlOutput& out);
  /// hang_to_quadruped, once the stand is still: biped_to_quadruped takes the robot from the
  /// commands in force into the knuckle stance (its phases, its end test).
  ModeResult placeKnuckles(const ControlInput& in, ControlOutput& out);

  bool quadruped_;
  HangToGroundParams params_;
  const robots::RobotModel* model_ = nullptr;
  const world::WorldSpec* world_ = nullptr;
  int branch_ = -1;                ///< the branch held at the start
  int wanted_branch_ = -1;         ///< setBranch
  bool held_[2] = {false, false};  ///< per side: the hook holds branch_ at the start
  bool let_go_ = false;            ///< the hooks on other branches were opened
  Eigen::Vector2d landing_target_{0.0, 0.0};
  bool has_landing_ = false;
  Eigen::Vector3d landing_{1.0, 0.0, 0.0};  ///< landingDirection at the start
  double fold_[2] = {0.0, 0.0};             ///< per side: foldedElbow
  bool hooked_ = true;                      ///< a hook still held branch_ at the release
  double arm_length_[2] = {0.0, 0.0};       ///< per side: shoulder pitch axis to grip point [m]
  double hold_ahead_[2] = {0.0, 0.0};       ///< per side: the grip point ahead of the axis at the release
  double clear_from_[2] = {0.0, 0.0};       ///< ... where the clear starts
  double correction_[2] = {0.0, 0.0};       ///< per side: the hand servo's shoulder pitch offset [rad]
  std::vector<LimbGroup> groups_;
  std::unique_ptr<PhaseSequence> phases_;
  std::unique_ptr<StandingBody> body_;
  Eigen::VectorXd target_, end_posture_;
  double t0_ = 0.0;
  double still_since_ = -1.0;
  bool released_ = false;
  std::unique_ptr<ModeController> knuckles_;  ///< hang_to_quadruped: biped_to_quadruped
  bool placing_ = false;                      ///< it has taken over
  Eigen::VectorXd last_q_des_;                ///< the commands in force at the last tick
  double released_at_ = 0.0;                  ///< [s]
  double standing_since_ = -1.0;              ///< [s] the balance on the soles since (brace or release)
  double touched_at_ = -1.0;                  ///< [s] the one-hand touchdown (the brace's start)
};

}  // namespace mloco::locomotion::transitions
