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
// The reach is computed from the branch (the map in the WorldSpec), the measured trunk pose and
// the model's kinematics at the start of each reaching phase. Fails with MissedGrasp when a hook
// has not closed by the end of the sink, Fell when the trunk tips over, Timeout after `timeout`.
#include <Eigen/Core>
#include <memory>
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
  double crouchDrop(double crouch) const;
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
  int grip_link_[2] = {-1, -1};
  ReachSolution entry_;                  ///< the posture the raise ends in
  double reach_length_[2] = {0.0, 0.0};  ///< per side: shoulder pitch axis to grip point [m]
  double correction_[2] = {0.0, 0.0};    ///< per side: the hand servo's shoulder pitch offset [rad]
  std::unique_ptr<StandingBody> body_;
};

}  // namespace mloco::locomotion::transitions
