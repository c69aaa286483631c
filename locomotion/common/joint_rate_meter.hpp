#pragma once
// Per-step joint meter of an episode: the largest measured |qd| against each joint's velocity limit
// (and which joint), the share of steps with some joint beyond its limit, and the mechanical work
// sum |tau qd| dt. Episode runners (walking, transitions) feed it after every world step.
#include <Eigen/Core>
#include <cmath>

#include "robots/robot_simulation.hpp"

namespace mloco::locomotion {

struct JointRateMeter {
  double max_ratio = 0.0;    ///< largest |qd| / velocity limit
  int max_joint = -1;        ///< its movable-joint index (-1 before a step)
  double work = 0.0;         ///< sum |tau qd| dt [J]
  long steps = 0, over = 0;  ///< steps, and those with a joint beyond its rate limit
  Eigen::VectorXd qd;

  /// Reads the joint rates and last torques of `sim` after a step.
  void update(const robots::RobotSimulation& sim) {
    sim.robot().velocities(qd);
    const auto& model = sim.model();
    const Eigen::VectorXd& tau = sim.lastTorques();
    bool beyond = false;
    ++steps;
    for (int k = 0; k < model.dof(); ++k) {
      const robots::Joint& j = model.joints()[model.movableJoints()[k]];
      work += std::abs(tau[k] * qd[k]) * sim.timestep();
      if (j.velocity <= 0.0) continue;
      const double r = std::abs(qd[k]) / j.velocity;
      beyond = beyond || r > 1.0;
      if (r > max_ratio) {
        max_ratio = r;
        max_joint = k;
      }
    }
    if (beyond) ++over;
  }
  /// The share of the steps with some joint beyond its rate limit.
  double overShare() const { return steps > 0 ? static_cast<double>(over) / steps : 0.0; }
};

}  // namespace mloco::locomotion
