#include "robots/ode_robot.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "robots/pd_controller.hpp"

namespace mloco::robots {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStopStiffness = 3000.0;  // [N m/rad] of a mechanical end stop
constexpr double kStopDamping = 20.0;      // [N m s/rad]

double wrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

void setBodyPose(dBodyID body, const Eigen::Isometry3d& X_WB) {
  const Eigen::Vector3d p = X_WB.translation();
  const Eigen::Quaterniond q(X_WB.rotation());
  dBodySetPosition(body, p.x(), p.y(), p.z());
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body, dq);
}

dGeomID createGeom(const Shape& s) {
  switch (s.kind) {
    case Shape::Box:
      return dCreateBox(nullptr, s.size.x(), s.size.y(), s.size.z());
    case Shape::Cylinder:
      return dCreateCylinder(nullptr, s.size.x(), s.size.y());
    case Shape::Sphere:
      return dCreateSphere(nullptr, s.size.x());
  }
  return nullptr;
}

/// The reflected inertia of the motor that drives body `b` (the joint whose child it is) about that
/// joint's axis, in the body frame. ODE has no joint-space armature: adding it to the child body is
/// exact for motion relative to a still parent and adds I_m * w^2 / 2 of the body's absolute rate
/// about the axis otherwise (under 1 % of a whole-body swing's inertia for gorilla2).
Eigen::Matrix3d motorInertia(const RobotModel& model, int b) {
  for (int index : model.movableJoints()) {
    const Joint& j = model.joints()[index];
    if (j.child_body != b || j.type == JointType::Prismatic) continue;
    const double motor = model.semantics().reflectedInertia(j.q_index);
    const Eigen::Vector3d axis_B = model.linkInBody(j.child_link).rotation() * j.axis.normalized();
    return motor * axis_B * axis_B.transpose();
  }
  return Eigen::Matrix3d::Zero();
}

}  // namespace

