#include "world/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "world/ode_runtime.hpp"
#include "world/ramp_geometry.hpp"
#include "world/rough_terrain.hpp"

namespace mloco::world {
namespace {

constexpr int kMaxContactsPerPair = 8;
constexpr std::size_t kMaxFeedback = 8192;
constexpr double kSelfFriction = 0.5;
constexpr double kSlipTimeConstant = 0.02;  // [s] of the mouth-load filter
constexpr double kHookTolerance = 0.003;    // [m] contacts are soft: a branch may press this far into a wall
const double kHookMaxAxisCos = std::cos(30.0 * 3.14159265358979323846 /
                                        180.0);  // link against link (painted aluminium / plastic covers)
constexpr double kLandThickness = 0.5;           // [m] of the land boxes around water
constexpr double kReleaseClearance = 0.08;       // [m] from a released branch's surface to its grip point

Eigen::Vector3d toEigen(const dReal* v) {
  return {v[0], v[1], v[2]};
}

Eigen::Quaterniond toEigenQuat(const dReal* q) {
  return {q[0], q[1], q[2], q[3]};
}

void setQuat(dGeomID geom, const Eigen::Quaterniond& q) {
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dGeomSetQuaternion(geom, dq);
}

BodyState readBody(dBodyID body) {
  BodyState s;
  s.position = toEigen(dBodyGetPosition(body));
  s.orientation = toEigenQuat(dBodyGetQuaternion(body));
  s.linear_velocity = toEigen(dBodyGetLinearVel(body));
  s.angular_velocity = toEigen(dBodyGetAngularVel(body));
  const dReal* R = dBodyGetRotation(body);
  std::copy(R, R + 12, s.ode_rotation.begin());
  return s;
}

/// Puts a state read by readBody back bit-exactly. dBodySetQuaternion would renormalise the
/// quaternion and recompute the matrix, changing the last bits, so both are written in place
/// (the pointers ODE hands out are its own storage); dBodySetPosition tells the geoms they moved.
void writeBody(dBodyID body, const BodyState& s) {
  dBodySetPosition(body, s.position.x(), s.position.y(), s.position.z());
  auto* q = const_cast<dReal*>(dBodyGetQuaternion(body));
  q[0] = s.orientation.w();
  q[1] = s.orientation.x();
  q[2] = s.orientation.y();
  q[3] = s.orientation.z();
  auto* R = const_cast<dReal*>(dBodyGetRotation(body));
  std::copy(s.ode_rotation.begin(), s.ode_rotation.end(), R);
  dBodySetLinearVel(body, s.linear_velocity.x(), s.linear_velocity.y(), s.linear_velocity.z());
  dBodySetAngularVel(body, s.angular_velocity.x(), s.angular_velocity.y(), s.angular_velocity.z());
}

/// Closest point of the branch's axis segment to `p`.
Eigen::Vector3d closestOnAxis(const BranchSpec& b, const Eigen::Vector3d& p) {
  const double half = 0.5 * b.length;
  const double s = std::clamp((p - b.center).dot(b.direction), -half, half);
  return b.center + s * b.direction;
}

/// Splits `bounds` into rectangles that avoid every water region (a grid over all region edges).
std::vector<Rect> landRects(const Rect& bounds, const std::vector<WaterSpec>& water) {
  std::vector<double> xs{bounds.min.x(), bounds.max.x()};
  std::vector<double> ys{bounds.min.y(), bounds.max.y()};
  for (const auto& w : water) {
    xs.push_back(std::clamp(w.area.min.x(), bounds.min.x(), bounds.max.x()));
    xs.push_back(std::clamp(w.area.max.x(), bounds.min.x(), bounds.max.x()));
    ys.push_back(std::clamp(w.area.min.y(), bounds.min.y(), bounds.max.y()));
    ys.push_back(std::clamp(w.area.max.y(), bounds.min.y(), bounds.max.y()));
  }
  for (auto* v : {&xs, &ys}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  std::vector<Rect> out;
  for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
    // Merge runs of land cells along x within one row of the grid.
    std::size_t i = 0;
    while (i + 1 < xs.size()) {
      auto isLand = [&](std::size_t k) {
        const Eigen::Vector2d c{0.5 * (xs[k] + xs[k + 1]), 0.5 * (ys[j] + ys[j + 1])};
        return std::none_of(water.begin(), water.end(),
                            [&](const WaterSpec& w) { return w.area.contains(c); });
      };
      if (!isLand(i)) {
        ++i;
        continue;
      }
      std::size_t end = i + 1;
      while (end + 1 < xs.size() && isLand(end)) ++end;
      out.push_back(Rect{{xs[i], ys[j]}, {xs[end], ys[j + 1]}});
      i = end;
    }
  }
  return out;
}

}  // namespace

double branchSurfaceDistance(const BranchSpec& b, const Eigen::Vector3d& p) {
  return (p - closestOnAxis(b, p)).norm() - b.radius;
}

/// Attached to every geom (dGeomSetData): what it is, for contact filtering and sensing.
struct World::GeomTag {
  enum Kind { Terrain, Branch, Robot };
  Kind kind;
  int index;  ///< branch index, or robot body index
  int link;   ///< caller's link id for robot geoms
};

World::World(const WorldSpec& spec, std::uint32_t seed) : spec_(spec), rng_seed_(seed) {
  ensureOdeReady();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -spec_.gravity);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-7);
  dWorldSetQuickStepNumIterations(world_, spec_.quick_iterations);
  dWorldSetContactSurfaceLayer(world_, 0.0005);
  dWorldSetContactMaxCorrectingVel(world_, 1.0);
  env_space_ = dSimpleSpaceCreate(nullptr);
  robot_space_ = dSimpleSpaceCreate(nullptr);
  contacts_ = dJointGroupCreate(0);
  try {
    contact_feedback_.reserve(kMaxFeedback);
    contact_points_.reserve(kMaxFeedback);
    buildTerrain();
    buildRamps();
    buildBranches();
  } catch (...) {
    // The destructor does not run for a constructor that throws: release the ODE objects here
    // (the same steps as ~World; no grasp exists yet).
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(robot_space_);
    dSpaceDestroy(env_space_);
    for (auto h : heightfields_) dGeomHeightfieldDataDestroy(h);
    dWorldDestroy(world_);
    throw;
  }
}

