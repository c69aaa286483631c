#include "locomotion/mode_controller.hpp"

#include <cmath>

#include "core/check.hpp"

namespace mloco::locomotion {

const char* toString(ModeLifecycle state) {
  switch (state) {
    case ModeLifecycle::Unconfigured:
      return "unconfigured";
    case ModeLifecycle::Inactive:
      return "inactive";
    case ModeLifecycle::Active:
      return "active";
  }
  return "?";
}

const char* toString(ModeStatus status) {
  switch (status) {
    case ModeStatus::Running:
      return "running";
    case ModeStatus::Succeeded:
      return "succeeded";
    case ModeStatus::Failed:
      return "failed";
  }
  return "?";
}

const char* toString(FailureReason reason) {
  switch (reason) {
    case FailureReason::None:
      return "none";
    case FailureReason::Fell:
      return "fell";
    case FailureReason::MissedGrasp:
      return "missed grasp";
    case FailureReason::Timeout:
      return "timeout";
    case FailureReason::Diverged:
      return "diverged";
    case FailureReason::PreconditionLost:
      return "precondition lost";
  }
  return "?";
}

void ControlOutput::reset(int dof) {
  if (q_des.size() != dof) {
    q_des = Eigen::VectorXd::Zero(dof);
    qd_des = Eigen::VectorXd::Zero(dof);
    tau_ff = Eigen::VectorXd::Zero(dof);
    gain_scale = Eigen::VectorXd::Ones(dof);
  } else {
    tau_ff.setZero();
    gain_scale.setOnes();
  }
  grippers.fill(GripperCommand::Keep);
}

void ModeController::require(ModeLifecycle state, const char* call) const {
  MLOCO_DEMAND(lifecycle_ == state, "mode '" + name_ + "': " + call + " while " + toString(lifecycle_) +
                                        " (it needs " + toString(state) + ")");
}

void ModeController::configure(const ModeContext& context) {
  MLOCO_DEMAND(lifecycle_ != ModeLifecycle::Active, "mode '" + name_ + "': configure while active");
  MLOCO_DEMAND(context.model && context.world, "mode '" + name_ + "': configure without model or world");
  onConfigure(context);
  lifecycle_ = ModeLifecycle::Inactive;
}

Precondition ModeController::canActivate(const RobotState& state) const {
  require(ModeLifecycle::Inactive, "canActivate");
  return onCanActivate(state);
}

void ModeController::activate(const RobotState& state, const Handover& handover) {
  require(ModeLifecycle::Inactive, "activate");
  const Precondition p = onCanActivate(state);
  MLOCO_DEMAND(p.ok, "mode '" + name_ + "' activated although it cannot take over: " + p.why);
  MLOCO_DEMAND(handover.q_des.size() == state.q.size(), "handover of the wrong size");
  result_ = ModeResult::running();
  last_ = handover;
  onActivate(state, handover);
  lifecycle_ = ModeLifecycle::Active;
}

const ModeResult& ModeController::update(const ControlInput& input, ControlOutput& out) {
  require(ModeLifecycle::Active, "update");
  MLOCO_DEMAND(input.state != nullptr, "update without a robot state");
  const int dof = static_cast<int>(input.state->q.size());
  out.reset(dof);
  if (result_.failed()) {  // a failure is final: hold the last commands
    out.q_des = last_.q_des;
    out.qd_des.setZero();
    return result_;
  }
  result_ = onUpdate(input, out);
  MLOCO_DEMAND(out.q_des.size() == dof && out.qd_des.size() == dof && out.tau_ff.size() == dof &&
                   out.gain_scale.size() == dof,
               "mode '" + name_ + "' resized its output");
  const bool finite =
      out.q_des.allFinite() && out.qd_des.allFinite() && out.tau_ff.allFinite() && out.gain_scale.allFinite();
  if (!finite) {
    result_ = ModeResult::failed(
        FailureReason::Diverged,
        "mode '" + name_ + "' commanded a non-finite value at t = " + std::to_string(input.t) + " s");
    out.q_des = last_.q_des;
    out.qd_des.setZero();
    out.tau_ff.setZero();
    out.gain_scale.setOnes();
    return result_;
  }
  last_.t = input.t;
  last_.q_des = out.q_des;
  last_.qd_des = out.qd_des;
  return result_;
}

Handover ModeController::deactivate(double t) {
  require(ModeLifecycle::Active, "deactivate");
  onDeactivate(t);
  lifecycle_ = ModeLifecycle::Inactive;
  Handover h = last_;
  h.t = t;
  return h;
}

}  // namespace mloco::locomotion
