#include "locomotion/transitions/ground_to_hang.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "locomotion/common/finger_preload.hpp"

namespace mloco::locomotion::transitions {
namespace {

using robots::JointRole;
using robots::Side;
constexpr Side kSides[2] = {Side::Left, Side::Right};

/// Horizontal unit vector across the branch, on the side the trunk faces.
Eigen::Vector3d acrossBranch(const world::BranchSpec& b, const Eigen::Isometry3d& X_WBase) {
  Eigen::Vector3d n = b.direction.cross(Eigen::Vector3d::UnitZ());
  n.z() = 0.0;
  n.normalize();
  return n.dot(X_WBase.linear().col(0)) < 0.0 ? Eigen::Vector3d(-n) : n;
}

/// Shoulder yaw that turns an overhead hook's axis (the trunk's y axis at yaw 0) along the branch.
double alignYaw(const world::BranchSpec& b, const Eigen::Isometry3d& X_WBase) {
  Eigen::Vector3d y = X_WBase.linear().col(1);
  y.z() = 0.0;
  Eigen::Vector3d d = b.direction;
  d.z() = 0.0;
  double a = std::atan2(y.cross(d).z(), y.dot(d));
  if (a > M_PI / 2) a -= M_PI;
  if (a < -M_PI / 2) a += M_PI;
  return a;
}

bool soleOnGround(const RobotState& s) {
  for (const auto& e : s.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact) return true;
  return false;
}

double tilt(const RobotState& s) {
  return std::acos(std::clamp(s.X_WBase.linear()(2, 2), -1.0, 1.0));
}

}  // namespace

GroundToHang::GroundToHang(int branch, std::string start_posture, GroundToHangParams params)
    : ModeController("ground_to_hang"),
      branch_index_(branch),
      start_posture_(std::move(start_posture)),
      params_(params) {}

void GroundToHang::onConfigure(const ModeContext& context) {
  model_ = context.model;
  const auto& branches = context.world->branches;
  if (branch_index_ < 0 || branch_index_ >= static_cast<int>(branches.size()))
    throw core::InputError("", "branches", "ground_to_hang needs the index of a branch of the world");
  if (start_posture_ != "stand" && start_posture_ != "knuckle_stance")
    throw core::InputError(
        "", "posture", "ground_to_hang starts from stand or knuckle_stance, not '" + start_posture_ + "'");
  branch_ = branches[branch_index_];
  branch_.direction.normalize();
  groups_ = limbGroups(*model_, "ground_to_hang");
  const auto& sem = model_->semantics();
  for (Side side : kSides) {
    const robots::EndEffector* hook = sem.find(robots::EndEffectorKind::Hook, side);
    if (!hook)
      throw core::InputError(sem.source(), "end_effectors", "ground_to_hang needs a hook on each side");
    grip_link_[robots::sideIndex(side)] = hook->link;
  }
  const auto links = model_->linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model_->dof()));
  for (int s = 0; s < 2; ++s) {
    const int pitch = sem.requireQ(kSides[s], JointRole::ShoulderPitch, "ground_to_hang");
    const int shoulder = model_->joints()[model_->movableJoints()[pitch]].child_link;
    reach_length_[s] = (links[grip_link_[s]].translation() - links[shoulder].translation()).norm();
  }
  body_ = std::make_unique<StandingBody>(*model_, context.world->gravity);
  weight_ = model_->totalMass() * context.world->gravity;
  if (!sem.find(robots::EndEffectorKind::Sole, Side::Left))
    throw core::InputError(sem.source(), "end_effectors", "ground_to_hang needs a left sole");
}

Eigen::VectorXd GroundToHang::legsCrouched(Eigen::VectorXd q, double c) const {
  const auto& sem = model_->semantics();
  for (Side side : kSides) {
    q[sem.q(side, JointRole::HipRoll)] = 0.0;
    q[sem.q(side, JointRole::HipPitch)] = -c;
    q[sem.q(side, JointRole::Knee)] = 2.0 * c;
    q[sem.q(side, JointRole::AnklePitch)] = -c;
    q[sem.q(side, JointRole::AnkleRoll)] = 0.0;
  }
  return q;
}

