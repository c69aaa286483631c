#include "locomotion/transitions/hang_phases.hpp"

#include <cmath>
#include <memory>
#include <optional>

#include "core/errors.hpp"

#include "core/cubic_spline.hpp"
#include "robots/robot_semantics.hpp"

namespace mloco::locomotion::transitions {

namespace {

/// The trunk's x axis on the ground plane, unit length.
Eigen::Vector3d levelForward(const RobotState& s) {
  Eigen::Vector3d fwd = s.X_WBase.linear().col(0);
  fwd.z() = 0.0;
  fwd.normalize();
  return fwd;
}

/// The mean position of the soles touching the ground; none when neither does.
std::optional<Eigen::Vector3d> loadedSoleCentre(const RobotState& s) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int loaded = 0;
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const EndEffectorState* sole = s.endEffector(robots::EndEffectorKind::Sole, side);
    if (!sole || !sole->contact.in_contact) continue;
    centre += sole->X_WE.translation();
    ++loaded;
  }
  if (loaded == 0) return std::nullopt;
  centre /= loaded;
  return centre;
}

}  // namespace

std::vector<LimbGroup> limbGroups(const robots::RobotModel& model, const std::string& who) {
  using robots::JointRole;
  const auto& sem = model.semantics();
  std::vector<LimbGroup> groups;
  LimbGroup grippers{"grippers", {}};
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const std::string s = robots::sideName(side);
    LimbGroup arm{s + "_arm", {}}, leg{s + "_leg", {}};
    for (JointRole r :
         {JointRole::ShoulderYaw, JointRole::ShoulderPitch, JointRole::ShoulderRoll, JointRole::Elbow})
      arm.joints.push_back(sem.requireQ(side, r, who));
    for (JointRole r : {JointRole::HipRoll, JointRole::HipPitch, JointRole::Knee, JointRole::AnklePitch,
                        JointRole::AnkleRoll})
      leg.joints.push_back(sem.requireQ(side, r, who));
    grippers.joints.push_back(sem.requireQ(side, JointRole::Gripper, who));
    groups.push_back(arm);
    groups.push_back(leg);
  }
  groups.push_back(grippers);
  return groups;
}

StandingBody::StandingBody(const robots::RobotModel& model, double gravity)
    : model_(model), weight_(model.totalMass() * gravity) {
  const auto& sem = model.semantics();
  const robots::EndEffector* sole = sem.find(robots::EndEffectorKind::Sole, robots::Side::Left);
  if (!sole) throw core::InputError(sem.source(), "end_effectors", "the hang transitions need a left sole");
  const int pitch = sem.requireQ(robots::Side::Left, robots::JointRole::AnklePitch, "the hang transitions");
  const int ankle = model.joints()[model.movableJoints()[pitch]].child_link;
  const auto links = model.linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.dof()));
  sole_to_ankle_ = links[sole->link].inverse() * links[ankle].translation();
}

Eigen::VectorXd StandingBody::leanedBack(Eigen::VectorXd q) const {
  const auto& sem = model_.semantics();
  const auto links = model_.linkPoses(Eigen::Isometry3d::Identity(), q);
  const Eigen::Vector3d com = model_.centreOfMass(links);
  const int k = sem.q(robots::Side::Left, robots::JointRole::AnklePitch);
  const Eigen::Vector3d a = links[model_.joints()[model_.movableJoints()[k]].child_link].translation();
  const double lean = std::atan2(com.x() - a.x(), com.z() - a.z());  // small: shift over height
  for (robots::Side side : {robots::Side::Left, robots::Side::Right})
    q[sem.q(side, robots::JointRole::AnklePitch)] += lean;
  return q;
}

void StandingBody::holdAnkles(const RobotState& s, double share, double damping, ControlOutput& out) const {
  const auto& sem = model_.semantics();
  const Eigen::Vector3d fwd = levelForward(s);
  const Eigen::Vector3d side_axis = Eigen::Vector3d::UnitZ().cross(fwd);
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const EndEffectorState* sole = s.endEffector(robots::EndEffectorKind::Sole, side);
    if (!sole || !sole->contact.in_contact) continue;
    const int k = sem.q(side, robots::JointRole::AnklePitch);
    const double arm = (s.com - sole->X_WE * sole_to_ankle_).dot(fwd);
    out.tau_ff[k] += 0.5 * share * weight_ * arm + damping * s.w_WBase.dot(side_axis);
  }
}

