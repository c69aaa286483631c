#pragma once
// Mode "ground_to_hang": from standing below a branch (the semantics' `stand`; or the knuckle
// stance, which it first rises from), hook the branch with both hands and hang from it. Phases
// (coordinators of a hierarchical behaviour controller, one behaviour per limb group):
//
//   rise   (knuckle start only) to the stand with the legs as crouched as the reach needs
//   forward arms raised forward to horizontal (in the sagittal plane: passing the shoulder pitch's
//          -90 deg with the arm out sideways would leave its weight to no joint), the ankles
//          tilting the robot back so the COM stays over the feet
//   raise  arms overhead with the hooks turned along the branch, each grip point `entry_ahead`
//          ahead of and `entry_above` above the branch axis (arm IK from the model: shoulder
//          pitch, elbow and a leg crouch, nearest straight arms), the ankles upright again; the
//          fingers open
//   hook   the hands move back over the branch (the finger passes above it) to the middle of
//          the hook; the grippers are armed. From here until it holds, each hand's place across
//          the branch is servoed on the measured grip point (the arms' motion tilts the robot
//          about its ankles by several cm at the hands, more than the hook's window)
//   sink   the knees bend: the body sinks and the branch enters the hooks, which close on it
//   tuck   both hooks hold: the legs fold up, the feet leave the ground
//   settle the arms straighten to the hanging posture with soft, damped shoulders (the swing the
//          lift-off leaves dies out); it succeeds once the trunk is still
//
// A miss backs out standing: when the soles unload during the sink with a hook still open (the
// crouch lifts the feet: the hands rest on the branch, or one hook carries the body), when the
// grip points go `below_axis` below the branch axis (past it), or when the sink ends without both
// hooks:
//   unsink the legs go back to the crouch the sink started from; the open hooks are disarmed, a
//          holding one opens once the soles carry the weight again (the feet down first); then
//          the crouch is servoed until the measured grip points are entry_above over the axis (the
//          legs first extend further while the hands still carry the body); with both hands
//          already `clear_ahead` ahead of the branch it goes on to the unraise
//   unhook the hands go back ahead of the branch (the raise's end, solved again; servoed on the
//          measured grip points, as the hook); on once both are `clear_ahead` ahead of its axis
//   unraise, lower  the raise and the forward in reverse: arms forward to horizontal, then down
//          into the stand, the COM balanced over the feet; once the trunk has been still for
//          still_time the mode fails (MissedGrasp) standing, both hooks open
// Through the back-out the open fingers are pressed on their stops (finger_preload).
//
// The reach is computed from the branch (the map in the WorldSpec), the measured trunk pose and
// the model's kinematics at the start of each reaching phase. Fails with MissedGrasp after the
// back-out above (also run when a hook has not closed 0.3 s after the sink's end, the feet
// loaded), Fell when the trunk tips over, Timeout after `timeout` (the back-out not counted).
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "locomotion/mode_controller.hpp"
#include "locomotion/transitions/hang_phases.hpp"
#include "locomotion/transitions/hang_transitions_params.hpp"

namespace mloco::locomotion::transitions {

/// Where the reach puts the arms and legs: joint values for one target.
struct ReachSolution {
  Eigen::VectorXd q;    ///< the whole posture [rad]
  double crouch = 0.0;  ///< leg flex [rad] (hip -c, knee 2c, ankle -c)
  double error = 0.0;   ///< largest residual of the grip-point targets [m]
};

class GroundToHang : public ModeController {
 public:
  /// Hooks world branch `branch` starting from `start_posture` ("stand" or "knuckle_stance").
  GroundToHang(int branch, std::string start_posture,
               GroundToHangParams params = HangTransitionsParams::defaults().ground_to_hang);

  /// The posture that puts both grip points `ahead` and `above` the branch axis [m] (branch frame)
  /// with the trunk where `state` has it, less the drop of the crouch. Public for the tests.
  ReachSolution reach(const RobotState& state, double ahead, double above) const;
  /// The phase running ("" before the start).
  std::string phase() const { return phases_ ? phases_->phase() : std::string(); }

 protected:
  void onConfigure(const ModeContext& context) override;
  Precondition onCanActivate(const RobotState& state) const override;
  void onActivate(const RobotState& state, const Handover& handover) override;
  ModeResult onUpdate(const ControlInput& input, ControlOutput& out) override;

 private:
  void startPhase(const std::string& name, double t, const RobotState& state);
  ModeResult checkFailures(const RobotState& s) const;
  void soften(const RobotState& s, ControlOutput& out) const;
  void servoHands(const ControlInput& in, ControlOutput& out);
  /// The mean height of the measured grip points over the branch axis [m].
  double gripHeight(const RobotState& s) const;
  /// Both measured grip points clear_ahead ahead of the branch axis.
  bool clearAhead(const RobotState& s) const;
  void balanceBack(const ControlInput& in, ControlOutput& out);
  void levelHands(const ControlInput& in, ControlOutput& out);
  double crouchDrop(double crouch) const;
  /// The soles' share of the weight [1].
  double soleShare(const RobotState& s) const;
  /// During the sink: true once the soles have carried less than unload_share of the weight for
  /// unload_time with a hook still open.
  bool unloaded(const RobotState& s, bool both);
  /// The miss's way back (unsink, unhook); a result when the mode ends.
  std::optional<ModeResult> backOut(const ControlInput& in, ControlOutput& out);
  Eigen::VectorXd legsCrouched(Eigen::VectorXd q, double crouch) const;

  int branch_index_;
  std::string start_posture_;
  GroundToHangParams params_;
  const robots::RobotModel* model_ = nullptr;
  world::BranchSpec branch_;
  std::vector<LimbGroup> groups_;
  std::unique_ptr<PhaseSequence> phases_;
  Eigen::VectorXd target_;  ///< the current phase's target posture
  double crouch_ = 0.0;     ///< of the current phase
  double t0_ = 0.0;
  double still_since_ = -1.0;
  double unloaded_since_ = -1.0;
  double sink_from_ = 0.0;  ///< the crouch the sink started from [rad]
  double back_start_ = -1.0;  ///< when the miss's way back started (-1: it has not) [s]
  double weight_ = 0.0;     ///< [N]
  double sole_share_ = 1.0;  ///< the soles' share of the weight, low-passed [1]
  double balance_since_ = -1.0, back_still_since_ = -1.0;  ///< a miss's way back: when the COM balance started [s]
  double level_ = 0.0, level_rate_ = 0.0;  ///< a miss's way back: the legs' crouch offset [rad], rate
  int grip_link_[2] = {-1, -1};
  ReachSolution entry_;                  ///< the posture the raise ends in
  double reach_length_[2] = {0.0, 0.0};  ///< per side: shoulder pitch axis to grip point [m]
  double correction_[2] = {0.0, 0.0};    ///< per side: the hand servo's shoulder pitch offset [rad]
  std::unique_ptr<StandingBody> body_;
};

}  // namespace mloco::locomotion::transitions