double GroundToHang::crouchDrop(double c) const {
  const int sole = model_->semantics().find(robots::EndEffectorKind::Sole, Side::Left)->link;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model_->dof());
  const auto straight = model_->linkPoses(Eigen::Isometry3d::Identity(), zero);
  const auto bent = model_->linkPoses(Eigen::Isometry3d::Identity(), legsCrouched(zero, c));
  return bent[sole].translation().z() - straight[sole].translation().z();
}

ReachSolution GroundToHang::reach(const RobotState& state, double ahead, double above) const {
  const auto& sem = model_->semantics();
  const Eigen::Vector3d n = acrossBranch(branch_, state.X_WBase);
  const double yaw = alignYaw(branch_, state.X_WBase);
  // Unknowns: per side shoulder pitch and elbow, and the crouch. Residuals per side: the grip
  // point across and above the branch axis. Damped Gauss-Newton from straight arms overhead: of
  // the postures that reach, it keeps the one nearest straight arms (hands about vertical).
  // Start from straight arms overhead and the present crouch (continuity between phases).
  Eigen::VectorXd x(5);
  x << -M_PI, 0.0, -M_PI, 0.0, crouch_;
  auto posture = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd q = legsCrouched(state.q, v[4]);
    for (int s = 0; s < 2; ++s) {
      q[sem.q(kSides[s], JointRole::ShoulderYaw)] = yaw;
      q[sem.q(kSides[s], JointRole::ShoulderPitch)] = v[2 * s];
      q[sem.q(kSides[s], JointRole::ShoulderRoll)] = 0.0;
      q[sem.q(kSides[s], JointRole::Elbow)] = v[2 * s + 1];
    }
    return q;
  };
  auto residual = [&](const Eigen::VectorXd& v) {
    Eigen::Isometry3d X = state.X_WBase;
    X.translation().z() -= crouchDrop(v[4]);
    const auto links = model_->linkPoses(X, posture(v));
    Eigen::VectorXd r(4);
    for (int s = 0; s < 2; ++s) {
      const Eigen::Isometry3d& G = links[grip_link_[s]];
      const Eigen::Vector3d d = G.translation() - branch_.center;
      r[2 * s] = d.dot(n) - ahead;
      r[2 * s + 1] = d.z() - above;
    }
    return r;
  };
  Eigen::VectorXd lo(5), hi(5);
  lo << -3.4, 0.0, -3.4, 0.0, 0.0;
  hi << -2.0, 1.5, -2.0, 1.5, 1.0;
  for (int iteration = 0; iteration < 40; ++iteration) {
    const Eigen::VectorXd r = residual(x);
    Eigen::MatrixXd J(4, 5);
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd xk = x;
      xk[k] += 1e-5;
      J.col(k) = (residual(xk) - r) / 1e-5;
    }
    const Eigen::MatrixXd A = J.transpose() * J + 1e-4 * Eigen::MatrixXd::Identity(5, 5);
    Eigen::VectorXd step = A.ldlt().solve(J.transpose() * r);
    if (step.norm() > 0.2) step *= 0.2 / step.norm();
    x = (x - step).cwiseMax(lo).cwiseMin(hi);
  }
  const Eigen::VectorXd r = residual(x);
  ReachSolution out;
  out.q = posture(x);
  out.crouch = x[4];
  out.error = r.cwiseAbs().maxCoeff();
  return out;
}

Precondition GroundToHang::onCanActivate(const RobotState& state) const {
  if (state.hook(Side::Left).holding() || state.hook(Side::Right).holding())
    return Precondition::no("a hook already holds a branch");
  const ReachSolution entry = reach(state, params_.entry_ahead, params_.entry_above);
  if (entry.error > 0.02)
    return Precondition::no("branch '" + branch_.name + "' is out of reach from here (" +
                            std::to_string(entry.error) + " m short)");
  return Precondition::yes();
}

void GroundToHang::onActivate(const RobotState& state, const Handover& handover) {
  phases_ = std::make_unique<PhaseSequence>(*model_, groups_, handover.q_des);
  t0_ = state.t;
  still_since_ = unloaded_since_ = back_start_ = -1.0;
  sole_share_ = 1.0;
  level_ = level_rate_ = 0.0;
  balance_since_ = back_still_since_ = -1.0;
  correction_[0] = correction_[1] = 0.0;
  startPhase(start_posture_ == "knuckle_stance" ? "rise" : "forward", state.t, state);
}

