#include "locomotion/brachiation/leg_clearance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "world/support_height.hpp"

namespace mloco::locomotion::brachiation {

bool clearAt(const world::WorldSpec& world, const robots::RobotModel& model, int grip_link,
             const Eigen::VectorXd& q, const SwingClearance& where, double theta) {
  // Hanging still, the COM is straight below the grip: the body (in the model's frame) is turned
  // about its y axis until it is, then to its heading in W, then swung about the branch.
  const std::vector<Eigen::Isometry3d> X = model.linkPoses(Eigen::Isometry3d::Identity(), q);
  const Eigen::Vector3d grip = X[grip_link].translation();
  const Eigen::Vector3d d = model.centreOfMass(X) - grip;
  const Eigen::Matrix3d R_hang = (Eigen::AngleAxisd(where.heading, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(std::atan2(d.x(), -d.z()), Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, where.branch_axis).toRotationMatrix() * R_hang;
  for (std::size_t l = 0; l < model.links().size(); ++l)
    for (const robots::Shape& shape : model.links()[l].collisions)
      for (const Eigen::Vector3d& k : robots::boundingCorners(shape)) {
        const Eigen::Vector3d p = where.grip_W + R * (X[l] * shape.pose * k - grip);
        const auto support = world::supportHeight(world, p.head<2>());
        if (support && p.z() < *support + where.margin) return false;
      }
  return true;
}

double kneeFloor(const world::WorldSpec& world, const robots::RobotModel& model, int grip_link,
                 Eigen::VectorXd q, const int knees[2], const int hips[2], double hip_center,
                 double hip_amplitude, const SwingClearance& where) {
  // The pump keeps the hips a quarter period from the swing: at the extremes they pass the centre,
  // at the bottom they are a full amplitude from it. Sampled on that ellipse, and on one half its
  // size (a swing building up).
  const auto fits = [&](double knee) {
    for (double size : {0.5, 1.0})
      for (int k = 0; k < 16; ++k) {
        const double phi = 2.0 * M_PI * k / 16.0;
        for (int s = 0; s < 2; ++s) {
          q[knees[s]] = knee;
          q[hips[s]] = hip_center + size * hip_amplitude * std::sin(phi);
        }
        if (!clearAt(world, model, grip_link, q, where, size * where.swing * std::cos(phi))) return false;
      }
    return true;
  };
  const robots::Joint& knee = model.joints()[model.movableJoints()[knees[0]]];
  const double lo = std::max(0.0, knee.lower), hi = knee.upper;
  if (fits(lo)) return 0.0;
  if (!fits(hi)) return std::numeric_limits<double>::quiet_NaN();
  double a = lo, b = hi;  // a does not fit, b does
  for (int k = 0; k < 16; ++k) {
    const double m = 0.5 * (a + b);
    (fits(m) ? b : a) = m;
  }
  return b;
}

}  // namespace mloco::locomotion::brachiation