World::~World() {
  for (auto& g : grasps_) dJointDestroy(g->joint);
  dJointGroupDestroy(contacts_);
  dSpaceDestroy(robot_space_);  // destroys the geoms inside (cleanup mode is on by default)
  dSpaceDestroy(env_space_);
  for (auto h : heightfields_) dGeomHeightfieldDataDestroy(h);
  dWorldDestroy(world_);
}

dGeomID World::addStaticGeom(dGeomID geom, int kind, int index) {
  tags_.push_back(std::make_unique<GeomTag>(GeomTag{static_cast<GeomTag::Kind>(kind), index, -1}));
  dGeomSetData(geom, tags_.back().get());
  static_geoms_.push_back(geom);
  return geom;
}

void World::buildTerrain() {
  const double g = spec_.ground.height;
  if (spec_.ground.enabled) {
    if (spec_.water.empty()) {
      addStaticGeom(dCreatePlane(env_space_, 0, 0, 1, g), GeomTag::Terrain, -1);
    } else {
      // Land as boxes around the water; the river bed is a plane `depth` below.
      double depth = 0.0;
      for (const auto& w : spec_.water) depth = std::max(depth, w.depth);
      addStaticGeom(dCreatePlane(env_space_, 0, 0, 1, g - depth), GeomTag::Terrain, -1);
      for (const auto& r : landRects(spec_.bounds, spec_.water)) {
        const Eigen::Vector2d size = r.max - r.min;
        const Eigen::Vector2d c = 0.5 * (r.min + r.max);
        dGeomID box = dCreateBox(env_space_, size.x(), size.y(), kLandThickness);
        dGeomSetPosition(box, c.x(), c.y(), g - 0.5 * kLandThickness);
        addStaticGeom(box, GeomTag::Terrain, -1);
      }
    }
  }
  for (const auto& p : spec_.patches) {
    const Eigen::Vector2d size = p.area.max - p.area.min;
    const Eigen::Vector2d c = 0.5 * (p.area.min + p.area.max);
    const double h = std::max(p.top - g, 0.01) + kLandThickness;
    dGeomID box = dCreateBox(env_space_, size.x(), size.y(), h);
    dGeomSetPosition(box, c.x(), c.y(), p.top - 0.5 * h);
    addStaticGeom(box, GeomTag::Terrain, -1);
  }
  for (const auto& w : spec_.walls) {
    const Eigen::Vector2d d = w.to - w.from;
    const Eigen::Vector2d c = 0.5 * (w.from + w.to);
    dGeomID box = dCreateBox(env_space_, w.boxLength(), w.thickness, w.height);
    dGeomSetPosition(box, c.x(), c.y(), g + 0.5 * w.height);
    setQuat(box, Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ())));
    addStaticGeom(box, GeomTag::Terrain, -1);
  }
  for (const auto& r : spec_.rough) {
    const HeightGrid grid = makeRoughHeights(r);
    // ODE heightfields are y-up with samples along local x (width) and local z (depth); we turn
    // local y to world z, so local z runs along world -y and rows are stored in reverse.
    std::vector<double> samples(grid.heights.size());
    for (int iy = 0; iy < grid.ny; ++iy)
      for (int ix = 0; ix < grid.nx; ++ix)
        samples[(grid.ny - 1 - iy) * grid.nx + ix] = grid.heights[iy * grid.nx + ix];
    heightfield_samples_.push_back(std::move(samples));
    const double width = grid.cell * (grid.nx - 1);
    const double depth = grid.cell * (grid.ny - 1);
    dHeightfieldDataID data = dGeomHeightfieldDataCreate();
    dGeomHeightfieldDataBuildDouble(data, heightfield_samples_.back().data(), 0, width, depth, grid.nx,
                                    grid.ny, 1.0, 0.0, 0.2, 0);
    heightfields_.push_back(data);
    dGeomID hf = dCreateHeightfield(env_space_, data, 1);
    dGeomSetPosition(hf, grid.origin.x() + 0.5 * width, grid.origin.y() + 0.5 * depth, g);
    dMatrix3 R;
    dRSetIdentity(R);
    // Columns: local x -> world x, local y -> world z, local z -> world -y.
    R[0] = 1;
    R[1] = 0;
    R[2] = 0;
    R[4] = 0;
    R[5] = 0;
    R[6] = -1;
    R[8] = 0;
    R[9] = 1;
    R[10] = 0;
    dGeomSetRotation(hf, R);
    addStaticGeom(hf, GeomTag::Terrain, -1);
  }
}

