#include "locomotion/transitions/biped_to_quadruped.hpp"

#include "locomotion/walking/fall_detector.hpp"

namespace mloco::locomotion::transitions {

using quadruped::isFore;

BipedToQuadruped::BipedToQuadruped(TransitionsParams params)
    : TransitionController("biped_to_quadruped", params) {}

Precondition BipedToQuadruped::onCanActivate(const RobotState& state) const {
  if (walking::FallDetector::tilt(state) > 0.5) return Precondition::no("the trunk is not upright");
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    if (state.hook(side).holding())
      return Precondition::no(std::string("the ") + robots::sideName(side) + " hook holds a branch");
    const EndEffectorState* sole = state.endEffector(robots::EndEffectorKind::Sole, side);
    // Under the body (not necessarily loaded yet: a start places the robot just above the ground).
    if (!sole || sole->X_WE.translation().z() > state.com.z() - 0.2)
      return Precondition::no(std::string("the ") + robots::sideName(side) + " sole is not under the body");
  }
  return Precondition::yes();
}

std::vector<Keyframe> BipedToQuadruped::plan(const RobotState&, const Eigen::VectorXd& q0) {
  const BipedToQuadrupedParams& p = params().biped_to_quadruped;
  const quadruped::Stance& st = stance();
  // The feet stay where they stand while the body leans: the stance's contacts with the soles at
  // their present width, the knuckles aimed under the ground.
  const Contacts standing = contactsOf(kinematics(), q0, 0.0);
  Contacts lean = st.contact;
  for (int l = 0; l < kLimbs; ++l) {
    if (isFore(l))
      lean[l].z() -= p.reach_below;
    else
      lean[l].y() = standing[l].y();
  }
  Keyframe k;
  k.name = "lean";
  k.duration = p.lean_time;
  k.q = solvePosture(kinematics(), st.q, st.pitch, Eigen::Vector3d::Zero(), lean);
  for (int l = 0; l < kLimbs; ++l)
    if (isFore(l)) k.window[l] = {0.0, 1.0 - p.arm_lead};
  std::vector<Keyframe> frames{k};
  Contacts at = lean;
  for (int l = 0; l < kLimbs; ++l)
    if (isFore(l)) at[l] = st.contact[l];
  auto steps = footSteps(kinematics(), k.q, st.pitch, Eigen::Vector3d::Zero(), at, st.contact,
                         {quadruped::LeftHind, quadruped::RightHind}, p.step_time, p.step_height);
  steps.front().start_when = knucklesDown;
  frames.insert(frames.end(), steps.begin(), steps.end());
  Keyframe end;
  end.name = "stance";
  end.duration = 0.2;
  end.q = st.q;
  frames.push_back(end);
  return frames;
}

EndCondition BipedToQuadruped::endCondition() const {
  return {{robots::EndEffectorKind::Knuckle, robots::EndEffectorKind::Sole}, {}};
}

std::optional<std::string> BipedToQuadruped::fallen(const RobotState& state) const {
  const double tilt = walking::FallDetector::tilt(state);
  if (tilt > params().biped_to_quadruped.max_tilt) return "the trunk tilted " + std::to_string(tilt) + " rad";
  return std::nullopt;
}

}  // namespace mloco::locomotion::transitions
