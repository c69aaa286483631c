#include "locomotion/quadruped/knuckle_stance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.hpp"

namespace mloco::locomotion::quadruped {
namespace {

using robots::EndEffectorKind;
using robots::JointRole;

const char* kWho = "the quadruped mode";
constexpr double kMinElbow = 0.1;  ///< [rad]

Eigen::Matrix3d pitchRotation(double pitch) {
  return Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

/// The lowest corner [m] (z in the root frame at q = 0) of the collision shapes of `link`.
double lowestZ(const robots::RobotModel& model, const std::vector<Eigen::Isometry3d>& poses, int link) {
  double low = std::numeric_limits<double>::infinity();
  for (const robots::Shape& shape : model.links()[link].collisions) {
    const Eigen::Isometry3d X = poses[link] * shape.pose;
    const Eigen::Vector3d half = shape.kind == robots::Shape::Box ? Eigen::Vector3d(0.5 * shape.size)
                                                                  : Eigen::Vector3d::Constant(shape.size.x());
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                   (c & 4 ? 1 : -1) * half.z());
      low = std::min(low, (X * corner).z());
    }
  }
  return low;
}

/// The half extents (x, y) [m] about `point` of the bottom face (the corners within 1 mm of the
/// lowest) of the box collision shapes of `links` at `poses`.
Eigen::Vector2d bottomFootprint(const robots::RobotModel& model, const std::vector<Eigen::Isometry3d>& poses,
                                const std::vector<int>& links, const Eigen::Vector3d& point) {
  std::vector<Eigen::Vector3d> corners;
  for (int link : links)
    for (const robots::Shape& shape : model.links()[link].collisions) {
      if (shape.kind != robots::Shape::Box) continue;
      const Eigen::Isometry3d X = poses[link] * shape.pose;
      const Eigen::Vector3d half = 0.5 * shape.size;
      for (int c = 0; c < 8; ++c)
        corners.push_back(X * Eigen::Vector3d((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                              (c & 4 ? 1 : -1) * half.z()));
    }
  double low = std::numeric_limits<double>::infinity();
  for (const auto& c : corners) low = std::min(low, c.z());
  Eigen::Vector2d half = Eigen::Vector2d::Zero();
  for (const auto& c : corners)
    if (c.z() < low + 1e-3) half = half.cwiseMax((c - point).head<2>().cwiseAbs());
  return half;
}

int childLink(const robots::RobotModel& model, int q_index) {
  return model.joints()[model.movableJoints()[q_index]].child_link;
}

void requireBelow(const Eigen::Vector3d& top, const Eigen::Vector3d& bottom, const std::string& what) {
  if ((bottom - top).head<2>().norm() > 1e-3 || bottom.z() >= top.z())
    throw core::InputError("", "limbs",
                           std::string(kWho) + " needs limbs hanging straight down at q = 0 (" + what + ")");
}

double cosineLaw(double reach, double a, double b) {
  return std::clamp((reach * reach - a * a - b * b) / (2.0 * a * b), -1.0, 1.0);
}

}  // namespace

QuadrupedKinematics::QuadrupedKinematics(const robots::RobotModel& model) : model_(model) {
  const robots::RobotSemantics& sem = model.semantics();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dof());
  const auto poses = model.linkPoses(Eigen::Isometry3d::Identity(), zero);
  for (int l = 0; l < kLimbs; ++l) {
    LimbGeometry& g = limbs_[l];
    const robots::Side side = limbSide(l);
    if (isFore(l)) {
      const JointRole roles[5] = {JointRole::ShoulderYaw, JointRole::ShoulderPitch, JointRole::ShoulderRoll,
                                  JointRole::Elbow, JointRole::Gripper};
      for (int k = 0; k < 5; ++k) g.q[k] = sem.requireQ(side, roles[k], kWho);
      const robots::EndEffector* knuckle = sem.find(EndEffectorKind::Knuckle, side);
      const robots::EndEffector* hook = sem.find(EndEffectorKind::Hook, side);
      if (!knuckle)
        throw core::InputError(sem.source(), "end_effectors",
                               std::string(kWho) + " needs a " + robots::sideName(side) + " knuckle");
      g.root = poses[childLink(model, g.q[1])].translation();
      const Eigen::Vector3d elbow = poses[childLink(model, g.q[3])].translation();
      const Eigen::Vector3d wrist = poses[knuckle->link].translation();
      requireBelow(g.root, elbow, "shoulder to elbow");
      requireBelow(elbow, wrist, "elbow to knuckle");
      // The pad: the lowest point of the hand with its finger closed (folded under the hand).
      const robots::Joint& grip = model.joints()[model.movableJoints()[g.q[4]]];
      g.gripper_closed = grip.upper - 0.05;  // just off the stop: the ground folds it the rest
      Eigen::VectorXd closed = zero;
      closed[g.q[4]] = g.gripper_closed;
      const auto closed_poses = model.linkPoses(Eigen::Isometry3d::Identity(), closed);
      double pad = lowestZ(model, closed_poses, knuckle->link);
      if (hook && hook->finger_link >= 0)
        pad = std::min(pad, lowestZ(model, closed_poses, hook->finger_link));
      g.upper = (elbow - g.root).norm();
      g.lower = elbow.z() - pad;
    } else {
      const JointRole roles[5] = {JointRole::HipRoll, JointRole::HipPitch, JointRole::Knee,
                                  JointRole::AnklePitch, JointRole::AnkleRoll};
      for (int k = 0; k < 5; ++k) g.q[k] = sem.requireQ(side, roles[k], kWho);
      const robots::EndEffector* sole = sem.find(EndEffectorKind::Sole, side);
      if (!sole)
        throw core::InputError(sem.source(), "end_effectors",
                               std::string(kWho) + " needs a " + robots::sideName(side) + " sole");
      g.root = poses[childLink(model, g.q[1])].translation();
      const Eigen::Vector3d knee = poses[childLink(model, g.q[2])].translation();
      const Eigen::Vector3d ankle = poses[childLink(model, g.q[3])].translation();
      requireBelow(g.root, knee, "hip to knee");
      requireBelow(knee, ankle, "knee to ankle");
      g.upper = (knee - g.root).norm();
      g.lower = (ankle - knee).norm();
      g.foot_offset = poses[sole->link].translation() - ankle;
      g.footprint = bottomFootprint(model, poses, sole->contact_links, poses[sole->link].translation());
    }
  }
}