// Each ramp is its slab (ramp_geometry.hpp), terrain with the ground's contact parameters. Its lower
// edge lies in the incline's plane at the lower end's height and the slab recedes beneath it, so a foot
// meets a change of grade there, not an edge.
void World::buildRamps() {
  for (const auto& ramp : spec_.ramps) {
    const RampSlab slab = rampSlab(ramp, rampBase(spec_, ramp));
    dGeomID box = dCreateBox(env_space_, slab.size.x(), slab.size.y(), slab.size.z());
    dGeomSetPosition(box, slab.center.x(), slab.center.y(), slab.center.z());
    setQuat(box, Eigen::Quaterniond(Eigen::AngleAxisd(slab.yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(slab.pitch, Eigen::Vector3d::UnitY())));
    addStaticGeom(box, GeomTag::Terrain, -1);
  }
}

void World::buildBranches() {
  for (std::size_t i = 0; i < spec_.branches.size(); ++i) {
    const auto& b = spec_.branches[i];
    dGeomID cyl = dCreateCylinder(env_space_, b.radius, b.length);
    dGeomSetPosition(cyl, b.center.x(), b.center.y(), b.center.z());
    setQuat(cyl, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b.direction));
    addStaticGeom(cyl, GeomTag::Branch, static_cast<int>(i));
  }
}

