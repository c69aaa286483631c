#pragma once
// The lifecycle every locomotion-mode controller follows (after ros2_control): configure once,
// activate when the robot is in a state it can take over, update every control tick with simulated
// time only, deactivate when a switch (requested, applied at a tick boundary) or a failure ends it.
// A controller that fails names the fallback mode that should take over.
#include <Eigen/Core>
#include <string>

#include "robots/robot_simulation.hpp"

namespace mloco::locomotion {

/// What one update asks of the PD layer, and how the mode is doing.
struct ControlOutput {
  Eigen::VectorXd q_des;   ///< desired joint positions [rad]
  Eigen::VectorXd qd_des;  ///< desired joint rates [rad/s]
  enum class Status { Running, Done, Failed } status = Status::Running;
  std::string message;     ///< why Done / Failed
};

class ModeController {
 public:
  virtual ~ModeController() = default;
  /// Mode name as the planner's routes spell it ("brachiation", "biped", "quadruped").
  virtual std::string name() const = 0;
  /// Reads parameters and prepares trajectories; false with `error()` set when they are invalid.
  virtual bool configure(const robots::RobotModel& model) = 0;
  /// Whether the controller can take over the robot in its present state (e.g. a hand on a branch).
  virtual bool canActivate(const robots::RobotSimulation& sim) const = 0;
  virtual void activate(robots::RobotSimulation& sim) = 0;
  /// One control tick at simulated time t [s] with step dt [s]. May command grippers through
  /// `sim.world()` (close, arm, open); all motion goes through the returned PD targets.
  virtual ControlOutput update(robots::RobotSimulation& sim, double t, double dt) = 0;
  virtual void deactivate(robots::RobotSimulation& sim) = 0;
  /// The mode to hand over to when this one fails ("" = none).
  virtual std::string fallback() const { return ""; }
  const std::string& error() const { return error_; }

 protected:
  std::string error_;
};

}  // namespace mloco::locomotion
