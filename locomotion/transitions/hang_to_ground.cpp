#include "locomotion/transitions/hang_to_ground.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/errors.hpp"

namespace mloco::locomotion::transitions {
namespace {

using robots::JointRole;
using robots::Side;
constexpr Side kSides[2] = {Side::Left, Side::Right};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Distance of `p` from the convex hull of `pts` (0 inside).
double hullDistance(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  if (pts.empty()) return 1e9;
  std::sort(pts.begin(), pts.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> hull;
  for (int pass = 0; pass < 2; ++pass) {  // Andrew's monotone chain, lower then upper
    const std::size_t base = hull.size();
    for (const auto& q : pts) {
      while (hull.size() >= base + 2 && cross2(hull.back() - hull[hull.size() - 2], q - hull.back()) <= 0.0)
        hull.pop_back();
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(pts.begin(), pts.end());
  }
  if (hull.empty()) hull.push_back(pts.front());
  bool inside = hull.size() >= 3;
  double best = 1e9;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    if (cross2(b - a, p - a) < 0.0) inside = false;
    const Eigen::Vector2d ab = b - a;
    const double u = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + u * ab - p).norm());
  }
  return inside ? 0.0 : best;
}

double tilt(const RobotState& s) {
  return std::acos(std::clamp(s.X_WBase.linear()(2, 2), -1.0, 1.0));
}

}  // namespace

bool staticallyStable(const RobotState& s, bool knuckles, double margin, double speed, double rate) {
  std::vector<Eigen::Vector2d> support;
  int soles = 0, pads = 0;
  for (const auto& e : s.end_effectors) {
    if (!e.contact.in_contact) continue;
    if (e.effector->kind == robots::EndEffectorKind::Sole)
      ++soles;
    else if (e.effector->kind == robots::EndEffectorKind::Knuckle)
      ++pads;
    else
      continue;
    support.push_back(e.contact.cop.head<2>());
  }
  if (soles < 2 || (knuckles && pads < 2)) return false;
  return hullDistance(support, s.com.head<2>()) <= margin && s.com_velocity.norm() < speed &&
         s.w_WBase.norm() < rate;
}

HangToGround::HangToGround(bool quadruped, HangToGroundParams params)
    : ModeController(quadruped ? "hang_to_quadruped" : "hang_to_biped"),
      quadruped_(quadruped),
      params_(params) {}

void HangToGround::onConfigure(const ModeContext& context) {
  model_ = context.model;
  groups_ = limbGroups(*model_, name());
  const auto& sem = model_->semantics();
  for (Side side : kSides)
    if (!sem.find(robots::EndEffectorKind::Sole, side))
      throw core::InputError(sem.source(), "end_effectors", name() + " needs a sole on each side");
  const std::string posture = quadruped_ ? "knuckle_stance" : "stand";
  if (!sem.posture(posture))
    throw core::InputError(sem.source(), "postures", name() + " needs the posture '" + posture + "'");
  end_posture_ = sem.apply(posture, Eigen::VectorXd::Zero(model_->dof()));
  body_ = std::make_unique<StandingBody>(*model_, context.world->gravity);
}

Precondition HangToGround::onCanActivate(const RobotState& state) const {
  if (!state.hook(Side::Left).holding() && !state.hook(Side::Right).holding())
    return Precondition::no("no hook holds a branch");
  return Precondition::yes();
}

Eigen::VectorXd HangToGround::legsFlexed(Eigen::VectorXd q, double flex) const {
  const auto& sem = model_->semantics();
  for (Side side : kSides) {
    q[sem.q(side, JointRole::HipRoll)] = 0.0;
    q[sem.q(side, JointRole::HipPitch)] = -flex;
    q[sem.q(side, JointRole::Knee)] = 2.0 * flex;
    q[sem.q(side, JointRole::AnklePitch)] = -flex;
    q[sem.q(side, JointRole::AnkleRoll)] = 0.0;
  }
  return q;
}

bool HangToGround::touchdown(const RobotState& s) const {
  for (const auto& e : s.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact) return true;
  return false;
}