void QuadrupedKinematics::solveArm(const LimbGeometry& g, const Eigen::Vector3d& d,
                                   Eigen::VectorXd& q) const {
  // Hand = Ry(pitch) Rx(roll) u, u = (l2 sin e, 0, -(l1 + l2 cos e)): e from the reach, the roll
  // from the lateral offset, the pitch from the remaining sagittal angle.
  const double l1 = g.upper, l2 = g.lower;
  // The elbow stays off its stop and the straight-arm singularity: at least kMinElbow flexed.
  const double longest = std::sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * std::cos(kMinElbow));
  const double reach = std::clamp(d.norm(), std::abs(l1 - l2) + 1e-3, longest);
  const double e = std::acos(cosineLaw(reach, l1, l2));
  const double ux = l2 * std::sin(e), uz = -(l1 + l2 * std::cos(e));
  const double roll = std::asin(std::clamp(-d.y() / uz, -1.0, 1.0));
  const double pitch = std::atan2(d.x(), d.z()) - std::atan2(ux, std::cos(roll) * uz);
  q[g.q[0]] = 0.0;
  q[g.q[1]] = std::remainder(pitch, 2.0 * M_PI);
  q[g.q[2]] = roll;
  q[g.q[3]] = e;
  q[g.q[4]] = g.gripper_closed;
}