void GroundToHang::startPhase(const std::string& name, double t, const RobotState& state) {
  const auto& sem = model_->semantics();
  const auto& p = params_;
  double duration = 1.0;
  if (name == "rise" || name == "forward") {
    entry_ = reach(state, p.entry_ahead, p.entry_above);
    crouch_ = entry_.crouch;
    target_ = legsCrouched(name == "rise" ? sem.apply("stand", state.q) : state.q, crouch_);
    for (Side side : kSides) {
      target_[sem.q(side, JointRole::ShoulderYaw)] = 0.0;
      target_[sem.q(side, JointRole::ShoulderPitch)] = name == "forward" ? -M_PI / 2 : 0.0;
      target_[sem.q(side, JointRole::ShoulderRoll)] = 0.0;
      target_[sem.q(side, JointRole::Elbow)] = 0.0;
    }
    if (name == "forward") target_ = body_->leanedBack(target_);
    duration = name == "forward" ? p.forward_time : p.rise_time;
  } else if (name == "raise") {
    target_ = entry_.q;
    duration = p.raise_time;
  } else if (name == "hook") {
    const ReachSolution back = reach(state, p.hook_ahead, p.entry_above);
    crouch_ = back.crouch;
    target_ = back.q;
    duration = p.hook_time;
  } else if (name == "sink") {
    // Towards the deep crouch, in the 0.002 rad steps the target has always been rounded to: the
    // hooks close on the way (the phase then ends), well before it is reached.
    sink_from_ = crouch_;
    double c = crouch_;
    while (c < p.sink_crouch) c += 0.002;
    crouch_ = c;
    target_ = legsCrouched(target_, crouch_);
    duration = p.lower_time;
  } else if (name == "unsink") {
    // From the desired posture in force (the sink stopped where it was) back up.
    target_ = legsCrouched(phases_->desired(), sink_from_);
    crouch_ = sink_from_;
    duration = p.unsink_time;
    back_start_ = t;
  } else if (name == "unhook") {
    const ReachSolution up = reach(state, p.entry_ahead, p.entry_above);
    crouch_ = up.crouch;
    target_ = up.q;
    duration = p.hook_time;
  } else if (name == "unraise" || name == "lower") {
    // The raise and the forward in reverse: arms forward to horizontal (leaning back over the
    // feet), then down into the stand.
    target_ = name == "lower" ? sem.apply("stand", state.q) : legsCrouched(phases_->desired(), crouch_);
    for (Side side : kSides) {
      target_[sem.q(side, JointRole::ShoulderYaw)] = 0.0;
      target_[sem.q(side, JointRole::ShoulderPitch)] = name == "lower" ? 0.0 : -M_PI / 2;
      target_[sem.q(side, JointRole::ShoulderRoll)] = 0.0;
      target_[sem.q(side, JointRole::Elbow)] = 0.0;
    }
    if (name == "unraise") target_ = body_->leanedBack(target_);
    duration = name == "lower" ? p.forward_time : p.raise_time;
  } else if (name == "tuck") {
    target_ = legsCrouched(target_, p.tuck_crouch);
    duration = p.tuck_time;
  } else if (name == "settle") {
    for (Side side : kSides) {
      target_[sem.q(side, JointRole::ShoulderPitch)] = -M_PI;
      target_[sem.q(side, JointRole::Elbow)] = 0.0;
    }
    duration = p.settle_time;
  }
  // Fingers: open until the hooks are armed; a hook that holds keeps its finger closed.
  for (Side side : kSides) {
    const int g = sem.q(side, JointRole::Gripper);
    target_[g] =
        name == "tuck" || name == "settle" ? model_->joints()[model_->movableJoints()[g]].upper * 0.9 : 0.0;
  }
  phases_->start(name, t, duration, target_);
}

void GroundToHang::soften(const RobotState& s, ControlOutput& out) const {
  // Hanging from two passive hinges, the robot is a double pendulum (arms, body) with the
  // shoulders between: soft, damped shoulders let the body find the COM's place below the branch
  // and take the swing's energy out.
  const auto& sem = model_->semantics();
  for (Side side : kSides) {
    const int k = sem.q(side, JointRole::ShoulderPitch);
    out.gain_scale[k] = params_.shoulder_gain;
    out.tau_ff[k] = -params_.shoulder_damping * s.qd[k];
  }
}

