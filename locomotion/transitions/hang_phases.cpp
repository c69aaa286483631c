#include "locomotion/transitions/hang_phases.hpp"

#include <memory>

#include "core/cubic_spline.hpp"
#include "robots/robot_semantics.hpp"

namespace mloco::locomotion::transitions {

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

PhaseSequence::PhaseSequence(std::vector<LimbGroup> groups, const Eigen::VectorXd& q0)
    : groups_(std::move(groups)), controller_(q0) {
  controller_.update(0.0);
}

std::string PhaseSequence::start(const std::string& name, double t, double duration,
                                 const Eigen::VectorXd& target) {
  const Eigen::VectorXd from = controller_.desiredPositions();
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