void QuadrupedKinematics::solveLeg(const LimbGeometry& g, const Eigen::Vector3d& sole, double trunk_pitch,
                                   Eigen::VectorXd& q) const {
  // Ankle = Rx(roll) Ry(pitch) u, u = (-l2 sin k, 0, -(l1 + l2 cos k)); the sole flat in the level frame.
  const Eigen::Vector3d d = sole - pitchRotation(-trunk_pitch) * g.foot_offset - g.root;
  const double l1 = g.upper, l2 = g.lower;
  const double reach = std::clamp(d.norm(), std::abs(l1 - l2) + 1e-3, l1 + l2 - 1e-6);
  const double k = std::acos(cosineLaw(reach, l1, l2));
  const double roll = std::atan2(d.y(), -d.z());
  const double b = -std::hypot(d.y(), d.z());
  const double ux = -l2 * std::sin(k), uz = -(l1 + l2 * std::cos(k));
  const double pitch = std::atan2(d.x(), b) - std::atan2(ux, uz);
  q[g.q[0]] = roll;
  q[g.q[1]] = std::remainder(pitch, 2.0 * M_PI);
  q[g.q[2]] = k;
  q[g.q[3]] = -trunk_pitch - q[g.q[1]] - k;
  q[g.q[4]] = -roll;
}

void QuadrupedKinematics::solve(int l, const Eigen::Vector3d& target, double pitch,
                                Eigen::VectorXd& q) const {
  const LimbGeometry& g = limbs_[l];
  if (isFore(l))
    solveArm(g, target - g.root, q);
  else
    solveLeg(g, target, pitch, q);
}

Stance QuadrupedKinematics::stance(const StanceParams& p) const {
  Stance s;
  const LimbGeometry& arm = limbs_[LeftFore];
  const LimbGeometry& leg = limbs_[LeftHind];
  const double arm_reach = std::sqrt(arm.upper * arm.upper + arm.lower * arm.lower +
                                     2.0 * arm.upper * arm.lower * std::cos(p.elbow_flex));
  const double shoulder_height = std::sqrt(
      std::max(arm_reach * arm_reach - p.arm_forward * p.arm_forward - p.hand_out * p.hand_out, 1e-6));
  const double hip_height = p.leg_extension * (leg.upper + leg.lower) - leg.foot_offset.z();
  // Pitch the trunk until the shoulders stand `shoulder_height - hip_height` above the hips.
  const Eigen::Vector3d spine = arm.root - leg.root;
  const double rise = shoulder_height - hip_height;
  double lo = 0.0, hi = 1.4;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((pitchRotation(mid) * spine).z() > rise ? lo : hi) = mid;
  }
  s.pitch = 0.5 * (lo + hi);
  const Eigen::Matrix3d R = pitchRotation(s.pitch);
  s.base_height = hip_height - (R * leg.root).z();
  double foot_width = 0.5 * (p.min_foot_width + p.max_foot_width);
  s.q = Eigen::VectorXd::Zero(model_.dof());
  for (int iteration = 0; iteration < 4; ++iteration) {
    for (int l = 0; l < kLimbs; ++l) {
      const double sign = limbSide(l) == robots::Side::Left ? 1.0 : -1.0;
      const Eigen::Vector3d root = R * limbs_[l].root;
      s.contact[l] = isFore(l) ? Eigen::Vector3d(root.x() + p.arm_forward, root.y() + sign * p.hand_out, 0.0)
                               : Eigen::Vector3d(root.x() + p.foot_forward, sign * foot_width, 0.0);
      s.contact[l].z() = -s.base_height;
      solve(l, R.transpose() * s.contact[l], s.pitch, s.q);
    }
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R;
    s.com = model_.centreOfMass(model_.linkPoses(X, s.q));
    // The diagonal from a knuckle to the opposite sole passes through the COM.
    const Eigen::Vector3d& hand = s.contact[LeftFore];
    const double xf = s.contact[LeftHind].x();
    const double t = (xf - hand.x()) / std::min(s.com.x() - hand.x(), -1e-3);
    foot_width = std::clamp(hand.y() * (t - 1.0), p.min_foot_width, p.max_foot_width);
  }
  return s;
}

}  // namespace mloco::locomotion::quadruped