void GroundToHang::servoHands(const ControlInput& in, ControlOutput& out) {
  // From the hook on until it holds, each hand's place across the branch is servoed on the
  // measured grip point: the reach is planned on the model, but the arms' motion moves the
  // trunk about the ankles by several cm at the hands, more than the hook's window. An integral
  // correction of the shoulder pitch (rate limited, so desired trajectories stay smooth), kept
  // (frozen) once the hook holds.
  const RobotState& s = *in.state;
  const auto& sem = model_->semantics();
  const std::string& phase = phases_->phase();
  // A miss's way back servos too: the hands rise at the hook's middle (unsink), then move ahead
  // of the branch as the hook moved them back (unhook).
  const bool servo = phase == "hook" || phase == "sink" || phase == "unsink" || phase == "unhook";
  double ahead = params_.hook_ahead;
  if (phase == "hook" || phase == "unhook") {
    double u = std::clamp(phases_->elapsed(in.t) / params_.hook_time, 0.0, 1.0);
    if (phase == "unhook") u = 1.0 - u;
    ahead = params_.entry_ahead + (params_.hook_ahead - params_.entry_ahead) * u * u * (3.0 - 2.0 * u);
  }
  const Eigen::Vector3d n = acrossBranch(branch_, s.X_WBase);
  for (int k = 0; k < 2; ++k) {
    double rate = 0.0;
    if (servo && !s.hooks[k].holding()) {
      const double e = (s.hooks[k].grip_point_W - branch_.center).dot(n) - ahead;
      rate = std::clamp(-params_.servo_gain * e / reach_length_[k], -params_.servo_rate, params_.servo_rate);
    }
    correction_[k] += rate * in.dt;
    const int q = sem.q(kSides[k], JointRole::ShoulderPitch);
    out.q_des[q] += correction_[k];
    out.qd_des[q] += rate;
  }
}

double GroundToHang::soleShare(const RobotState& s) const {
  double f = 0.0;
  for (const auto& e : s.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole) f += e.contact.normal_force;
  return f / weight_;
}

bool GroundToHang::unloaded(const RobotState& s, bool both) {
  if (both || soleShare(s) >= params_.unload_share) {
    unloaded_since_ = -1.0;
    return false;
  }
  if (unloaded_since_ < 0.0) unloaded_since_ = s.t;
  return s.t - unloaded_since_ >= params_.unload_time;
}

std::optional<ModeResult> GroundToHang::backOut(const ControlInput& in, ControlOutput& out) {
  const RobotState& s = *in.state;
  const bool standing = sole_share_ >= params_.stand_share;
  bool holding = false;
  for (Side side : kSides) {
    const bool held = s.hook(side).holding();
    holding = holding || held;
    // An open hook is disarmed at once; a holding one lets go once the feet carry the body.
    if (held ? standing : s.hook(side).armed) out.gripper(side, GripperCommand::Open);
  }
  const std::string miss = "a hook did not close on branch '" + branch_.name + "'";
  if (phases_->phase() == "unsink") {
    const bool level = std::abs(gripHeight(s) - params_.entry_above) <= params_.level_tolerance;
    if (phases_->phaseFinished() && standing && !holding && clearAhead(s))
      startPhase("unraise", in.t, s);  // the hands went down past the branch, ahead of it
    else if (phases_->phaseFinished() && standing && !holding && level)
      startPhase("unhook", in.t, s);
    else if (phases_->elapsed(in.t) > params_.unsink_time + params_.lower_time)
      return ModeResult::failed(FailureReason::MissedGrasp, miss + "; the feet did not come back down");
  } else if (phases_->phase() == "unhook") {
    // The arms come down in front only once both hands are clear ahead of the branch.
    if (phases_->phaseFinished() && clearAhead(s))
      startPhase("unraise", in.t, s);
    else if (phases_->elapsed(in.t) > params_.hook_time + params_.unsink_time)
      return ModeResult::failed(FailureReason::MissedGrasp, miss + "; the hands did not come clear of it");
  } else if (phases_->phaseFinished() && phases_->phase() == "unraise") {
    startPhase("lower", in.t, s);
  } else if (phases_->phaseFinished()) {
    // In the stand, balanced: it ends once the trunk has been still for still_time.
    const bool still = s.w_WBase.norm() < params_.still_rate;
    if (!still) back_still_since_ = -1.0;
    else if (back_still_since_ < 0.0) back_still_since_ = in.t;
    if (still && in.t - back_still_since_ >= params_.still_time)
      return ModeResult::failed(FailureReason::MissedGrasp, miss + "; back in the stand, both hooks open");
    if (phases_->elapsed(in.t) > params_.forward_time + params_.unsink_time + params_.still_time)
      return ModeResult::failed(FailureReason::MissedGrasp, miss + "; back in the stand, not still");
  }
  return std::nullopt;
}

