#include "robots/robot_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.hpp"

namespace mloco::robots {
namespace {

/// Rotates X_WRoot about the line through `pivot` along `axis` by `angle`.
Eigen::Isometry3d rotateAbout(const Eigen::Isometry3d& X, const Eigen::Vector3d& pivot,
                              const Eigen::Vector3d& axis, double angle) {
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = pivot;
  return T * R * T.inverse() * X;
}

double groundHeightAt(const world::WorldSpec& w, const Eigen::Vector2d& p) {
  double h = w.ground.height;
  for (const auto& patch : w.patches)
    if (patch.area.contains(p)) h = std::max(h, patch.top);
  return h;
}

/// The lowest point [m] of the collision shapes of `links` (boxes and cylinders by their corners).
double lowestPoint(const RobotModel& model, const std::vector<Eigen::Isometry3d>& poses,
                   const std::vector<int>& links) {
  double low = std::numeric_limits<double>::infinity();
  for (int l : links)
    for (const Shape& shape : model.links()[l].collisions) {
      const Eigen::Isometry3d X = poses[l] * shape.pose;
      if (shape.kind == Shape::Sphere) {
        low = std::min(low, X.translation().z() - shape.size.x());
        continue;
      }
      for (const Eigen::Vector3d& corner : boundingCorners(shape)) low = std::min(low, (X * corner).z());
    }
  return low;
}

std::vector<int> contactLinksOf(const RobotSemantics& sem, EndEffectorKind kind) {
  std::vector<int> links;
  for (const EndEffector& e : sem.endEffectors())
    if (e.kind == kind) links.insert(links.end(), e.contact_links.begin(), e.contact_links.end());
  return links;
}

/// The root pitch [rad] about the (yawed) y axis that levels the knuckle pads with the soles in
/// posture q (the hands with every link their knuckle or hook senses): bisection on the height
/// difference (0 when the robot has not both).
double levellingPitch(const RobotModel& model, const Eigen::Isometry3d& X_yaw, const Eigen::VectorXd& q) {
  std::vector<int> hands = contactLinksOf(model.semantics(), EndEffectorKind::Knuckle);
  const std::vector<int> hooks = contactLinksOf(model.semantics(), EndEffectorKind::Hook);
  if (!hands.empty())
    hands.insert(hands.end(), hooks.begin(), hooks.end());  // a closed finger may hang lower
  const std::vector<int> feet = contactLinksOf(model.semantics(), EndEffectorKind::Sole);
  if (hands.empty() || feet.empty()) return 0.0;
  auto difference = [&](double pitch) {
    Eigen::Isometry3d X = X_yaw;
    X.linear() = X_yaw.linear() * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const auto poses = model.linkPoses(X, q);
    return lowestPoint(model, poses, hands) - lowestPoint(model, poses, feet);
  };
  double lo = -1.5, hi = 1.5;  // hands rise as the root pitches back (negative pitch)
  if (difference(lo) * difference(hi) > 0.0) return 0.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (difference(mid) * difference(lo) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

StartPose resolveStart(const RobotModel& model, const world::WorldSpec& w, const world::StartSpec& start) {
  StartPose pose;
  pose.q = Eigen::VectorXd::Zero(model.dof());
  const RobotSemantics& sem = model.semantics();
  if (start.mode == world::StartSpec::Mode::Stand) {
    if (sem.posture("stand")) pose.q = sem.apply("stand", pose.q);
    pose.X_WRoot.linear() = Eigen::AngleAxisd(start.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (!start.posture.empty()) {
      if (!sem.posture(start.posture))
        throw core::InputError(w.source, "start.posture",
                               "the robot has no posture named '" + start.posture + "'");
      pose.q = sem.apply(start.posture, pose.q);
      const double pitch = levellingPitch(model, pose.X_WRoot, pose.q);
      pose.X_WRoot.linear() =
          pose.X_WRoot.linear() * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    }
    if (start.lying != world::StartSpec::Lying::No) {
      // The head towards the yaw: the trunk's z axis along the heading, its front (x) down on
      // the front, up on the back; on a side, that side's (y) axis down.
      Eigen::Matrix3d R = Eigen::AngleAxisd(start.yaw, Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
      if (start.lying == world::StartSpec::Lying::Back)
        R = R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
      else if (start.lying == world::StartSpec::Lying::Left)
        R = R * Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitZ());
      else if (start.lying == world::StartSpec::Lying::Right)
        R = R * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ());
      pose.X_WRoot.linear() = R * Eigen::AngleAxisd(-start.lying_turn, Eigen::Vector3d::UnitZ());
    }
    const auto links = model.linkPoses(pose.X_WRoot, pose.q);
    const double lowest = model.collisionBounds(links).min().z();
    const double ground = groundHeightAt(w, start.position);
    pose.X_WRoot.translation() =
        Eigen::Vector3d(start.position.x(), start.position.y(), ground - lowest + 0.001);
    return pose;
  }
  const world::BranchSpec* branch = w.findBranch(start.branch);
  if (!branch) throw core::InputError(w.source, "start.branch", "no branch named '" + start.branch + "'");
  const world::BranchSpec* second = branch;
  if (!start.second_branch.empty()) {
    second = w.findBranch(start.second_branch);
    if (!second)
      throw core::InputError(w.source, "start.second_branch",
                             "no branch named '" + start.second_branch + "'");
  }
  const std::vector<Side>& sides = start.hands;
  std::vector<int> grips;
  for (Side side : sides) {
    const EndEffector* hook = sem.find(EndEffectorKind::Hook, side);
    if (!hook)
      throw core::InputError(sem.source().empty() ? model.source() : sem.source(),
                             std::string("end_effectors (") + sideName(side) + " hook)",
                             "the robot has no hook to hang from on this side");
    grips.push_back(hook->link);
    pose.q = sem.apply(std::string("hang_") + sideName(side), pose.q);
  }
  pose.holding = sides;
  const int grip0 = grips[0];
  // Put the grip point(s) at the branch centre, then turn the robot about them so its COM hangs
  // straight below (no start swing, no roll torque on the wrist).
  auto gripOf = [&](const std::vector<Eigen::Isometry3d>& links) {
    Eigen::Vector3d grip = links[grip0].translation();
    if (sides.size() > 1) grip = 0.5 * (grip + links[grips[1]].translation());
    return grip;
  };
  auto links = model.linkPoses(pose.X_WRoot, pose.q);
  pose.X_WRoot.translation() += branch->center - gripOf(links);
  for (int iteration = 0; iteration < 4; ++iteration) {
    links = model.linkPoses(pose.X_WRoot, pose.q);
    const Eigen::Vector3d grip = gripOf(links);
    const Eigen::Vector3d d = model.centreOfMass(links) - grip;
    pose.X_WRoot = rotateAbout(pose.X_WRoot, grip, Eigen::Vector3d::UnitY(), std::atan2(d.x(), -d.z()));
    if (sides.size() == 1)
      pose.X_WRoot = rotateAbout(pose.X_WRoot, grip, Eigen::Vector3d::UnitX(), -std::atan2(d.y(), -d.z()));
  }
  // Re-centre the grip point(s) on the branch axis after the turns.
  links = model.linkPoses(pose.X_WRoot, pose.q);
  Eigen::Vector3d grip = links[grip0].translation();
  Eigen::Vector3d on_axis =
      branch->center + (grip - branch->center).dot(branch->direction) * branch->direction;
  if (sides.size() > 1 && second != branch) {
    const Eigen::Vector3d g1 = links[grips[1]].translation();
    const Eigen::Vector3d a1 =
        second->center + (g1 - second->center).dot(second->direction) * second->direction;
    grip = 0.5 * (grip + g1);
    on_axis = 0.5 * (on_axis + a1);
  }
  pose.X_WRoot.translation() += on_axis - grip;
  return pose;
}

std::vector<world::Marker> defaultMarkers(const RobotModel& model, const OdeRobot& robot) {
  std::vector<world::Marker> markers;
  for (const auto& point : model.semantics().markers()) {
    const int body = model.bodyOfLink(point.link);
    world::Marker m;
    m.name = point.name;
    m.body = robot.worldBody(body);
    m.point_B = model.linkInBody(point.link).translation() - model.bodies()[body].inertial.com;
    markers.push_back(m);
  }
  return markers;
}

RobotSimulation::RobotSimulation(const world::WorldSpec& spec, const RobotModel& model,
                                 const StartPose& start, const SimulationOptions& options)
    : model_(model),
      world_(std::make_unique<world::World>(spec, options.seed)),
      pd_(PdController::fromModel(model, spec.timestep)) {
  robot_ = std::make_unique<OdeRobot>(model, *world_, start.X_WRoot, start.q, options.fixed_base,
                                      options.self_collision);
  for (Side side : start.holding) {
    const int g = robot_->gripper(side);
    if (g < 0 || !world_->closeGripper(g))
      throw core::InputError(spec.source.empty() ? spec.name : spec.source,
                             spec.start ? "start.branch" : "start",
                             std::string("the ") + sideName(side) + " hook of robot " + model.source() +
                                 " does not reach a branch at the start pose");
  }
  mocap_ = std::make_unique<world::MotionCapture>(defaultMarkers(model, *robot_), options.mocap_rate,
                                                  options.mocap_noise, options.seed);
  last_tau_ = Eigen::VectorXd::Zero(model.dof());
  qd_ = Eigen::VectorXd::Zero(model.dof());
  mocap_->update(*world_);
}

void RobotSimulation::pdTorques(const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des,
                                const Eigen::VectorXd& gain_scale, const Eigen::VectorXd& tau_ff,
                                Eigen::VectorXd& tau) {
  robot_->velocities(qd_);
  pd_.torques(robot_->positions(), qd_, q_des, qd_des, gain_scale, tau_ff, tau);
}

world::StepResult RobotSimulation::step(const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des) {
  return stepTorques(pd_.torques(robot_->positions(), robot_->velocities(), q_des, qd_des));
}

world::StepResult RobotSimulation::stepTorques(const Eigen::VectorXd& tau) {
  last_tau_ = robot_->applyTorques(tau);
  for (int k = 0; k < model_.dof(); ++k) {
    const Joint& j = model_.joints()[model_.movableJoints()[k]];
    const double ratio = std::abs(last_tau_[k]) / j.effort;
    if (ratio > max_effort_ratio_) {
      max_effort_ratio_ = ratio;
      max_effort_joint_ = j.name;
    }
  }
  const world::StepResult result = world_->step();
  robot_->sense();
  mocap_->update(*world_);
  if (observer_) observer_(*this);
  return result;
}

void RobotSimulation::restore(const SimulationSnapshot& s) {
  world_->restore(s.world);
  robot_->restore(s.robot);
  mocap_->reset(world_->time());
  mocap_->update(*world_);
}

}  // namespace mloco::robots
