#include "locomotion/transitions/ground_to_hang.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/check.hpp"
#include "core/errors.hpp"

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
  still_since_ = -1.0;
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
    double c = crouch_;
    while (c < p.sink_crouch) c += 0.002;
    crouch_ = c;
    target_ = legsCrouched(target_, crouch_);
    duration = p.lower_time;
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
  const bool servo = phase == "hook" || phase == "sink";
  double ahead = params_.hook_ahead;
  if (phase == "hook") {
    const double u = std::clamp(phases_->elapsed(in.t) / params_.hook_time, 0.0, 1.0);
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

ModeResult GroundToHang::checkFailures(const RobotState& s) const {
  const bool held = s.hook(Side::Left).holding() || s.hook(Side::Right).holding();
  if (!held && tilt(s) > 1.0) return ModeResult::failed(FailureReason::Fell, "the trunk tipped over");
  if (s.t - t0_ > params_.timeout)
    return ModeResult::failed(FailureReason::Timeout,
                              "not hanging still after " + std::to_string(params_.timeout) + " s");
  return ModeResult::running();
}

ModeResult GroundToHang::onUpdate(const ControlInput& in, ControlOutput& out) {
  const RobotState& s = *in.state;
  const bool both = s.hook(Side::Left).holding() && s.hook(Side::Right).holding();
  const std::string& phase = phases_->phase();
  if (phase == "sink" && both) {
    startPhase("tuck", in.t, s);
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
      return ModeResult::failed(FailureReason::MissedGrasp,
                                "a hook did not close on branch '" + branch_.name + "'");
    else if (phase == "tuck")
      startPhase("settle", in.t, s);
  }
  if (phases_->phase() == "hook" || phases_->phase() == "sink")
    for (Side side : kSides)
      if (!s.hook(side).holding() && !s.hook(side).armed) out.gripper(side, GripperCommand::Arm);
  phases_->update(in.t, out.q_des, out.qd_des);
  servoHands(in, out);
  if (phases_->phase() == "settle") soften(s, out);
  body_->easeShoulderGimbal(s, params_.gimbal_zone, params_.gimbal_gain, out);
  const std::string& now = phases_->phase();
  if (now != "tuck" && now != "settle" && !(s.hook(Side::Left).holding() || s.hook(Side::Right).holding()))
    body_->holdAnkles(s, params_.ankle_feedforward, params_.ankle_damping, out);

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
