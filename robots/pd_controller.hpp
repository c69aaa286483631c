#pragma once
// The PD feedback layer: per joint tau = kp (q_d - q) + kd (qd_d - qd), clamped at the URDF effort
// limit by OdeRobot::applyTorques. Gains default from the model so that each joint tracks with a
// chosen bandwidth and stays stable at the simulation step.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "robots/robot_model.hpp"

namespace mloco::robots {

struct PdGains {
  double kp = 0.0;  ///< [N m/rad] or [N/m]
  double kd = 0.0;  ///< [N m s/rad] or [N s/m]
};

class PdController {
 public:
  /// Gains from the model: kp makes the full effort at `full_effort_error` [rad] of error; kd
  /// damps the joint's distal inertia (its subtree about the axis at q = 0) with ratio `zeta`;
  /// both are reduced where the explicit step `dt` [s] would be unstable.
  static PdController fromModel(const RobotModel& model, double dt, double full_effort_error = 0.12,
                                double zeta = 0.9);
  explicit PdController(std::vector<PdGains> gains) : gains_(std::move(gains)) {}

  const std::vector<PdGains>& gains() const { return gains_; }
  void setGains(int q_index, const PdGains& gains) { gains_.at(q_index) = gains; }

  /// Torques before the effort clamp.
  Eigen::VectorXd torques(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& q_des,
                          const Eigen::VectorXd& qd_des) const;
  /// The same with each joint's gains scaled by `gain_scale` and `tau_ff` added, into `tau`
  /// (sized like q; no allocation).
  void torques(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& q_des,
               const Eigen::VectorXd& qd_des, const Eigen::VectorXd& gain_scale,
               const Eigen::VectorXd& tau_ff, Eigen::VectorXd& tau) const;

 private:
  std::vector<PdGains> gains_;
};

/// Inertia of everything distal to movable joint `joint` about its axis at q = 0 [kg m^2] (or the
/// distal mass [kg] for a prismatic joint).
double distalInertia(const RobotModel& model, int joint);
/// The same, stopping at the next movable joint with (nearly) the same axis: what the joint turns
/// rigidly when that joint gives way.
double immediateInertia(const RobotModel& model, int joint);

}  // namespace mloco::robots