int World::addBody(dBodyID body, const std::string& name) {
  bodies_.push_back(Body{body, name});
  return static_cast<int>(bodies_.size()) - 1;
}

BodyState World::bodyState(int index) const {
  return readBody(body(index));
}

void World::addRobotGeom(dGeomID geom, int body_index, int link) {
  tags_.push_back(std::make_unique<GeomTag>(GeomTag{GeomTag::Robot, body_index, link}));
  dGeomSetData(geom, tags_.back().get());
  dGeomSetBody(geom, body(body_index));
  dSpaceAdd(robot_space_, geom);
  if (link >= static_cast<int>(link_forces_.size())) link_forces_.resize(link + 1, Eigen::Vector3d::Zero());
}

int World::addGripper(const std::string& name, int body_index, const Eigen::Vector3d& grip_point_B,
                      double capture_distance) {
  if (body_index < 0 || body_index >= bodyCount())
    throw core::Error(core::ExitCode::Internal, "gripper '" + name + "' on an unknown body");
  Gripper gripper;
  gripper.name = name;
  gripper.body = body_index;
  gripper.grip_point_B = grip_point_B;
  gripper.capture_distance = capture_distance;
  grippers_.push_back(std::move(gripper));
  return static_cast<int>(grippers_.size()) - 1;
}

int World::branchIndex(const std::string& name) const {
  for (std::size_t i = 0; i < spec_.branches.size(); ++i)
    if (spec_.branches[i].name == name) return static_cast<int>(i);
  return -1;
}

Eigen::Vector3d World::gripPoint(int gripper) const {
  const auto& g = grippers_.at(gripper);
  dVector3 p;
  dBodyGetRelPointPos(body(g.body), g.grip_point_B.x(), g.grip_point_B.y(), g.grip_point_B.z(), p);
  return toEigen(p);
}

double World::distanceToBranch(int gripper, int branch) const {
  return branchSurfaceDistance(spec_.branches.at(branch), gripPoint(gripper));
}

int World::heldBranch(int gripper) const {
  const int grasp = grippers_.at(gripper).grasp;
  return grasp < 0 ? -1 : grasps_[grasp]->state.branch;
}

void World::releaseSlippingGrasps() {
  for (int g = 0; g < gripperCount(); ++g) {
    const Gripper& gripper = grippers_[g];
    if (gripper.grasp < 0 || !gripper.hook.valid) continue;
    // The pull out through the mouth, low-passed over the time the branch needs to move out: a
    // one-step impulse through the rigid joint does not open a real finger.
    GraspState& state = grasps_[gripper.grasp]->state;
    const Eigen::Matrix3d R_WG =
        readBody(body(gripper.body)).orientation.toRotationMatrix() * gripper.hook.R_BG;
    const double pull = (R_WG.transpose() * graspForce(g)).z();
    state.mouth_load += (pull - state.mouth_load) * std::min(1.0, spec_.timestep / kSlipTimeConstant);
    if (state.mouth_load > kBranchFriction * gripper.hook.finger_pinch) {
      releaseGrasp(g);
      ++slips_;
    }
  }
}

const GraspState* World::grasp(int gripper) const {
  const int grasp = grippers_.at(gripper).grasp;
  return grasp < 0 ? nullptr : &grasps_[grasp]->state;
}

World::GripFrame World::gripFrame(const Gripper& g) const {
  return {readBody(body(g.body)).orientation.toRotationMatrix() * g.hook.R_BG,
          gripPoint(static_cast<int>(&g - grippers_.data()))};
}

Eigen::Vector3d World::branchInGrip(const GripFrame& f, int b) const {
  return f.R_WG.transpose() * (closestOnAxis(spec_.branches.at(b), f.p_W) - f.p_W);
}

