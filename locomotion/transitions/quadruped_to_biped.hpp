#pragma once
// Mode "quadruped_to_biped": from the knuckle stance (or whatever four-point posture is handed
// over) up to standing in the semantics' `stand` posture, the biped's start. Phases (behaviour
// coordinators, one behaviour per limb):
//   lean_in    the trunk moves forward by `step_shift` over the knuckles (contacts kept), so the
//              COM stays inside any three contacts;
//   step_*     each sole in turn steps in under its hip (the standing width);
//   crouch     the hips go back and down (legs at `crouch_extension`) until the COM is over the
//              soles, found by bisection on the model's COM; the knuckles lift off;
//   rise       the legs extend and the trunk comes upright into `stand`; then it settles, the
//              ankles balancing the COM over the middle of the soles (an offset on the ankle
//              pitch, rate-limited to half the ankles' velocity limit so the desired trajectory
//              stays smooth).
#include "locomotion/transitions/transition_controller.hpp"

namespace mloco::locomotion::transitions {

class QuadrupedToBiped : public TransitionController {
 public:
  explicit QuadrupedToBiped(TransitionsParams params = TransitionsParams::defaults());

 protected:
  Precondition onCanActivate(const RobotState& state) const override;
  std::vector<Keyframe> plan(const RobotState& state, const Eigen::VectorXd& q0) override;
  EndCondition endCondition() const override;
  std::optional<std::string> fallen(const RobotState& state) const override;
  /// While rising and settling: an ankle strategy, the ankles' pitch moves the COM over the
  /// middle of the soles and damps its motion.
  void balance(const RobotState& state, ControlOutput& out) override;

 private:
  /// The crouch: root position [m] in the stance frame with the COM over the soles.
  Eigen::Vector3d crouchBase(const Contacts& contacts, double pitch, Eigen::VectorXd& q) const;

  double ankle_ = 0.0;  ///< [rad] the balance's ankle pitch offset in force
  double last_t_ = -1;  ///< [s] of its last update
};

}  // namespace mloco::locomotion::transitions
