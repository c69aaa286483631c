#pragma once
// The hierarchical behaviour controller: coordinators (phases) over behaviour controllers,
// evaluated at simulated time into one desired position and velocity per actuator for the PD layer.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/behaviour_coordinator.hpp"

namespace mloco::core {

class HierarchicalController {
 public:
  /// `initial` holds one desired position per actuator [rad or m], kept until a behaviour drives
  /// it.
  explicit HierarchicalController(Eigen::VectorXd initial);

  int actuatorCount() const { return static_cast<int>(desired_position_.size()); }

  /// Adds coordinator `name` whose primitives span `duration` = t_st^{m+1} - t_st^m [s].
  BehaviourCoordinator& addCoordinator(const std::string& name, double duration);
  BehaviourCoordinator& coordinator(const std::string& name);
  const BehaviourCoordinator& coordinator(const std::string& name) const;

  /// Starts (or restarts) coordinator `name` at t_st = `t_start` [s]: a fixed schedule when called
  /// ahead of time, an event-triggered start when called with the current time. It takes effect
  /// at the first update() with t >= t_start; its behaviours then get their coefficients
  /// (eq. 4 product over every coordinator addressing them) and running behaviours of other
  /// coordinators that share an actuator with it are halted.
  void startCoordinator(const std::string& name, double t_start);
  /// Halts the running behaviours of `name` and cancels a pending start.
  void stopCoordinator(const std::string& name, double t);
  bool coordinatorStarted(const std::string& name) const;
  /// t_st of the current or pending run of `name` [s]; NaN if never started.
  double coordinatorStartTime(const std::string& name) const;
  /// True once every behaviour of a started coordinator has finished its window.
  bool coordinatorFinished(const std::string& name) const;

  /// Evaluates the desired trajectories at simulated time t [s] (non-decreasing across calls).
  void update(double t);
  /// Desired positions [rad or m] and velocities [rad/s or m/s] after the last update().
  const Eigen::VectorXd& desiredPositions() const { return desired_position_; }
  const Eigen::VectorXd& desiredVelocities() const { return desired_velocity_; }
  /// Names of the behaviours running after the last update(), in the order coordinators and
  /// behaviours were added.
  std::vector<std::string> activeBehaviours() const;
  bool isActive(const std::string& behaviour) const;
  /// Eq. (4): product of the coefficients every coordinator sends to `behaviour`.
  double effectiveActivation(const std::string& behaviour) const;
  BehaviourController& behaviour(const std::string& name) const;

 private:
  struct Phase {
    std::unique_ptr<BehaviourCoordinator> coordinator;
    bool pending = false;  ///< start requested, not yet reached
    bool started = false;  ///< behaviours activated
    double start_time = 0.0;
    long order = 0;  ///< activation order: later starts win conflicts
  };
  Phase& phase(const std::string& name);
  const Phase& phase(const std::string& name) const;
  void activate(Phase& p, double t);
  void checkNames() const;

  std::vector<Phase> phases_;
  Eigen::VectorXd desired_position_;
  Eigen::VectorXd desired_velocity_;
  double last_time_;
  long next_order_ = 0;
};

}  // namespace mloco::core