bool World::encloses(const Gripper& g, const GripFrame& f, int b) const {
  const BranchSpec& branch = spec_.branches.at(b);
  const Eigen::Vector3d d_G = f.R_WG.transpose() * branch.direction.normalized();
  if (std::abs(d_G.y()) < kHookMaxAxisCos) return false;
  // The branch must pass through the hook at the grip point: beyond its end there is nothing to
  // hold (closestOnAxis clamps to the end, whose offset across the hook can still look inside).
  const Eigen::Vector3d dir = branch.direction.normalized();
  if (std::abs((f.p_W - branch.center).dot(dir)) > 0.5 * branch.length) return false;
  const Eigen::Vector3d c_G = branchInGrip(f, b);
  const double r = branch.radius;
  return c_G.x() >= g.hook.behind + r - kHookTolerance && c_G.x() <= g.hook.ahead - r + kHookTolerance &&
         c_G.z() >= g.hook.floor + r - kHookTolerance && c_G.z() <= g.hook.mouth - r &&
         clearOfFinger(g, f, c_G, r);
}

bool World::clearOfFinger(const Gripper& g, const GripFrame& f, const Eigen::Vector3d& c_G, double r) const {
  if (!g.hook.has_finger_face || g.finger_body < 0) return true;
  // The finger's inner face where the finger is now, in G: at its open stop this is the wall at
  // `ahead`; swung in across the opening its plane cuts the hook, and the branch must lie on the
  // palm's side of it (a closed finger leaves no room; the branch gets in only past it).
  const BodyState finger = readBody(body(g.finger_body));
  const Eigen::Matrix3d R_GF = f.R_WG.transpose() * finger.orientation.toRotationMatrix();
  const Eigen::Vector3d face_G = R_GF * g.hook.finger_face_F + f.R_WG.transpose() * (finger.position - f.p_W);
  const Eigen::Vector3d normal_G = R_GF * g.hook.finger_normal_F;
  return normal_G.dot(c_G - face_G) >= r - kHookTolerance;
}

void World::setGripperHook(int gripper, const HookGeometry& hook, int finger_body) {
  Gripper& g = grippers_.at(gripper);
  g.hook = hook;
  g.finger_body = hook.has_finger_face ? finger_body : -1;
  if (g.finger_body >= 0 && !g.owns(finger_body)) g.fingers.push_back(finger_body);
}

bool World::tryGrasp(int gripper) {
  auto& g = grippers_.at(gripper);
  if (g.grasp >= 0) return true;
  if (g.hook.valid) {
    // A hook holds a branch whose cross-section has come inside it, where the hand is now.
    const GripFrame frame = gripFrame(g);  // once per step, not per branch
    for (int b = 0; b < static_cast<int>(spec_.branches.size()); ++b)
      if (encloses(g, frame, b)) return formGrasp(gripper, b);
    return false;
  }
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int b = 0; b < static_cast<int>(spec_.branches.size()); ++b) {
    const double d = distanceToBranch(gripper, b);
    if (d < best_distance) {
      best_distance = d;
      best = b;
    }
  }
  if (best < 0 || best_distance > g.capture_distance) return false;
  return formGrasp(gripper, best);
}

bool World::formGrasp(int gripper, int best) {
  auto& g = grippers_.at(gripper);
  auto grasp = std::make_unique<Grasp>();
  grasp->state.gripper = gripper;
  grasp->state.branch = best;
  grasp->state.anchor_W = closestOnAxis(spec_.branches[best], gripPoint(gripper));
  grasp->state.branch_in_grip = branchInGrip(gripFrame(g), best);
  grasp->state.hand_at_grasp = readBody(body(g.body));
  createGraspJoint(*grasp);
  g.grasp = static_cast<int>(grasps_.size());
  g.armed = false;
  grasps_.push_back(std::move(grasp));
  return true;
}

