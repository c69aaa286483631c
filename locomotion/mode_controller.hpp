#pragma once
// The contract every locomotion-mode controller follows (after ros2_control's controller lifecycle
// and BehaviorTree.CPP's final tick()/halt()): the public lifecycle is non-virtual and enforced,
//
//   Unconfigured --configure()--> Inactive --activate()--> Active --deactivate()--> Inactive
//
// and a mode customises it through the protected on*() hooks. update() runs once per control tick
// with the time, the step and a read-only RobotState (locomotion/common/robot_state.hpp); it fills a
// ControlOutput (desired joint positions and rates, feed-forward torque, per-joint gain scale,
// gripper commands) that the control loop hands to the PD/motor layer. Grippers change only through
// those commands, at the tick boundary after the update. A Handover (time and desired posture) is
// passed from the mode that stops to the mode that starts, so a switch causes no jump in commands.
// Calling the lifecycle out of order is a programmer error (core::Error Internal, exit 70).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "locomotion/common/robot_state.hpp"
#include "robots/robot_model.hpp"
#include "world/world_spec.hpp"

namespace mloco::locomotion {

enum class ModeLifecycle { Unconfigured, Inactive, Active };
const char* toString(ModeLifecycle state);

enum class ModeStatus { Running, Succeeded, Failed };
/// Why a mode failed.
enum class FailureReason { None, Fell, MissedGrasp, Timeout, Diverged, PreconditionLost };
const char* toString(ModeStatus status);
const char* toString(FailureReason reason);

/// How the mode is doing after an update. A failure is final: later updates keep it.
struct ModeResult {
  ModeStatus status = ModeStatus::Running;
  FailureReason reason = FailureReason::None;
  std::string message;  ///< why it succeeded or failed

  static ModeResult running() { return {}; }
  static ModeResult succeeded(std::string why) {
    return {ModeStatus::Succeeded, FailureReason::None, std::move(why)};
  }
  static ModeResult failed(FailureReason reason, std::string why) {
    return {ModeStatus::Failed, reason, std::move(why)};
  }
  bool failed() const { return status == ModeStatus::Failed; }
};

/// What a mode asks of one gripper at this tick boundary.
enum class GripperCommand {
  Keep,   ///< leave it as it is
  Open,   ///< let go (and disarm)
  Close,  ///< close now: holds a branch within reach
  Arm,    ///< close by reflex once a branch comes within reach
};

/// Time and step of one control tick, and the robot as the sensors see it.
struct ControlInput {
  double t = 0.0;          ///< simulated time [s]
  double dt = 0.0;         ///< control (= simulation) step [s]
  std::uint64_t step = 0;  ///< world steps so far
  const RobotState* state = nullptr;
};

/// What one update asks of the PD/motor layer: tau = gain_scale * (kp e + kd e_dot) + tau_ff,
/// then clamped by the motors (robots::OdeRobot::applyTorques).
struct ControlOutput {
  Eigen::VectorXd q_des;       ///< desired joint positions [rad]
  Eigen::VectorXd qd_des;      ///< desired joint rates [rad/s]
  Eigen::VectorXd tau_ff;      ///< feed-forward torque [N m], 0 by default
  Eigen::VectorXd gain_scale;  ///< per-joint factor on the PD gains, 1 by default
  std::array<GripperCommand, 2> grippers{GripperCommand::Keep, GripperCommand::Keep};  ///< per side

  /// Sizes every vector for `dof` joints with the defaults (no feed-forward, gains as designed).
  void reset(int dof);
  /// Commands the gripper of `side`.
  void gripper(robots::Side side, GripperCommand c) { grippers[robots::sideIndex(side)] = c; }
};

/// The commands in force when one mode hands the robot to the next.
struct Handover {
  double t = 0.0;          ///< [s]
  Eigen::VectorXd q_des;   ///< [rad]
  Eigen::VectorXd qd_des;  ///< [rad/s]
};

/// What configure() may use: the model (with its semantics), the world as the robot knows it (a
/// map: where the terrain and branches are), and the control step.
struct ModeContext {
  const robots::RobotModel* model = nullptr;
  const world::WorldSpec* world = nullptr;
  double dt = 0.001;  ///< [s]
};

/// Whether a mode can take over the robot in its present state, and why not.
struct Precondition {
  bool ok = true;
  std::string why;
  static Precondition yes() { return {}; }
  static Precondition no(std::string reason) { return {false, std::move(reason)}; }
};

class ModeController {
 public:
  /// `name`: the mode as the registry and the planner's routes spell it ("brachiation", "hold").
  explicit ModeController(std::string name) : name_(std::move(name)) {}
  virtual ~ModeController() = default;
  ModeController(const ModeController&) = delete;
  ModeController& operator=(const ModeController&) = delete;

  const std::string& name() const { return name_; }
  ModeLifecycle lifecycle() const { return lifecycle_; }
  const ModeResult& result() const { return result_; }

  /// Reads and checks the mode's parameters against the model and the world; InputError (naming
  /// the parameter) when they cannot work. Unconfigured or Inactive -> Inactive.
  void configure(const ModeContext& context);
  /// Only in Inactive.
  Precondition canActivate(const RobotState& state) const;
  /// Takes over from `handover` at tick time `state.t`. Inactive -> Active; the precondition must
  /// hold (the control loop checks it first).
  void activate(const RobotState& state, const Handover& handover);
  /// One control tick. Only in Active. Fills `out` (reset to the defaults before the hook runs);
  /// a non-finite command fails the mode (Diverged) instead of reaching the motors.
  const ModeResult& update(const ControlInput& input, ControlOutput& out);
  /// Stops at time t [s] and returns the commands in force. Active -> Inactive.
  Handover deactivate(double t);

 protected:
  virtual void onConfigure(const ModeContext& context) = 0;
  virtual Precondition onCanActivate(const RobotState& state) const = 0;
  virtual void onActivate(const RobotState& state, const Handover& handover) = 0;
  virtual ModeResult onUpdate(const ControlInput& input, ControlOutput& out) = 0;
  virtual void onDeactivate(double /*t*/) {}

 private:
  void require(ModeLifecycle state, const char* call) const;

  std::string name_;
  ModeLifecycle lifecycle_ = ModeLifecycle::Unconfigured;
  ModeResult result_;
  Handover last_;  ///< the commands of the latest update
};

}  // namespace mloco::locomotion
