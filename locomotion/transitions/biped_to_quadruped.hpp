#pragma once
// Mode "biped_to_quadruped": from standing (the semantics' `stand`, or whatever posture is handed
// over) into the quadruped's knuckle stance (quadruped/knuckle_stance.hpp, from the model). Phases
// (behaviour coordinators, one behaviour per limb):
//   lean       the legs flex and the trunk pitches forward to the stance's pitch while the arms
//              reach the knuckle pads to the stance's places, `reach_below` under the ground so
//              they land before the COM leaves the feet (the arms lead by `arm_lead`);
//   step_*     once both knuckles are down, each sole in turn steps out to the stance's width
//              (four-point support: the COM stays inside the other three);
//   stance     the exact knuckle stance; then it settles (transition_controller.hpp).
#include "locomotion/transitions/transition_controller.hpp"

namespace mloco::locomotion::transitions {

class BipedToQuadruped : public TransitionController {
 public:
  explicit BipedToQuadruped(TransitionsParams params = TransitionsParams::defaults());

 protected:
  Precondition onCanActivate(const RobotState& state) const override;
  std::vector<Keyframe> plan(const RobotState& state, const Eigen::VectorXd& q0) override;
  EndCondition endCondition() const override;
  std::optional<std::string> fallen(const RobotState& state) const override;
};

}  // namespace mloco::locomotion::transitions
