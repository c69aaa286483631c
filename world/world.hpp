#pragma once
// The ODE world of one episode: terrain and branches from a WorldSpec, the bodies that callers add
// (the robot), contacts, hook grasps on branches, per-link contact sensing, a divergence check every
// step, and bit-exact snapshot/restore. One World per episode; never share one between threads.
#include <ode/ode.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "world/hook_geometry.hpp"
#include "world/world_spec.hpp"

namespace mloco::world {

/// Pose and twist of one body in W.
struct BodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< [rad/s]
  /// ODE's own rotation matrix (3x4, row-major) kept beside the quaternion so that a restore puts
  /// back the exact bits: ODE would renormalise a quaternion set through its API.
  std::array<double, 12> ode_rotation{};
};

/// What a step produced. `diverged` ends the episode; `message` names the step and the body.
struct StepResult {
  bool diverged = false;
  std::string message;
};

/// A hook grasp of a gripper on a branch: a passive hinge about the branch axis.
struct GraspState {
  int gripper = -1;
  int branch = -1;
  Eigen::Vector3d anchor_W = Eigen::Vector3d::Zero();  ///< hinge anchor on the branch axis [m]
  BodyState hand_at_grasp;  ///< hand state when the grasp formed (recreates the joint bit-exactly)
  /// The branch axis' point nearest the grip point when the grasp formed, in the grip frame [m]
  /// (inside the hook's HookGeometry for a hook).
  Eigen::Vector3d branch_in_grip = Eigen::Vector3d::Zero();
  double mouth_load = 0.0;  ///< [N] the pull out through a hook's mouth, low-passed (slip test)
};

/// Everything needed to continue an episode exactly from here (controllers keep their own state).
struct Snapshot {
  double time = 0.0;
  std::uint64_t steps = 0;
  unsigned long rng_seed = 0;
  std::vector<BodyState> bodies;
  std::vector<GraspState> grasps;  ///< in creation order
  std::vector<bool> armed;
  std::vector<int> releasing;  ///< per gripper: branch it is sliding off, or -1
};

/// One contact between a robot link and the environment in the last step.
struct ContactPoint {
  int link = -1;                                       ///< the caller's link id of the robot geom
  bool branch = false;                                 ///< against a branch (else terrain)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] in W
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, from the environment into the link
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< on the robot link [N] in W
};

/// Distance from `p` [m] to the surface of branch `b` (its axis segment, radius), negative inside.
double branchSurfaceDistance(const BranchSpec& b, const Eigen::Vector3d& p);

/// Limits of the divergence check.
/// The deepest robot-robot contact of a step: its depth [m] and the two bodies (addBody indices).
struct SelfContact {
  double depth = 0.0;
  int body_a = -1, body_b = -1;
};

struct DivergenceLimits {
  double max_speed = 50.0;           ///< [m/s]
  double max_angular_speed = 300.0;  ///< [rad/s]
  double max_distance = 1000.0;      ///< from the origin [m]
};

