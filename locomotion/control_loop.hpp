#pragma once
// The one control loop every episode runs through. A tick is
//
//   estimate the RobotState -> apply a pending mode switch (handover) -> active mode's update ->
//   gripper commands -> PD with gain scaling and feed-forward -> motor clamp -> world step ->
//   divergence check -> recorder
//
// Mode switches requested during a tick take effect at the next tick boundary and are logged as
// mode-change events in the recording. The loop owns the ControlOutput and the RobotState, so a
// tick allocates nothing once they are sized.
#include <functional>
#include <string>

#include "locomotion/common/robot_state.hpp"
#include "locomotion/mode_controller.hpp"
#include "robots/robot_simulation.hpp"
#include "world/recording.hpp"

namespace mloco::locomotion {

/// Why ControlLoop::run returned.
enum class LoopEnd {
  Stopped,     ///< the caller's hook asked to stop (before that tick's step)
  Limit,       ///< the time or step limit was reached
  ModeFailed,  ///< the active mode failed (before that tick's step); see the mode's result()
  Diverged,    ///< the simulation diverged; see LoopResult::message
};
const char* toString(LoopEnd end);

struct LoopResult {
  LoopEnd end = LoopEnd::Limit;
  std::string message;  ///< the mode's or the divergence check's message
};

/// What a caller's hook says after the mode's update and before the step.
enum class TickAction { Continue, Stop };

/// Hooks into ControlLoop::run: `before_step` sees the mode's result of this tick, `after_step`
/// runs after the world step with its result (probes, progress).
struct TickHooks {
  std::function<TickAction(const ModeResult&)> before_step;
  std::function<void(const world::StepResult&)> after_step;
};

class ControlLoop {
 public:
  /// Runs `sim` (which must outlive the loop).
  explicit ControlLoop(robots::RobotSimulation& sim);

  /// Records frames, grasp/release events and mode changes into `recorder` from now on.
  void record(world::Recorder& recorder);

  /// Makes `mode` (configured) the active mode at the next tick boundary. The first mode takes over
  /// from the measured posture (q_des = q, qd_des = 0); later ones from the handover of the mode
  /// they replace. `handover` overrides that (e.g. a trial restored from a snapshot).
  void switchTo(ModeController& mode);
  void switchTo(ModeController& mode, const Handover& handover);

  /// The first half of a tick: estimate the state, apply a pending switch, run the mode's update.
  /// A mode that cannot take over at the switch fails with PreconditionLost.
  const ModeResult& control();
  /// The second half: gripper commands, PD, motors, world step, recorder.
  world::StepResult step();
  /// control() and step() until the simulated time reaches `until` [s] (or `max_steps` ticks),
  /// the mode fails, the simulation diverges, or `hooks.before_step` says stop.
  LoopResult run(double until, const TickHooks& hooks = {}, long max_steps = -1);

  /// The fastest change of a desired position between two ticks so far, against its joint's
  /// velocity limit (a step in a desired trajectory shows as a large ratio), and that joint's q
  /// index (-1 before two ticks).
  double maxDesiredRateRatio() const { return max_desired_rate_ratio_; }
  int maxDesiredRateJoint() const { return max_desired_rate_joint_; }

  const RobotState& state() const { return state_; }
  const ControlOutput& output() const { return out_; }
  ModeController* mode() const { return mode_; }
  robots::RobotSimulation& simulation() { return sim_; }

 private:
  void applySwitch();
  void applyGrippers();
  void watchDesiredRates();

  robots::RobotSimulation& sim_;
  StateEstimator estimator_;
  RobotState state_;
  ControlOutput out_;
  Eigen::VectorXd tau_;
  ModeController* mode_ = nullptr;
  ModeController* pending_ = nullptr;
  bool pending_handover_given_ = false;
  Handover pending_handover_;
  ModeResult result_;
  world::Recorder* recorder_ = nullptr;
  Eigen::VectorXd last_q_des_;
  double max_desired_rate_ratio_ = 0.0;
  int max_desired_rate_joint_ = -1;
};

}  // namespace mloco::locomotion
