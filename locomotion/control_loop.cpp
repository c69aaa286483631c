#include "locomotion/control_loop.hpp"

#include "core/check.hpp"
#include "robots/episode_recording.hpp"

namespace mloco::locomotion {

const char* toString(LoopEnd end) {
  switch (end) {
    case LoopEnd::Stopped:
      return "stopped";
    case LoopEnd::Limit:
      return "limit";
    case LoopEnd::ModeFailed:
      return "mode failed";
    case LoopEnd::Diverged:
      return "diverged";
  }
  return "?";
}

ControlLoop::ControlLoop(robots::RobotSimulation& sim) : sim_(sim) {
  out_.reset(sim.model().dof());
  tau_ = Eigen::VectorXd::Zero(sim.model().dof());
  estimator_.estimate(sim_, state_);
}

void ControlLoop::record(world::Recorder& recorder) {
  recorder_ = &recorder;
  if (mode_) recorder.setMode(sim_.time(), mode_->name());
  robots::attachRecorder(sim_, recorder);
}

void ControlLoop::switchTo(ModeController& mode) {
  MLOCO_DEMAND(mode.lifecycle() == ModeLifecycle::Inactive,
               "switch to mode '" + mode.name() + "', which is not configured and inactive");
  pending_ = &mode;
  pending_handover_given_ = false;
}

void ControlLoop::switchTo(ModeController& mode, const Handover& handover) {
  switchTo(mode);
  pending_handover_ = handover;
  pending_handover_given_ = true;
}

void ControlLoop::applySwitch() {
  ModeController* next = pending_;
  pending_ = nullptr;
  Handover handover;
  if (mode_) {
    handover = mode_->deactivate(state_.t);
  } else {
    handover.t = state_.t;
    handover.q_des = state_.q;
    handover.qd_des = Eigen::VectorXd::Zero(state_.q.size());
  }
  if (pending_handover_given_) handover = pending_handover_;
  const Precondition p = next->canActivate(state_);
  if (!p.ok) {
    mode_ = nullptr;
    result_ = ModeResult::failed(FailureReason::PreconditionLost,
                                 "mode '" + next->name() + "' cannot take over: " + p.why);
    return;
  }
  next->activate(state_, handover);
  mode_ = next;
  if (recorder_) recorder_->setMode(state_.t, mode_->name());
}

const ModeResult& ControlLoop::control() {
  estimator_.estimate(sim_, state_);
  if (pending_) applySwitch();
  if (!mode_) {
    if (!result_.failed()) result_ = ModeResult::failed(FailureReason::PreconditionLost, "no active mode");
    return result_;
  }
  ControlInput input;
  input.t = state_.t;
  input.dt = sim_.timestep();
  input.step = state_.step;
  input.state = &state_;
  result_ = mode_->update(input, out_);
  return result_;
}

void ControlLoop::applyGrippers() {
  world::World& w = sim_.world();
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const int g = sim_.robot().gripper(side);
    const GripperCommand c = out_.grippers[robots::sideIndex(side)];
    if (c == GripperCommand::Keep) continue;
    MLOCO_DEMAND(g >= 0, std::string("a gripper command for the ") + robots::sideName(side) +
                             " side, which has no hook");
    if (c == GripperCommand::Open) w.openGripper(g);
    if (c == GripperCommand::Close) w.closeGripper(g);
    if (c == GripperCommand::Arm) w.armGripper(g);
  }
}

world::StepResult ControlLoop::step() {
  MLOCO_DEMAND(mode_ != nullptr, "step without an active mode");
  applyGrippers();
  watchDesiredRates();
  sim_.pdTorques(out_.q_des, out_.qd_des, out_.gain_scale, out_.tau_ff, tau_);
  return sim_.stepTorques(tau_);
}

void ControlLoop::watchDesiredRates() {
  const robots::RobotModel& model = sim_.model();
  if (last_q_des_.size() == out_.q_des.size()) {
    for (int k = 0; k < out_.q_des.size(); ++k) {
      const double limit = model.joints()[model.movableJoints()[k]].velocity;
      if (!(limit > 0.0)) continue;
      const double ratio = std::abs(out_.q_des[k] - last_q_des_[k]) / sim_.timestep() / limit;
      if (ratio > max_desired_rate_ratio_) {
        max_desired_rate_ratio_ = ratio;
        max_desired_rate_joint_ = k;
      }
    }
  }
  last_q_des_ = out_.q_des;
}

LoopResult ControlLoop::run(double until, const TickHooks& hooks, long max_steps) {
  for (long n = 0; (max_steps < 0 || n < max_steps) && (max_steps >= 0 || sim_.time() < until); ++n) {
    const ModeResult& r = control();
    if (hooks.before_step && hooks.before_step(r) == TickAction::Stop) return {LoopEnd::Stopped, r.message};
    if (r.failed()) return {LoopEnd::ModeFailed, r.message};
    const world::StepResult s = step();
    if (hooks.after_step) hooks.after_step(s);
    if (s.diverged) return {LoopEnd::Diverged, s.message};
  }
  return {LoopEnd::Limit, ""};
}

}  // namespace mloco::locomotion
