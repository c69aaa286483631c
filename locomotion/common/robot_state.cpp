#include "locomotion/common/robot_state.hpp"

#include "robots/robot_simulation.hpp"

namespace mloco::locomotion {

const EndEffectorState* RobotState::endEffector(robots::EndEffectorKind kind, robots::Side side) const {
  for (const auto& e : end_effectors)
    if (e.effector->kind == kind && e.effector->side == side) return &e;
  return nullptr;
}

void StateEstimator::estimate(const robots::RobotSimulation& sim, RobotState& state) {
  const robots::OdeRobot& robot = sim.robot();
  const robots::RobotModel& model = sim.model();
  const world::World& world = sim.world();
  state.t = sim.time();
  state.step = world.steps();
  state.q = robot.positions();
  state.qd.resize(robot.dof());
  robot.velocities(state.qd);
  state.X_WBase = robot.linkPose(0);
  const world::BodyState base = world.bodyState(robot.worldBody(0));
  state.v_WBase = base.linear_velocity;
  state.w_WBase = base.angular_velocity;
  state.com = robot.centreOfMass();
  state.com_velocity = robot.centreOfMassVelocity();
  const auto& effectors = model.semantics().endEffectors();
  state.end_effectors.resize(effectors.size());
  for (std::size_t i = 0; i < effectors.size(); ++i) {
    state.end_effectors[i].effector = &effectors[i];
    state.end_effectors[i].X_WE = robot.linkPose(effectors[i].link);
  }
  contacts(sim, state);
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    HookState& h = state.hooks[robots::sideIndex(side)];
    const int g = robot.gripper(side);
    h.present = g >= 0;
    if (!h.present) continue;
    h.held_branch = world.heldBranch(g);
    h.armed = world.armed(g);
    h.grip_point_W = world.gripPoint(g);
    h.grasp_force = world.graspForce(g);
  }
  state.tracker = &sim.mocap();
}

void StateEstimator::contacts(const robots::RobotSimulation& sim, RobotState& state) {
  const auto& effectors = sim.model().semantics().endEffectors();
  if (effectors_of_link_.size() != sim.model().links().size()) {
    effectors_of_link_.assign(sim.model().links().size(), {});
    for (std::size_t i = 0; i < effectors.size(); ++i)
      for (int l : effectors[i].contact_links) effectors_of_link_[l].push_back(static_cast<int>(i));
  }
  for (std::size_t i = 0; i < effectors.size(); ++i) {
    ContactState& c = state.end_effectors[i].contact;
    c.force = sim.robot().contactForce(effectors[i]);
    c.cop.setZero();
    c.normal_force = 0.0;
    c.points = 0;
  }
  for (const world::ContactPoint& p : sim.world().contacts()) {
    if (p.link < 0 || p.link >= static_cast<int>(effectors_of_link_.size())) continue;
    const double fn = std::max(0.0, p.force.dot(p.normal));
    for (int i : effectors_of_link_[p.link]) {
      ContactState& c = state.end_effectors[i].contact;
      c.cop += fn * p.position;
      c.normal_force += fn;
      ++c.points;
    }
  }
  for (auto& e : state.end_effectors) {
    ContactState& c = e.contact;
    c.cop = c.normal_force > 0.0 ? Eigen::Vector3d(c.cop / c.normal_force) : e.X_WE.translation();
    c.in_contact = c.normal_force > threshold_;
  }
}

}  // namespace mloco::locomotion