void GroundToHang::balanceBack(const ControlInput& in, ControlOutput& out) {
  // A miss's arms come down clear of the branch: the COM is balanced over the feet as after the
  // way down's release (hang_to_ground's balance, ramped in over its balance_ramp).
  const auto& h = HangTransitionsParams::defaults().hang_to_ground;
  if (balance_since_ < 0.0) balance_since_ = in.t;
  const StandingBody::Balance b{h.com_gain, h.com_damping, h.trunk_gain, h.trunk_damping, h.hip_com_gain};
  body_->balance(*in.state, b, std::clamp((in.t - balance_since_) / h.balance_ramp, 0.0, 1.0), out);
}

bool GroundToHang::clearAhead(const RobotState& s) const {
  const Eigen::Vector3d n = acrossBranch(branch_, s.X_WBase);
  bool clear = true;
  for (const auto& h : s.hooks) clear = clear && (h.grip_point_W - branch_.center).dot(n) >= params_.clear_ahead;
  return clear;
}

double GroundToHang::gripHeight(const RobotState& s) const {
  double h = 0.0;
  for (const auto& hook : s.hooks) h += 0.5 * (hook.grip_point_W - branch_.center).z();
  return h;
}

void GroundToHang::levelHands(const ControlInput& in, ControlOutput& out) {
  // A miss's way back, standing with no hook holding: the legs' crouch is servoed so that the
  // measured grip points are entry_above over the branch axis, inside the hook's passage (under
  // the finger tip, above the forearm's end, whose corner would catch the branch from below as
  // the hands move ahead). The offset is kept through the unraise and faded out in the lower.
  const RobotState& s = *in.state;
  const std::string& phase = phases_->phase();
  const bool free = !s.hook(Side::Left).holding() && !s.hook(Side::Right).holding();
  const bool standing = sole_share_ >= params_.stand_share;
  if (phase == "unsink" && free && !standing && phases_->phaseFinished()) {
    level_rate_ = -params_.servo_rate;  // the hands rest on the branch: the legs extend until the feet carry
  } else if ((phase == "unsink" && free && standing && !clearAhead(s)) || phase == "unhook") {
    const double slope = (crouchDrop(crouch_ + level_ + 1e-3) - crouchDrop(crouch_ + level_ - 1e-3)) / 2e-3;
    level_rate_ = std::clamp(params_.servo_gain * (gripHeight(s) - params_.entry_above) / std::max(slope, 1e-3),
                             -params_.servo_rate, params_.servo_rate);
    if (!standing) level_rate_ = std::min(level_rate_, 0.0);  // never down onto the hands
  } else {
    level_rate_ = 0.0;
  }
  level_ += level_rate_ * in.dt;
  double scale = 1.0, rate = level_rate_;
  if (phase == "lower") {  // faded out along a smoothstep over the phase
    const double u = std::clamp(phases_->elapsed(in.t) / params_.forward_time, 0.0, 1.0);
    scale = 1.0 - u * u * (3.0 - 2.0 * u);
    rate = -6.0 * u * (1.0 - u) / params_.forward_time * level_;
  }
  const auto& sem = model_->semantics();
  // Hanging on the hands (the feet up), the legs are kept plumb whatever the trunk's pitch, so
  // that they extend down to the ground (as the way down's reach does).
  double plumb = 0.0;
  if (phase == "unsink" && !standing) {
    const Eigen::Vector3d x = s.X_WBase.linear().col(0);
    plumb = std::atan2(x.z(), x.head<2>().norm());
  }
  for (Side side : kSides) {
    out.q_des[sem.q(side, JointRole::HipPitch)] += plumb;
    const double c = scale * level_, cd = rate;
    out.q_des[sem.q(side, JointRole::HipPitch)] -= c;
    out.q_des[sem.q(side, JointRole::Knee)] += 2.0 * c;
    out.q_des[sem.q(side, JointRole::AnklePitch)] -= c;
    out.qd_des[sem.q(side, JointRole::HipPitch)] -= cd;
    out.qd_des[sem.q(side, JointRole::Knee)] += 2.0 * cd;
    out.qd_des[sem.q(side, JointRole::AnklePitch)] -= cd;
  }
}