void World::createGraspJoint(Grasp& grasp) {
  const auto& g = grippers_.at(grasp.state.gripper);
  const auto& b = spec_.branches.at(grasp.state.branch);
  dBodyID hand = body(g.body);
  // The joint's body-local anchor and reference rotation come from the hand pose at this call;
  // creating it at the recorded grasp pose makes a restored grasp identical to the original.
  const BodyState now = readBody(hand);
  writeBody(hand, grasp.state.hand_at_grasp);
  grasp.joint = dJointCreateHinge(world_, nullptr);
  dJointAttach(grasp.joint, hand, nullptr);
  dJointSetHingeAnchor(grasp.joint, grasp.state.anchor_W.x(), grasp.state.anchor_W.y(),
                       grasp.state.anchor_W.z());
  dJointSetHingeAxis(grasp.joint, b.direction.x(), b.direction.y(), b.direction.z());
  dJointSetFeedback(grasp.joint, &grasp.feedback);
  grasp.feedback = dJointFeedback{};
  writeBody(hand, now);
}

void World::releaseGrasp(int gripper) {
  auto& g = grippers_.at(gripper);
  if (g.grasp < 0) return;
  dJointDestroy(grasps_[g.grasp]->joint);
  g.releasing = grasps_[g.grasp]->state.branch;
  grasps_.erase(grasps_.begin() + g.grasp);
  const int removed = g.grasp;
  g.grasp = -1;
  for (auto& other : grippers_)
    if (other.grasp > removed) --other.grasp;
}

bool World::closeGripper(int gripper) {
  return tryGrasp(gripper);
}

void World::armGripper(int gripper) {
  auto& g = grippers_.at(gripper);
  if (g.grasp < 0) g.armed = true;
}

void World::openGripper(int gripper) {
  grippers_.at(gripper).armed = false;
  releaseGrasp(gripper);
}

Eigen::Vector3d World::graspForce(int gripper) const {
  const int grasp = grippers_.at(gripper).grasp;
  if (grasp < 0) return Eigen::Vector3d::Zero();
  return toEigen(grasps_[grasp]->feedback.f1);
}

Eigen::Vector3d World::linkContactForce(int link) const {
  if (link < 0 || link >= static_cast<int>(link_forces_.size())) return Eigen::Vector3d::Zero();
  return link_forces_[link];
}

dJointID World::addContactJoint(dContact& contact, double mu, dGeomID o1, dGeomID o2) {
  contact.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  contact.surface.mu = mu;
  contact.surface.soft_erp = 0.2;
  contact.surface.soft_cfm = 1e-5;
  dJointID j = dJointCreateContact(world_, contacts_, &contact);
  dJointAttach(j, dGeomGetBody(o1), dGeomGetBody(o2));
  return j;
}

void World::enableSelfCollision(const std::vector<std::pair<int, int>>& excluded) {
  const int n = bodyCount();
  self_excluded_.assign(static_cast<std::size_t>(n) * n, 0);
  const auto exclude = [&](int a, int b) {
    MLOCO_DEMAND(a >= 0 && a < n && b >= 0 && b < n, "self-collision pair of unknown bodies");
    self_excluded_[static_cast<std::size_t>(a) * n + b] = 1;
    self_excluded_[static_cast<std::size_t>(b) * n + a] = 1;
  };
  for (const auto& [a, b] : excluded) exclude(a, b);
  for (const auto& g : grippers_)
    for (int f : g.fingers) {
      exclude(g.body, f);
      for (int f2 : g.fingers) exclude(f, f2);
    }
  self_collision_ = true;
}

bool World::selfPairAllowed(int a, int b) const {
  if (a == b) return false;
  if (dAreConnectedExcluding(body(a), body(b), dJointTypeContact)) return false;
  const std::size_t n = bodies_.size();
  return self_excluded_.size() != n * n || !self_excluded_[static_cast<std::size_t>(a) * n + b];
}