void HangToGround::onActivate(const RobotState& state, const Handover& handover) {
  phases_ = std::make_unique<PhaseSequence>(*model_, groups_, handover.q_des);
  target_ = handover.q_des;
  t0_ = state.t;
  still_since_ = -1.0;
  released_ = false;
  startPhase("reach", state.t);
}

void HangToGround::startPhase(const std::string& name, double t) {
  const auto& p = params_;
  const auto& sem = model_->semantics();
  double duration = 0.05;
  if (name == "reach") {
    target_ = legsFlexed(target_, p.land_flex);
    duration = p.reach_time;
  } else if (name == "absorb") {
    target_ = legsFlexed(target_, p.absorb_flex);
    duration = p.absorb_time;
  } else if (name == "forward") {
    // Arms down through the front (the only way past the shoulders' limits), in two halves: to
    // horizontal with the robot leaning back over its feet, then down into the end posture.
    for (Side side : kSides) {
      target_[sem.q(side, JointRole::ShoulderYaw)] = 0.0;
      target_[sem.q(side, JointRole::ShoulderPitch)] = -M_PI / 2;
      target_[sem.q(side, JointRole::ShoulderRoll)] = 0.0;
      target_[sem.q(side, JointRole::Elbow)] = 0.0;
    }
    target_ = body_->leanedBack(legsFlexed(target_, p.absorb_flex));
    duration = p.forward_time;
  } else if (name == "recover") {
    for (const auto& g : groups_)
      for (int k : g.joints) target_[k] = end_posture_[k];
    duration = p.down_time;
  }
  if (name == "release" || name == "absorb")
    for (Side side : kSides) target_[sem.q(side, JointRole::Gripper)] = 0.0;  // fingers open
  phases_->start(name, t, duration, target_);
}

ModeResult HangToGround::onUpdate(const ControlInput& in, ControlOutput& out) {
  const RobotState& s = *in.state;
  const std::string phase = phases_->phase();
  const bool down = touchdown(s);
  if (!released_ && (down || (phase == "reach" && phases_->phaseFinished()))) {
    released_ = true;
    for (Side side : kSides)
      if (s.hook(side).present) out.gripper(side, GripperCommand::Open);
    // Soles already down (a low branch): the reach goes on, the legs lift the body and the
    // hands rise off the branch (it leaves each open hook under the finger only once the grip
    // point is ~6.5 cm above its axis), before the arms swing forward past it.
    if (!down) startPhase("release", in.t);
  } else if (phase == "reach" && released_ && phases_->phaseFinished()) {
    startPhase("forward", in.t);
  } else if (phase == "release" && down) {
    startPhase("absorb", in.t);
  } else if (phase == "absorb" && phases_->phaseFinished()) {
    startPhase("forward", in.t);
  } else if (phase == "forward" && phases_->phaseFinished()) {
    startPhase("recover", in.t);
  }
  phases_->update(in.t, out.q_des, out.qd_des);
  body_->easeShoulderGimbal(s, params_.gimbal_zone, params_.gimbal_gain, out);
  if (released_ && !(quadruped_ && phases_->phase() == "recover"))
    body_->holdAnkles(s, params_.ankle_feedforward, params_.ankle_damping, out);

  if (phases_->phase() == "recover" && phases_->phaseFinished() &&
      staticallyStable(s, quadruped_, params_.support_margin, params_.still_speed, params_.still_rate)) {
    if (still_since_ < 0.0) still_since_ = in.t;
    if (in.t - still_since_ >= params_.still_time)
      return ModeResult::succeeded(std::string("statically stable in the ") +
                                   (quadruped_ ? "knuckle stance" : "stand"));
  } else {
    still_since_ = -1.0;
  }
  if (released_ && tilt(s) > 1.1) return ModeResult::failed(FailureReason::Fell, "the trunk tipped over");
  if (in.t - t0_ > params_.timeout)
    return ModeResult::failed(FailureReason::Timeout,
                              "not stable after " + std::to_string(params_.timeout) + " s");
  return ModeResult::running();
}

}  // namespace mloco::locomotion::transitions