ModeResult GroundToHang::checkFailures(const RobotState& s) const {
  const bool held = s.hook(Side::Left).holding() || s.hook(Side::Right).holding();
  if (!held && tilt(s) > 1.0) return ModeResult::failed(FailureReason::Fell, "the trunk tipped over");
  if (back_start_ < 0.0 && s.t - t0_ > params_.timeout)
    return ModeResult::failed(FailureReason::Timeout,
                              "not hanging still after " + std::to_string(params_.timeout) + " s");
  return ModeResult::running();
}

ModeResult GroundToHang::onUpdate(const ControlInput& in, ControlOutput& out) {
  const RobotState& s = *in.state;
  // The soles' share of the weight, low-passed over unload_time: a step's contact forces are
  // spiky (166 - 5600 N summed over the points for 196 N of weight, standing still).
  sole_share_ += std::min(1.0, in.dt / params_.unload_time) * (soleShare(s) - sole_share_);
  const bool both = s.hook(Side::Left).holding() && s.hook(Side::Right).holding();
  const std::string& phase = phases_->phase();
  if (phase == "sink" && both) {
    startPhase("tuck", in.t, s);
  } else if (phase == "sink" && (unloaded(s, both) || (!both && gripHeight(s) < -params_.below_axis))) {
    startPhase("unsink", in.t, s);
  } else if (phase == "unsink" || phase == "unhook" || phase == "unraise" || phase == "lower") {
    if (auto end = backOut(in, out)) return *end;
  } else if (phases_->phaseFinished()) {
    if (phase == "rise")
      startPhase("forward", in.t, s);
    else if (phase == "forward")
      startPhase("raise", in.t, s);
    else if (phase == "raise")
      startPhase("hook", in.t, s);
    else if (phase == "hook")
      startPhase("sink", in.t, s);
    else if (phase == "sink" && phases_->elapsed(in.t) > params_.lower_time + 0.3)
      startPhase("unsink", in.t, s);  // the hooks missed, the feet still down: back up all the same
    else if (phase == "tuck")
      startPhase("settle", in.t, s);
  }
  if (phases_->phase() == "hook" || phases_->phase() == "sink")
    for (Side side : kSides)
      if (!s.hook(side).holding() && !s.hook(side).armed) out.gripper(side, GripperCommand::Arm);
  phases_->update(in.t, out.q_des, out.qd_des);
  servoHands(in, out);
  levelHands(in, out);
  if (phases_->phase() == "settle") soften(s, out);
  body_->easeShoulderGimbal(s, params_.gimbal_zone, params_.gimbal_gain, out);
  const std::string& now = phases_->phase();
  if (now != "tuck" && now != "settle" && !(s.hook(Side::Left).holding() || s.hook(Side::Right).holding()))
    body_->holdAnkles(s, params_.ankle_feedforward, params_.ankle_damping, out);
  if (now == "unraise" || now == "lower") balanceBack(in, out);
  if (back_start_ >= 0.0) pressFingersOpen(*model_, params_.finger_preload, out);

  const bool hanging_phase = phases_->phase() == "tuck" || phases_->phase() == "settle";
  if (hanging_phase && !both)
    return ModeResult::failed(FailureReason::PreconditionLost, "a hook let go of the branch");
  const bool still =
      both && phases_->phase() == "settle" && !soleOnGround(s) && s.w_WBase.norm() < params_.still_rate;
  if (!still)
    still_since_ = -1.0;
  else if (still_since_ < 0.0)
    still_since_ = in.t;
  if (still && in.t - still_since_ >= params_.still_time)
    return ModeResult::succeeded("hanging still from branch '" + branch_.name + "' with both hooks");
  return checkFailures(s);
}

}  // namespace mloco::locomotion::transitions