void StandingBody::balance(const RobotState& s, const Balance& b, double share, ControlOutput& out) const {
  const auto& sem = model_.semantics();
  const Eigen::Vector3d fwd = levelForward(s);
  const Eigen::Vector3d side_axis = Eigen::Vector3d::UnitZ().cross(fwd);
  const std::optional<Eigen::Vector3d> soles = loadedSoleCentre(s);
  if (!soles || share <= 0.0) return;
  const Eigen::Vector3d& centre = *soles;
  const double e = (s.com - centre).dot(fwd), v = s.com_velocity.dot(fwd);
  const Eigen::Vector3d z = s.X_WBase.linear().col(2);
  const double pitch = std::atan2(z.dot(fwd), z.z()), pitch_rate = s.w_WBase.dot(side_axis);
  // Ankle pitch down (negative) tips the shank and the body forward over the planted foot; hip
  // pitch down (flexion) tips the trunk forward over the legs.
  const double ankle = share * (b.com_gain * e + b.com_damping * v);
  const double hip = share * (b.trunk_gain * pitch + b.trunk_damping * pitch_rate + b.hip_com_gain * e);
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    out.q_des[sem.q(side, robots::JointRole::AnklePitch)] += ankle;
    out.q_des[sem.q(side, robots::JointRole::HipPitch)] += hip;
  }
}

void StandingBody::balanceSideways(const RobotState& s, const SideBalance& b, double share,
                                   ControlOutput& out) const {
  const auto& sem = model_.semantics();
  const Eigen::Vector3d fwd = levelForward(s);
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(fwd);
  const std::optional<Eigen::Vector3d> soles = loadedSoleCentre(s);
  if (!soles || share <= 0.0) return;
  const Eigen::Vector3d& centre = *soles;
  const double e = (s.com - centre).dot(left), v = s.com_velocity.dot(left);
  const Eigen::Vector3d z = s.X_WBase.linear().col(2);
  // The trunk's roll: its top towards its left positive; its rate about the forward axis.
  const double roll = std::atan2(z.dot(left), z.z()), roll_rate = -s.w_WBase.dot(fwd);
  // The roll axes point forward: an ankle roll up (positive) tips the shank, and the body over
  // the planted foot, towards the left; a hip roll up tips the trunk over the legs to the left.
  const double ankle = -share * (b.com_gain * e + b.com_damping * v);
  const double hip = -share * (b.trunk_gain * roll + b.trunk_damping * roll_rate);
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    out.q_des[sem.q(side, robots::JointRole::AnkleRoll)] += ankle;
    out.q_des[sem.q(side, robots::JointRole::HipRoll)] += hip;
  }
}

void StandingBody::easeShoulderGimbal(const RobotState& s, double zone, double gain,
                                      ControlOutput& out) const {
  const auto& sem = model_.semantics();
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const double pitch = s.q[sem.q(side, robots::JointRole::ShoulderPitch)];
    if (std::abs(pitch + M_PI / 2) > zone) continue;
    out.gain_scale[sem.q(side, robots::JointRole::ShoulderYaw)] = gain;
    out.gain_scale[sem.q(side, robots::JointRole::ShoulderRoll)] = gain;
  }
}

PhaseSequence::PhaseSequence(const robots::RobotModel& model, std::vector<LimbGroup> groups,
                             const Eigen::VectorXd& q0)
    : groups_(std::move(groups)), controller_(q0), lower_(model.dof()), upper_(model.dof()) {
  for (int k = 0; k < model.dof(); ++k) {
    const robots::Joint& j = model.joints()[model.movableJoints()[k]];
    lower_[k] = j.lower < j.upper ? j.lower : -1e9;
    upper_[k] = j.lower < j.upper ? j.upper : 1e9;
  }
  controller_.update(0.0);
}

std::string PhaseSequence::start(const std::string& name, double t, double duration,
                                 const Eigen::VectorXd& wanted) {
  const Eigen::VectorXd from = controller_.desiredPositions();
  const Eigen::VectorXd target = wanted.cwiseMax(lower_).cwiseMin(upper_);
  coordinator_ = name + "#" + std::to_string(++count_);
  auto& c = controller_.addCoordinator(coordinator_, duration);
  for (const auto& g : groups_) {
    auto b = std::make_unique<core::BehaviourController>(coordinator_ + "/" + g.name);
    for (int k : g.joints)
      b->addPrimitive(k, core::CubicSpline::clamped({0.0, duration}, {from[k], target[k]}, 0.0, 0.0,
                                                    coordinator_ + "." + g.name));
    c.drive(std::move(b));
  }
  controller_.startCoordinator(coordinator_, t);
  controller_.update(t);
  phase_ = name;
  phase_start_ = t;
  return coordinator_;
}

bool PhaseSequence::phaseFinished() const {
  return !coordinator_.empty() && controller_.coordinatorFinished(coordinator_);
}

void PhaseSequence::update(double t, Eigen::VectorXd& q_des, Eigen::VectorXd& qd_des) {
  controller_.update(t);
  q_des = controller_.desiredPositions();
  qd_des = controller_.desiredVelocities();
}

}  // namespace mloco::locomotion::transitions
