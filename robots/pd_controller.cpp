#include "robots/pd_controller.hpp"

#include "robots/robot_semantics.hpp"

#include <algorithm>
#include <cmath>

namespace mloco::robots {

namespace {

/// Inertia about the axis of `joint` of the links under it, walking through fixed joints always and
/// through movable joints only when `through` says so.
template <typename Through>
double inertiaUnder(const RobotModel& model, int joint, Through through) {
  const Joint& j = model.joints()[joint];
  const auto poses = model.linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.dof()));
  const Eigen::Isometry3d& X_WJ = poses[j.child_link];
  const Eigen::Vector3d axis = (X_WJ.rotation() * j.axis).normalized();
  double total = 0.0;
  std::vector<int> stack{j.child_link};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    for (int c : model.links()[l].child_joints)
      if (model.joints()[c].type == JointType::Fixed || through(c, axis, poses))
        stack.push_back(model.joints()[c].child_link);
    const Inertial& in = model.links()[l].inertial;
    if (in.mass <= 0.0) continue;
    if (j.type == JointType::Prismatic) {
      total += in.mass;
      continue;
    }
    const Eigen::Matrix3d I_W = poses[l].rotation() * in.inertia * poses[l].rotation().transpose();
    const Eigen::Vector3d r = poses[l] * in.com - X_WJ.translation();
    const Eigen::Vector3d r_perp = r - r.dot(axis) * axis;
    total += axis.dot(I_W * axis) + in.mass * r_perp.squaredNorm();
  }
  return total;
}

}  // namespace

double distalInertia(const RobotModel& model, int joint) {
  return inertiaUnder(model, joint, [](int, const Eigen::Vector3d&, const auto&) { return true; });
}

double immediateInertia(const RobotModel& model, int joint) {
  return inertiaUnder(model, joint, [&](int c, const Eigen::Vector3d& axis, const auto& poses) {
    const Joint& child = model.joints()[c];
    const Eigen::Vector3d child_axis = poses[child.child_link].rotation() * child.axis;
    return std::abs(child_axis.normalized().dot(axis)) < 0.9;
  });
}

PdController PdController::fromModel(const RobotModel& model, double dt, double full_effort_error,
                                     double zeta) {
  std::vector<PdGains> gains;
  for (int index : model.movableJoints()) {
    const Joint& j = model.joints()[index];
    const double motor = model.semantics().reflectedInertia(j.q_index);
    const double inertia = std::max(distalInertia(model, index) + motor, 1e-6);
    // The explicit step is stable only if omega*dt and kd*dt/I stay small for the inertia that the
    // joint moves before the next compliant joint about the same axis takes over (its motor's
    // reflected inertia included).
    const double rigid = std::max(immediateInertia(model, index) + motor, 1e-6);
    const double omega_max = 0.25 / dt;
    double kp = j.effort / full_effort_error;
    kp = std::min(kp, rigid * omega_max * omega_max);
    double kd = 2.0 * zeta * std::sqrt(kp * inertia);
    kd = std::min(kd, 0.3 * rigid / dt);
    gains.push_back({kp, kd});
  }
  return PdController(std::move(gains));
}

Eigen::VectorXd PdController::torques(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                      const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des) const {
  Eigen::VectorXd tau(q.size());
  for (int k = 0; k < q.size(); ++k)
    tau[k] = gains_[k].kp * (q_des[k] - q[k]) + gains_[k].kd * (qd_des[k] - qd[k]);
  return tau;
}

void PdController::torques(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& q_des,
                           const Eigen::VectorXd& qd_des, const Eigen::VectorXd& gain_scale,
                           const Eigen::VectorXd& tau_ff, Eigen::VectorXd& tau) const {
  for (int k = 0; k < q.size(); ++k) {
    const double s = gain_scale[k];
    tau[k] = (s * gains_[k].kp) * (q_des[k] - q[k]) + (s * gains_[k].kd) * (qd_des[k] - qd[k]) + tau_ff[k];
  }
}

}  // namespace mloco::robots