OdeRobot::OdeRobot(const RobotModel& model, world::World& world, const Eigen::Isometry3d& X_WRoot,
                   const Eigen::VectorXd& q0, bool fixed_base, bool self_collision)
    : model_(model), world_(world) {
  if (q0.size() != model.dof())
    throw core::Error(core::ExitCode::Internal, "initial joint vector has the wrong size");
  const auto link_poses = model.linkPoses(X_WRoot, q0);
  for (std::size_t b = 0; b < model.bodies().size(); ++b) {
    const Body& body = model.bodies()[b];
    const Inertial& in = body.inertial;
    if (!(in.mass > 0.0) || !std::isfinite(in.mass))
      throw core::InputError(model.source(), "link " + body.name,
                             "body mass must be positive to simulate, got " + std::to_string(in.mass));
    dBodyID id = dBodyCreate(world.ode());
    // ODE puts a body's origin at its COM: the ODE frame C is the model body frame B shifted to
    // the COM (same axes); geoms and poses carry that offset.
    const Eigen::Matrix3d I = in.inertia + motorInertia(model, static_cast<int>(b));
    dMass m;
    dMassSetParameters(&m, in.mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    if (!dMassCheck(&m))
      throw core::InputError(model.source(), "link " + body.name, "inertia rejected by ODE");
    dBodySetMass(id, &m);
    const int index = world.addBody(id, body.name);
    world_bodies_.push_back(index);
    for (const Shape& s : body.collisions) {
      dGeomID g = createGeom(s);
      world.addRobotGeom(g, index, s.link);
      Eigen::Isometry3d X_CS = s.pose;
      X_CS.translation() -= in.com;
      const Eigen::Quaterniond qs(X_CS.rotation());
      dGeomSetOffsetPosition(g, X_CS.translation().x(), X_CS.translation().y(), X_CS.translation().z());
      const dQuaternion dq = {qs.w(), qs.x(), qs.y(), qs.z()};
      dGeomSetOffsetQuaternion(g, dq);
    }
  }
  const std::vector<std::pair<int, int>> excluded = pairsTouchingInNamedPostures(X_WRoot);
  placeBodies(X_WRoot, q0);
  if (fixed_base) {
    weld_ = dJointCreateFixed(world.ode(), nullptr);
    dJointAttach(weld_, world.body(world_bodies_[0]), nullptr);
    dJointSetFixed(weld_);
  }
  const auto& movable = model.movableJoints();
  joints_.resize(movable.size());
  for (std::size_t k = 0; k < movable.size(); ++k) {
    const Joint& j = model.joints()[movable[k]];
    dBodyID child = world.body(world_bodies_[j.child_body]);
    dBodyID parent = world.body(world_bodies_[j.parent_body]);
    const Eigen::Isometry3d X_WJ = link_poses[j.child_link];
    const Eigen::Vector3d axis_W = X_WJ.rotation() * j.axis;
    const Eigen::Vector3d anchor_W = X_WJ.translation();
    dJointID id;
    // Attached child-first so that ODE's positive angle and torque turn the child about +axis
    // relative to the parent, as URDF defines q.
    if (j.type == JointType::Prismatic) {
      id = dJointCreateSlider(world.ode(), nullptr);
      dJointAttach(id, child, parent);
      dJointSetSliderAxis(id, axis_W.x(), axis_W.y(), axis_W.z());
    } else {
      id = dJointCreateHinge(world.ode(), nullptr);
      dJointAttach(id, child, parent);
      dJointSetHingeAnchor(id, anchor_W.x(), anchor_W.y(), anchor_W.z());
      dJointSetHingeAxis(id, axis_W.x(), axis_W.y(), axis_W.z());
    }
    joints_[k] = id;
    // The motor's drag on its torque-speed line (used while the line decides, see applyTorques).
    if (j.actuated && j.velocity > 0.0 && std::isfinite(j.velocity)) {
      const double drag_cfm = j.velocity / j.effort;
      if (j.type == JointType::Prismatic)
        dJointSetSliderParam(id, dParamCFM, drag_cfm);
      else
        dJointSetHingeParam(id, dParamCFM, drag_cfm);
    }
    // End stops: ODE's implicit ones where the range (relative to the creation angle, which is
    // ODE's zero) fits inside (-pi, pi); an explicit spring sized to the distal inertia elsewhere.
    const double lo = j.lower - q0[k], hi = j.upper - q0[k];
    const bool ode_stops = j.type == JointType::Prismatic || (lo > -kPi + 0.05 && hi < kPi - 0.05);
    if (ode_stops && std::isfinite(lo) && std::isfinite(hi)) {
      if (j.type == JointType::Prismatic) {
        dJointSetSliderParam(id, dParamLoStop, lo);
        dJointSetSliderParam(id, dParamHiStop, hi);
      } else {
        dJointSetHingeParam(id, dParamLoStop, lo);
        dJointSetHingeParam(id, dParamHiStop, hi);
      }
    }
    explicit_stops_.push_back(!ode_stops);
    const double inertia = std::max(distalInertia(model, movable[k]), 1e-6);
    rigid_inertia_.push_back(std::max(
        immediateInertia(model, movable[k]) + model.semantics().reflectedInertia(static_cast<int>(k)), 1e-6));
    stop_stiffness_.push_back(std::min(kStopStiffness, inertia * std::pow(0.2 / world.timestep(), 2)));
    stop_damping_.push_back(std::min(kStopDamping, 0.3 * inertia / world.timestep()));
  }
  q_ = q0;
  raw_prev_.assign(movable.size(), 0.0);
  addGrippers();
  if (self_collision) world_.enableSelfCollision(excluded);
}

void OdeRobot::placeBodies(const Eigen::Isometry3d& X_WRoot, const Eigen::VectorXd& q) {
  const auto body_poses = model_.bodyPoses(model_.linkPoses(X_WRoot, q));
  for (std::size_t b = 0; b < model_.bodies().size(); ++b) {
    Eigen::Isometry3d X_WC = body_poses[b];
    X_WC.translation() += body_poses[b].rotation() * model_.bodies()[b].inertial.com;
    setBodyPose(world_.body(world_bodies_[b]), X_WC);
  }
}

std::vector<std::pair<int, int>> OdeRobot::pairsTouchingInNamedPostures(const Eigen::Isometry3d& X_WRoot) {
  // The links that touch in the zero posture or in a named posture of the semantics are built to
  // (shoulder and hip assemblies, covers that overlap): they never make contacts, as a URDF
  // toolchain's "disable collisions" list would say. Every other non-adjacent pair collides.
  std::vector<Eigen::VectorXd> postures{Eigen::VectorXd::Zero(dof())};
  for (const Posture& p : model_.semantics().postures())
    postures.push_back(model_.semantics().apply(p.name, Eigen::VectorXd::Zero(dof())));
  std::vector<std::pair<int, int>> pairs;
  for (const Eigen::VectorXd& q : postures) {
    placeBodies(X_WRoot, q);
    const auto touching = world_.touchingBodyPairs();
    pairs.insert(pairs.end(), touching.begin(), touching.end());
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

void OdeRobot::addGrippers() {
  for (const EndEffector& hook : model_.semantics().endEffectors()) {
    if (hook.kind != EndEffectorKind::Hook) continue;
    const int body = model_.bodyOfLink(hook.link);
    const Eigen::Vector3d grip_B =
        model_.linkInBody(hook.link).translation() - model_.bodies()[body].inertial.com;
    const int g = world_.addGripper(model_.links()[hook.link].name, world_bodies_[body], grip_B);
    const int finger = hook.finger_link >= 0 ? model_.bodyOfLink(hook.finger_link) : -1;
    if (finger >= 0 && finger != body) world_.addGripperBody(g, world_bodies_[finger]);
    world::HookGeometry geometry = model_.semantics().hookGeometry(model_, hook.side);
    if (geometry.valid) {
      geometry.R_BG = model_.linkInBody(hook.link).rotation();
      if (geometry.has_finger_face && finger >= 0 && finger != body) {
        // The face from the finger link's frame into its body's (ODE's frame sits at the COM).
        const Eigen::Isometry3d X_FL = model_.linkInBody(hook.finger_link);
        geometry.finger_face_F = X_FL * geometry.finger_face_F - model_.bodies()[finger].inertial.com;
        geometry.finger_normal_F = X_FL.rotation() * geometry.finger_normal_F;
        world_.setGripperHook(g, geometry, world_bodies_[finger]);
      } else {
        geometry.has_finger_face = false;  // a finger fixed to the hand is a wall at `ahead`
        world_.setGripperHook(g, geometry);
      }
    }
    grippers_[sideIndex(hook.side)] = g;
  }
}

OdeRobot::~OdeRobot() {
  for (dJointID j : joints_) dJointDestroy(j);
  if (weld_) dJointDestroy(weld_);
}

double OdeRobot::rawPosition(int k) const {
  if (model_.joints()[model_.movableJoints()[k]].type == JointType::Prismatic)
    return dJointGetSliderPosition(joints_[k]);
  return dJointGetHingeAngle(joints_[k]);
}

void OdeRobot::sense() {
  for (int k = 0; k < dof(); ++k) {
    const double raw = rawPosition(k);
    const bool prismatic = model_.joints()[model_.movableJoints()[k]].type == JointType::Prismatic;
    const double delta = prismatic ? raw - raw_prev_[k] : wrapAngle(raw - raw_prev_[k]);
    q_[k] += delta;
    raw_prev_[k] = raw;
  }
}

Eigen::VectorXd OdeRobot::velocities() const {
  Eigen::VectorXd qd(dof());
  velocities(qd);
  return qd;
}

void OdeRobot::velocities(Eigen::VectorXd& qd) const {
  for (int k = 0; k < dof(); ++k) {
    const bool prismatic = model_.joints()[model_.movableJoints()[k]].type == JointType::Prismatic;
    qd[k] = prismatic ? dJointGetSliderPositionRate(joints_[k]) : dJointGetHingeAngleRate(joints_[k]);
  }
}

MotorTorque motorTorque(double effort, double velocity_limit, double tau, double qd) {
  MotorTorque out;
  const double wanted = std::clamp(std::isfinite(tau) ? tau : 0.0, -effort, effort);
  if (!(velocity_limit > 0.0) || !std::isfinite(velocity_limit)) {
    out.torque = wanted;
    return out;
  }
  // The line tau = effort (u - qd / v), u in [-1, 1] the drive's share of its supply voltage.
  const double back_emf = effort * qd / velocity_limit;
  const double upper = std::min(effort, effort - back_emf), lower = std::max(-effort, -effort - back_emf);
  if (wanted > upper) {
    out.saturated = 1;
    out.torque = std::max(upper, -effort);
  } else if (wanted < lower) {
    out.saturated = -1;
    out.torque = std::min(lower, effort);
  } else {
    out.torque = wanted;
  }
  return out;
}

void OdeRobot::setMotor(int k, double velocity, double max_torque) {
  if (model_.joints()[model_.movableJoints()[k]].type == JointType::Prismatic) {
    dJointSetSliderParam(joints_[k], dParamVel, velocity);
    dJointSetSliderParam(joints_[k], dParamFMax, max_torque);
  } else {
    dJointSetHingeParam(joints_[k], dParamVel, velocity);
    dJointSetHingeParam(joints_[k], dParamFMax, max_torque);
  }
}

Eigen::VectorXd OdeRobot::applyTorques(const Eigen::VectorXd& tau) {
  Eigen::VectorXd applied(dof());
  const Eigen::VectorXd qd = velocities();
  for (int k = 0; k < dof(); ++k) {
    const Joint& j = model_.joints()[model_.movableJoints()[k]];
    double motor = 0.0;  // passive joints have none
    if (j.actuated) {
      const MotorTorque m = motorTorque(j.effort, j.velocity, tau[k], qd[k]);
      applied[k] = m.torque;
      // Where the line decides now or would by the end of the step (the rate this torque reaches
      // on the joint's own inertia), the motor's drag effort/v towards the no-load speed of its
      // drive voltage is integrated implicitly by ODE's joint motor (stable for light links at any
      // step); elsewhere the torque is applied as it is.
      const double predicted = qd[k] + m.torque * world_.timestep() / rigid_inertia_[k];
      if (m.saturated != 0 || motorTorque(j.effort, j.velocity, m.torque, predicted).saturated != 0) {
        setMotor(k, qd[k] + m.torque * j.velocity / j.effort, j.effort);
      } else {
        setMotor(k, 0.0, 0.0);
        motor = m.torque;
      }
    } else {
      applied[k] = 0.0;
    }
    double passive = -j.damping * qd[k];
    if (explicit_stops_[k]) {
      if (q_[k] > j.upper) passive += -stop_stiffness_[k] * (q_[k] - j.upper) - stop_damping_[k] * qd[k];
      if (q_[k] < j.lower) passive += -stop_stiffness_[k] * (q_[k] - j.lower) - stop_damping_[k] * qd[k];
    }
    if (j.type == JointType::Prismatic)
      dJointAddSliderForce(joints_[k], motor + passive);
    else
      dJointAddHingeTorque(joints_[k], motor + passive);
  }
  return applied;
}

Eigen::Isometry3d OdeRobot::linkPose(int link) const {
  const int body = model_.bodyOfLink(link);
  dBodyID id = world_.body(world_bodies_[body]);
  const dReal* p = dBodyGetPosition(id);
  const dReal* q = dBodyGetQuaternion(id);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  X_WC.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  // ODE's body frame sits at the COM; the model's body frame at the root link.
  Eigen::Isometry3d X_WB = X_WC;
  X_WB.translation() -= X_WC.rotation() * model_.bodies()[body].inertial.com;
  return X_WB * model_.linkInBody(link);
}

std::vector<Eigen::Isometry3d> OdeRobot::linkPoses() const {
  std::vector<Eigen::Isometry3d> out;
  out.reserve(model_.links().size());
  for (std::size_t l = 0; l < model_.links().size(); ++l) out.push_back(linkPose(static_cast<int>(l)));
  return out;
}

Eigen::Vector3d OdeRobot::centreOfMass() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < world_bodies_.size(); ++b) {
    const dReal* p = dBodyGetPosition(world_.body(world_bodies_[b]));
    sum += model_.bodies()[b].inertial.mass * Eigen::Vector3d(p[0], p[1], p[2]);
  }
  return sum / model_.totalMass();
}

Eigen::Vector3d OdeRobot::centreOfMassVelocity() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < world_bodies_.size(); ++b) {
    const dReal* v = dBodyGetLinearVel(world_.body(world_bodies_[b]));
    sum += model_.bodies()[b].inertial.mass * Eigen::Vector3d(v[0], v[1], v[2]);
  }
  return sum / model_.totalMass();
}

Eigen::Vector3d OdeRobot::contactForce(const EndEffector& effector) const {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int l : effector.contact_links) f += world_.linkContactForce(l);
  return f;
}

void OdeRobot::restore(const RobotSnapshot& snapshot) {
  q_ = snapshot.q;
  for (int k = 0; k < dof(); ++k) raw_prev_[k] = rawPosition(k);
}

}  // namespace mloco::robots