std::vector<std::pair<int, int>> World::touchingBodyPairs() {
  std::vector<std::pair<int, int>> pairs;
  touching_ = &pairs;
  dSpaceCollide(robot_space_, this, &World::selfNearCallback);
  touching_ = nullptr;
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

void World::selfNearCallback(void* data, dGeomID o1, dGeomID o2) {
  static_cast<World*>(data)->collideSelf(o1, o2);
}

void World::collideSelf(dGeomID o1, dGeomID o2) {
  const auto* t1 = static_cast<const GeomTag*>(dGeomGetData(o1));
  const auto* t2 = static_cast<const GeomTag*>(dGeomGetData(o2));
  if (!t1 || !t2 || t1->kind != GeomTag::Robot || t2->kind != GeomTag::Robot) return;
  const int a = t1->index, b = t2->index;
  if (a == b || dAreConnectedExcluding(body(a), body(b), dJointTypeContact)) return;
  if (!touching_ && !selfPairAllowed(a, b)) return;
  dContact contact[kMaxContactsPerPair];
  const int n = dCollide(o1, o2, kMaxContactsPerPair, &contact[0].geom, sizeof(dContact));
  if (n == 0) return;
  if (touching_) {
    touching_->emplace_back(std::min(a, b), std::max(a, b));
    return;
  }
  for (int i = 0; i < n; ++i) {
    if (contact[i].geom.depth > last_self_contact_.depth)
      last_self_contact_ = SelfContact{contact[i].geom.depth, std::min(a, b), std::max(a, b)};
    addContactJoint(contact[i], kSelfFriction, o1, o2);
  }
  last_contact_count_ += n;
}

void World::nearCallback(void* data, dGeomID o1, dGeomID o2) {
  auto* self = static_cast<World*>(data);
  if (dGeomIsSpace(o1) || dGeomIsSpace(o2)) {
    dSpaceCollide2(o1, o2, data, &World::nearCallback);
    return;
  }
  self->collide(o1, o2);
}

void World::collide(dGeomID o1, dGeomID o2) {
  const auto* t1 = static_cast<const GeomTag*>(dGeomGetData(o1));
  const auto* t2 = static_cast<const GeomTag*>(dGeomGetData(o2));
  if (!t1 || !t2) return;
  if (t1->kind == GeomTag::Robot && t2->kind == GeomTag::Robot) return;
  if (t1->kind != GeomTag::Robot && t2->kind != GeomTag::Robot) return;
  const GeomTag* robot = t1->kind == GeomTag::Robot ? t1 : t2;
  const GeomTag* other = robot == t1 ? t2 : t1;
  if (other->kind == GeomTag::Branch) {
    // A hand that hooks a branch is carried by the grasp joint, not by contacts with it; a hook
    // that just opened slides off the branch it enclosed.
    for (auto& g : grippers_) {
      if (!g.owns(robot->index)) continue;
      if (g.grasp >= 0 && grasps_[g.grasp]->state.branch == other->index) return;
      if (g.releasing == other->index) return;
    }
  }
  dContact contact[kMaxContactsPerPair];
  const int n = dCollide(o1, o2, kMaxContactsPerPair, &contact[0].geom, sizeof(dContact));
  const double mu = other->kind == GeomTag::Branch ? kBranchFriction : spec_.ground.friction;
  for (int i = 0; i < n; ++i) {
    dJointID j = addContactJoint(contact[i], mu, o1, o2);
    if (contact_feedback_.size() < kMaxFeedback) {
      contact_feedback_.emplace_back();
      dJointSetFeedback(j, &contact_feedback_.back());
      contact_links_.emplace_back(robot->link, robot == t1 ? 1 : 2);
      // ODE's normal points into the first geom: into the robot when it is o1.
      const Eigen::Vector3d n = toEigen(contact[i].geom.normal);
      contact_points_.push_back(ContactPoint{robot->link, other->kind == GeomTag::Branch,
                                             toEigen(contact[i].geom.pos),
                                             robot == t1 ? n : Eigen::Vector3d(-n), Eigen::Vector3d::Zero()});
    }
  }
  last_contact_count_ += n;
}

StepResult World::step() {
  for (int g = 0; g < gripperCount(); ++g)
    if (grippers_[g].armed) tryGrasp(g);
  contact_feedback_.clear();
  contact_links_.clear();
  contact_points_.clear();
  last_contact_count_ = 0;
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(env_space_), this,
                 &World::nearCallback);
  last_self_contact_ = SelfContact{};
  if (self_collision_) dSpaceCollide(robot_space_, this, &World::selfNearCallback);
  // ODE's solver draws from one process-wide generator: each world keeps its own stream, so that
  // another world stepped in between (a rehearsal from a snapshot) leaves this one's unchanged.
  dRandSetSeed(rng_seed_);
  if (spec_.solver == WorldSpec::Solver::Direct)
    dWorldStep(world_, spec_.timestep);
  else
    dWorldQuickStep(world_, spec_.timestep);
  rng_seed_ = dRandGetSeed();
  std::fill(link_forces_.begin(), link_forces_.end(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < contact_feedback_.size(); ++i) {
    const auto& [link, side] = contact_links_[i];
    const Eigen::Vector3d f = toEigen(side == 1 ? contact_feedback_[i].f1 : contact_feedback_[i].f2);
    contact_points_[i].force = f;
    if (link < 0) continue;
    link_forces_[link] += f;
  }
  dJointGroupEmpty(contacts_);
  releaseSlippingGrasps();
  for (int g = 0; g < gripperCount(); ++g) {
    auto& gripper = grippers_[g];
    if (gripper.releasing >= 0 && distanceToBranch(g, gripper.releasing) > kReleaseClearance)
      gripper.releasing = -1;
  }
  ++steps_;
  time_ = static_cast<double>(steps_) * spec_.timestep;
  return checkBodies();
}

StepResult World::checkBodies() const {
  for (const auto& b : bodies_) {
    const BodyState s = readBody(b.id);
    const char* problem = nullptr;
    if (!s.position.allFinite() || !s.orientation.coeffs().allFinite())
      problem = "a non-finite pose";
    else if (!s.linear_velocity.allFinite() || !s.angular_velocity.allFinite())
      problem = "a non-finite velocity";
    else if (s.linear_velocity.norm() > limits_.max_speed)
      problem = "an exploding linear velocity";
    else if (s.angular_velocity.norm() > limits_.max_angular_speed)
      problem = "an exploding angular velocity";
    else if (s.position.norm() > limits_.max_distance)
      problem = "flown off beyond the world";
    if (problem) {
      std::ostringstream msg;
      msg << "diverged at step " << steps_ << " (t = " << time_ << " s): body '" << b.name << "' has "
          << problem;
      return StepResult{true, msg.str()};
    }
  }
  return {};
}

Snapshot World::snapshot() const {
  Snapshot s;
  s.time = time_;
  s.steps = steps_;
  s.rng_seed = rng_seed_;
  for (const auto& b : bodies_) s.bodies.push_back(readBody(b.id));
  for (const auto& g : grasps_) s.grasps.push_back(g->state);
  for (const auto& g : grippers_) {
    s.armed.push_back(g.armed);
    s.releasing.push_back(g.releasing);
  }
  return s;
}

void World::restore(const Snapshot& s) {
  if (s.bodies.size() != bodies_.size() || s.armed.size() != grippers_.size())
    throw core::Error(core::ExitCode::Internal, "snapshot does not match this world's bodies");
  for (int g = 0; g < gripperCount(); ++g) releaseGrasp(g);
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    writeBody(bodies_[i].id, s.bodies[i]);
    dBodySetForce(bodies_[i].id, 0, 0, 0);
    dBodySetTorque(bodies_[i].id, 0, 0, 0);
  }
  for (const auto& state : s.grasps) {
    auto grasp = std::make_unique<Grasp>();
    grasp->state = state;
    createGraspJoint(*grasp);
    grippers_.at(state.gripper).grasp = static_cast<int>(grasps_.size());
    grasps_.push_back(std::move(grasp));
  }
  for (std::size_t g = 0; g < grippers_.size(); ++g) {
    grippers_[g].armed = s.armed[g];
    grippers_[g].releasing = s.releasing.at(g);
  }
  time_ = s.time;
  steps_ = s.steps;
  rng_seed_ = s.rng_seed;
}

}  // namespace mloco::world
