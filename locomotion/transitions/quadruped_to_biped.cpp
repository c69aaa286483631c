#include "locomotion/transitions/quadruped_to_biped.hpp"

#include <algorithm>
#include <cmath>

#include "locomotion/walking/fall_detector.hpp"

namespace mloco::locomotion::transitions {

using quadruped::isFore;

QuadrupedToBiped::QuadrupedToBiped(TransitionsParams params)
    : TransitionController("quadruped_to_biped", params) {}

Precondition QuadrupedToBiped::onCanActivate(const RobotState& state) const {
  if (walking::FallDetector::tilt(state) > params().quadruped_to_biped.max_tilt)
    return Precondition::no("the trunk tilts too far");
  for (robots::Side side : {robots::Side::Left, robots::Side::Right})
    if (state.hook(side).holding())
      return Precondition::no(std::string("the ") + robots::sideName(side) + " hook holds a branch");
  return Precondition::yes();
}

Eigen::Vector3d QuadrupedToBiped::crouchBase(const Contacts& contacts, double pitch,
                                             Eigen::VectorXd& q) const {
  const QuadrupedToBipedParams& p = params().quadruped_to_biped;
  const auto& kin = kinematics();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const quadruped::LimbGeometry& leg = kin.limb(quadruped::LeftHind);
  const Eigen::Vector3d ankle = contacts[quadruped::LeftHind] - leg.foot_offset;
  const double reach = p.crouch_extension * (leg.upper + leg.lower);
  const double feet_x = 0.5 * (contacts[quadruped::LeftHind].x() + contacts[quadruped::RightHind].x());
  Contacts lifted = contacts;
  for (int l = 0; l < kLimbs; ++l)
    if (isFore(l)) lifted[l].z() += 0.01;
  auto baseAt = [&](double bx) {
    const Eigen::Vector3d hip = R * leg.root;
    const double dx = bx + hip.x() - ankle.x(), dy = hip.y() - ankle.y();
    const double dz = std::sqrt(std::max(reach * reach - dx * dx - dy * dy, 1e-4));
    return Eigen::Vector3d(bx, 0.0, ankle.z() + dz - hip.z());
  };
  auto comAhead = [&](double bx) {
    const Eigen::Vector3d b = baseAt(bx);
    q = solvePosture(kin, q, pitch, b, lifted);
    return comOf(model(), q, pitch, b).x() - feet_x;
  };
  double lo = feet_x - 0.4, hi = feet_x + 0.2;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (comAhead(mid) > 0.0 ? hi : lo) = mid;
  }
  const double bx = 0.5 * (lo + hi);
  comAhead(bx);
  return baseAt(bx);
}

std::vector<Keyframe> QuadrupedToBiped::plan(const RobotState&, const Eigen::VectorXd& q0) {
  ankle_ = 0.0;
  last_t_ = -1.0;
  const QuadrupedToBipedParams& p = params().quadruped_to_biped;
  const double pitch = stance().pitch;
  const auto& kin = kinematics();
  Contacts at = contactsOf(kin, q0, pitch);
  // The trunk moves forward over the knuckles in the first half of the first step, before that
  // sole lifts.
  const Eigen::Vector3d base(p.step_shift, 0.0, 0.0);
  Contacts under = at;
  for (int l = 0; l < kLimbs; ++l)
    if (!isFore(l))
      under[l].y() = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * kin.limb(l).root).y();
  std::vector<Keyframe> frames =
      footSteps(kin, q0, pitch, base, at, under, {quadruped::LeftHind, quadruped::RightHind}, p.step_time,
                p.step_height);
  frames.front().window[quadruped::LeftHind] = {0.5, 1.0};
  Keyframe crouch;
  crouch.name = "crouch";
  crouch.duration = p.shift_time;
  crouch.q = frames.back().q;
  crouchBase(at, pitch, crouch.q);
  frames.push_back(crouch);
  Keyframe rise;
  rise.name = "rise";
  rise.duration = p.rise_time;
  rise.ankle_gain_scale = p.ankle_gain_scale;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model().dof());
  rise.q = model().semantics().posture("stand") ? model().semantics().apply("stand", zero) : zero;
  frames.push_back(rise);
  return frames;
}

void QuadrupedToBiped::balance(const RobotState& state, ControlOutput& out) {
  const std::string phase = phaseName();
  if (phase != "rise" && phase != "settle") return;
  const QuadrupedToBipedParams& p = params().quadruped_to_biped;
  const EndEffectorState* l = state.endEffector(robots::EndEffectorKind::Sole, robots::Side::Left);
  const EndEffectorState* r = state.endEffector(robots::EndEffectorKind::Sole, robots::Side::Right);
  if (!l || !r) return;
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  const Eigen::Vector2d forward = Eigen::Vector2d(R(0, 0), R(1, 0)).normalized();
  const Eigen::Vector2d middle = 0.5 * (l->X_WE.translation() + r->X_WE.translation()).head<2>();
  const double error = (state.com.head<2>() - middle).dot(forward);
  const double rate = state.com_velocity.head<2>().dot(forward);
  const double target = std::clamp(p.balance_gain * error + p.balance_damping * rate, -0.15, 0.15);
  const int ankle = kinematics().limb(quadruped::LeftHind).q[3];
  const double max_rate = 0.5 * model().joints()[model().movableJoints()[ankle]].velocity;
  const double dt = last_t_ >= 0.0 ? state.t - last_t_ : 0.0;
  last_t_ = state.t;
  ankle_ += std::clamp(target - ankle_, -max_rate * dt, max_rate * dt);
  for (int limb : {quadruped::LeftHind, quadruped::RightHind}) {
    const int q = kinematics().limb(limb).q[3];
    out.q_des[q] += ankle_;
  }
}

EndCondition QuadrupedToBiped::endCondition() const {
  return {{robots::EndEffectorKind::Sole}, {robots::EndEffectorKind::Knuckle}};
}

std::optional<std::string> QuadrupedToBiped::fallen(const RobotState& state) const {
  const double tilt = walking::FallDetector::tilt(state);
  if (tilt > params().quadruped_to_biped.max_tilt) return "the trunk tilted " + std::to_string(tilt) + " rad";
  return std::nullopt;
}

}  // namespace mloco::locomotion::transitions
