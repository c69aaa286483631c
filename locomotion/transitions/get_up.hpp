#pragma once
// Mode "get_up": from lying on the ground (on the front, the back or a side, or anywhere between,
// as the trunk's attitude shows at activation) into the quadruped's knuckle stance. Phases (behaviour
// coordinators, one behaviour per limb):
//   side_over  on a side (or half-way between a side and the front): the upper arm and leg swing
//              to the front, the lower arm overhead (the back roll's over phase, mirrored onto the
//              left side), then roll_release;
//   roll_*     on the back only: the left sole plants and the left leg pushes the hip up and
//              across while the left arm presses behind (onto the right side), then the left arm
//              and leg swing to the front and the arm folds (over onto the front);
//   push       the arms press the knuckles into the ground ahead of the shoulders and push the
//              chest up (the trunk pitched `push_pitch` from vertical, the legs lying behind);
//   tuck       the legs fold under the hips, the soles flat on the ground;
//   stance     the knuckle stance; then it settles (transition_controller.hpp).
#include "locomotion/transitions/transition_controller.hpp"

namespace mloco::locomotion::transitions {

class GetUp : public TransitionController {
 public:
  explicit GetUp(TransitionsParams params = TransitionsParams::defaults());

 protected:
  Precondition onCanActivate(const RobotState& state) const override;
  std::vector<Keyframe> plan(const RobotState& state, const Eigen::VectorXd& q0) override;
  EndCondition endCondition() const override;
  std::optional<std::string> fallen(const RobotState& state) const override;
  int attempts() const override { return params().get_up.attempts; }

 private:
  std::vector<Keyframe> fromFront(const Eigen::VectorXd& q0) const;
  /// The roll onto the right side and over onto the front (from the back).
  std::vector<Keyframe> roll(const Eigen::VectorXd& q0) const;
  /// The roll for a body turned `angle` [rad] from the front (lyingAngle): from the back the whole
  /// roll, from a side only its over and release; onto the left side (angle > 0) mirrored.
  std::vector<Keyframe> rollFrom(double angle, const Eigen::VectorXd& q0) const;
  /// Posture q with the left and right limbs swapped (roll and yaw joints negated).
  Eigen::VectorXd mirrored(const Eigen::VectorXd& q) const;
};

}  // namespace mloco::locomotion::transitions
