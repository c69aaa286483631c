#include "locomotion/biped/leg_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.hpp"

namespace mloco::locomotion::biped {
namespace {

using robots::JointRole;
using robots::Side;

[[noreturn]] void refuse(const std::string& reason) {
  throw core::InputError("", "biped", reason);
}

/// The link moved by coordinate `q` (its joint's child link).
int childLinkOfQ(const robots::RobotModel& model, int q) {
  return model.joints()[model.movableJoints()[q]].child_link;
}

LegJoints legJoints(const robots::RobotSemantics& s, Side side) {
  LegJoints j;
  j.hip_roll = s.requireQ(side, JointRole::HipRoll, "biped walking");
  j.hip_pitch = s.requireQ(side, JointRole::HipPitch, "biped walking");
  j.knee = s.requireQ(side, JointRole::Knee, "biped walking");
  j.ankle_pitch = s.requireQ(side, JointRole::AnklePitch, "biped walking");
  j.ankle_roll = s.requireQ(side, JointRole::AnkleRoll, "biped walking");
  return j;
}

/// The foot's collision box among the sole's contact links (the largest by footprint).
void readFoot(const robots::RobotModel& model, const robots::EndEffector& sole,
              const std::vector<Eigen::Isometry3d>& X, LegGeometry& leg) {
  double best = 0.0;
  const Eigen::Vector3d p_sole = X[sole.link].translation();
  for (int link : sole.contact_links)
    for (const auto& shape : model.links()[link].collisions) {
      if (shape.kind != robots::Shape::Box || shape.size.x() * shape.size.y() <= best) continue;
      best = shape.size.x() * shape.size.y();
      leg.foot_length = shape.size.x();
      leg.foot_width = shape.size.y();
      leg.foot_centre_x = (X[link] * shape.pose).translation().x() - p_sole.x();
    }
  if (best <= 0.0) refuse(std::string("the ") + sole.name + " has no box collision shape to stand on");
}

LegGeometry readLeg(const robots::RobotModel& model, Side side, const std::vector<Eigen::Isometry3d>& X) {
  LegGeometry leg;
  leg.joints = legJoints(model.semantics(), side);
  const auto at = [&](int q) { return X[childLinkOfQ(model, q)].translation(); };
  const LegJoints& j = leg.joints;
  if ((at(j.hip_roll) - at(j.hip_pitch)).norm() > 1e-6)
    refuse(std::string("the ") + robots::sideName(side) + " hip roll and pitch axes do not meet");
  if ((at(j.ankle_pitch) - at(j.ankle_roll)).norm() > 1e-6)
    refuse(std::string("the ") + robots::sideName(side) + " ankle pitch and roll axes do not meet");
  leg.hip = at(j.hip_pitch);
  leg.thigh = (at(j.knee) - leg.hip).norm();
  leg.shank = (at(j.ankle_pitch) - at(j.knee)).norm();
  const robots::EndEffector* sole = model.semantics().find(robots::EndEffectorKind::Sole, side);
  if (!sole) refuse(std::string("the robot has no ") + robots::sideName(side) + " sole");
  leg.sole = X[sole->link].translation() - at(j.ankle_roll);
  readFoot(model, *sole, X, leg);
  if (!(leg.thigh > 0.0 && leg.shank > 0.0)) refuse("a thigh or shank of zero length");
  return leg;
}

}  // namespace

BipedGeometry BipedGeometry::fromModel(const robots::RobotModel& model) {
  const auto X = model.linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.dof()));
  BipedGeometry g;
  g.legs[0] = readLeg(model, Side::Left, X);
  g.legs[1] = readLeg(model, Side::Right, X);
  g.total_mass = model.totalMass();
  return g;
}

LegAngles solveLeg(const LegGeometry& leg, const Eigen::Vector3d& d) {
  LegAngles a;
  // Roll about x turns the leg's plane towards the ankle; the rest is a planar two-link chain.
  a.hip_roll = std::atan2(d.y(), -d.z());
  const double down = std::hypot(d.y(), d.z());
  const double l1 = leg.thigh, l2 = leg.shank;
  const double reach = std::clamp(std::hypot(d.x(), down), std::abs(l1 - l2) + 1e-4, 0.999 * (l1 + l2));
  a.knee = std::acos(std::clamp((reach * reach - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0));
  const double line = std::atan2(-d.x(), down);  // hip pitch that points the thigh at the ankle
  const double inner =
      std::acos(std::clamp((l1 * l1 + reach * reach - l2 * l2) / (2.0 * l1 * reach), -1.0, 1.0));
  a.hip_pitch = line - inner;
  a.ankle_pitch = -(a.hip_pitch + a.knee);
  a.ankle_roll = -a.hip_roll;
  return a;
}

void writeLeg(const LegJoints& j, const LegAngles& a, Eigen::VectorXd& q) {
  q[j.hip_roll] = a.hip_roll;
  q[j.hip_pitch] = a.hip_pitch;
  q[j.knee] = a.knee;
  q[j.ankle_pitch] = a.ankle_pitch;
  q[j.ankle_roll] = a.ankle_roll;
}

}  // namespace mloco::locomotion::biped