class World {
 public:
  /// Builds terrain and branches. The solver's random generator (ODE's is process-wide) starts
  /// from `seed` and is this world's own: every step draws from the world's stream only.
  World(const WorldSpec& spec, std::uint32_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldSpec& spec() const { return spec_; }
  dWorldID ode() const { return world_; }
  double time() const { return time_; }               ///< simulated time [s]
  double timestep() const { return spec_.timestep; }  ///< [s]
  std::uint64_t steps() const { return steps_; }

  // --- bodies ---------------------------------------------------------------------------------
  /// Registers a body for divergence checks, snapshots and recordings; returns its index.
  int addBody(dBodyID body, const std::string& name);
  int bodyCount() const { return static_cast<int>(bodies_.size()); }
  dBodyID body(int index) const { return bodies_.at(index).id; }
  const std::string& bodyName(int index) const { return bodies_.at(index).name; }
  BodyState bodyState(int index) const;
  /// Adds a collision geom of robot body `body` (index from addBody) that belongs to URDF link
  /// `link` (any caller-chosen id, reported back by linkContactForce). Robot geoms collide with
  /// each other only once enableSelfCollision is called.
  void addRobotGeom(dGeomID geom, int body, int link);

  // --- self-collision ---------------------------------------------------------------------------
  /// From now on robot bodies collide with each other, except bodies a joint connects (adjacent
  /// links), the bodies of one gripper (the parts of a hand) and the `excluded` pairs (body
  /// indices, either order).
  void enableSelfCollision(const std::vector<std::pair<int, int>>& excluded);
  /// The pairs of robot bodies, no joint between them, whose geoms touch in the current poses (a
  /// query: no contact is made). Each pair once, the lower index first.
  std::vector<std::pair<int, int>> touchingBodyPairs();
  /// The deepest contact between two robot bodies in the last step (depth 0 when none).
  const SelfContact& lastSelfContact() const { return last_self_contact_; }

  // --- grippers and grasps ----------------------------------------------------------------------
  /// A gripper on body `body` whose grip point sits at `grip_point_B` in the body frame. It can
  /// hold a branch whose surface is within `capture_distance` [m] of the grip point.
  int addGripper(const std::string& name, int body, const Eigen::Vector3d& grip_point_B,
                 double capture_distance = 0.03);
  /// Gives the gripper a hook: from now on it holds a branch only when the branch's cross-section
  /// is inside `hook` (HookGeometry; G has the axes of the body frame), at the pose the hand has
  /// reached, instead of within the capture distance.
  /// `finger_body` (a body index, or -1) carries the hook's finger face (hook.has_finger_face, in
  /// that body's frame): the enclosure then follows the finger's pose; it is also added as a body
  /// of the hand (addGripperBody).
  void setGripperHook(int gripper, const HookGeometry& hook, int finger_body = -1);
  /// Another body of the same hand (a finger): it shares the hook's contact rules with the branch.
  void addGripperBody(int gripper, int body) { grippers_.at(gripper).fingers.push_back(body); }
  int gripperCount() const { return static_cast<int>(grippers_.size()); }
  const std::string& gripperName(int gripper) const { return grippers_.at(gripper).name; }
  /// Closes the gripper now: it holds the nearest branch if that is within the capture distance.
  /// Returns true when it holds a branch.
  bool closeGripper(int gripper);
  /// Closes the gripper at the first step its grip point comes within the capture distance of a
  /// branch (a grasp reflex); stays armed until it holds or is opened.
  void armGripper(int gripper);
  void openGripper(int gripper);
  bool holding(int gripper) const { return heldBranch(gripper) >= 0; }
  int heldBranch(int gripper) const;  ///< branch index, or -1
  /// Grasps lost so far because the load pulled the branch out through a hook's mouth.
  int slips() const { return slips_; }
  /// The grasp the gripper holds, or nullptr.
  const GraspState* grasp(int gripper) const;
  bool armed(int gripper) const { return grippers_.at(gripper).armed; }
  Eigen::Vector3d gripPoint(int gripper) const;  ///< in W [m]
  /// Distance from the grip point to the surface of `branch` (negative inside) [m].
  double distanceToBranch(int gripper, int branch) const;
  /// Force that the held branch exerts on the hand [N] in W, from ODE joint feedback of the last
  /// step; zero when not holding.
  Eigen::Vector3d graspForce(int gripper) const;
  int branchIndex(const std::string& name) const;  ///< -1 when absent

  // --- sensing ----------------------------------------------------------------------------------
  /// Sum of contact forces on the geoms of `link` in the last step [N] in W.
  Eigen::Vector3d linkContactForce(int link) const;
  int contactCount() const { return last_contact_count_; }  ///< contacts in the last step
  /// Every robot-environment contact of the last step, with its point, normal and force (up to the
  /// feedback capacity, 8192 contacts).
  const std::vector<ContactPoint>& contacts() const { return contact_points_; }

  // --- stepping ---------------------------------------------------------------------------------
  /// Collides, steps ODE by one timestep, reads joint feedback, checks every body. The caller
  /// applies its joint torques before each step.
  StepResult step();
  void setDivergenceLimits(const DivergenceLimits& limits) { limits_ = limits; }

  Snapshot snapshot() const;
  void restore(const Snapshot& snapshot);

 private:
  struct Body {
    dBodyID id;
    std::string name;
  };
  struct GeomTag;
  struct Gripper {
    std::string name;
    int body = -1;
    Eigen::Vector3d grip_point_B = Eigen::Vector3d::Zero();
    double capture_distance = 0.0;
    bool armed = false;
    int grasp = -1;  ///< index into grasps_, or -1
    /// Branch just released. The hand's geometry is a closed hook around it; an opened hand
    /// slides off, so contacts with that branch stay off until the grip point is clear of it.
    int releasing = -1;
    std::vector<int> fingers;  ///< other bodies of the hand
    HookGeometry hook;         ///< the enclosure test, when valid
    int finger_body = -1;      ///< the body carrying hook's finger face, or -1
    bool owns(int b) const {
      return b == body || std::find(fingers.begin(), fingers.end(), b) != fingers.end();
    }
  };
  struct Grasp {
    GraspState state;
    dJointID joint;
    dJointFeedback feedback;
  };

  void buildTerrain();
  void buildRamps();
  void buildBranches();
  dGeomID addStaticGeom(dGeomID geom, int kind, int index);
  void createGraspJoint(Grasp& grasp);
  bool tryGrasp(int gripper);
  /// A hook's grip frame in W now: its axes and the grip point.
  struct GripFrame {
    Eigen::Matrix3d R_WG;
    Eigen::Vector3d p_W;
  };
  GripFrame gripFrame(const Gripper& g) const;
  /// Whether branch `b` lies inside the hook of gripper `g` (grip frame `f`).
  bool encloses(const Gripper& g, const GripFrame& f, int b) const;
  /// Whether a cross-section of radius `r` at `c_G` (grip frame `f`) lies on the palm's side of
  /// the finger's inner face where the finger is now (true when the hook has no moving finger).
  bool clearOfFinger(const Gripper& g, const GripFrame& f, const Eigen::Vector3d& c_G, double r) const;
  bool formGrasp(int gripper, int branch);
  Eigen::Vector3d branchInGrip(const GripFrame& f, int b) const;
  void releaseSlippingGrasps();
  void releaseGrasp(int gripper);
  static void nearCallback(void* data, dGeomID o1, dGeomID o2);
  void collide(dGeomID o1, dGeomID o2);
  static void selfNearCallback(void* data, dGeomID o1, dGeomID o2);
  void collideSelf(dGeomID o1, dGeomID o2);
  /// One soft contact joint between the bodies of two geoms with friction `mu`.
  dJointID addContactJoint(dContact& contact, double mu, dGeomID o1, dGeomID o2);
  bool selfPairAllowed(int a, int b) const;
  StepResult checkBodies() const;

  WorldSpec spec_;
  dWorldID world_ = nullptr;
  dSpaceID env_space_ = nullptr;
  dSpaceID robot_space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  std::vector<std::unique_ptr<GeomTag>> tags_;
  std::vector<dGeomID> static_geoms_;
  std::vector<dHeightfieldDataID> heightfields_;
  std::vector<std::vector<double>> heightfield_samples_;
  std::vector<Body> bodies_;
  std::vector<Gripper> grippers_;
  std::vector<std::unique_ptr<Grasp>> grasps_;  ///< live grasps in creation order
  std::vector<dJointFeedback> contact_feedback_;
  std::vector<std::pair<int, int>> contact_links_;  ///< per contact: robot link, 1 or 2 (which side)
  std::vector<ContactPoint>
      contact_points_;  ///< per contact with feedback: geometry now, force after the step
  std::vector<Eigen::Vector3d> link_forces_;
  int last_contact_count_ = 0;
  bool self_collision_ = false;
  std::vector<char> self_excluded_;                       ///< bodyCount()^2, 1 = no contacts between the pair
  std::vector<std::pair<int, int>>* touching_ = nullptr;  ///< set during touchingBodyPairs
  SelfContact last_self_contact_;
  int slips_ = 0;
  DivergenceLimits limits_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  unsigned long rng_seed_ = 0;  ///< the solver generator's state between this world's steps
};

}  // namespace mloco::world
