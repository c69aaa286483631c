#pragma once
// An immutable robot model read from URDF (model apart from state, as in Pinocchio): links, joints,
// and the rigid bodies a simulator builds after merging links joined by fixed joints. Independent of
// ODE (Eigen only); robots/ode_robot.* builds the ODE bodies and joints from it.
//
// Every value is validated on load (see RobotModel::parse); invalid input throws core::InputError
// naming the file, the link or joint, and the reason. Supported: revolute, continuous, prismatic and
// fixed joints; box, cylinder and sphere geometry. Mesh geometry is rejected with "mesh geometry not
// supported; use box/cylinder/sphere" (no bounding-box fallback: a mesh's extent is unknown without
// reading the mesh file), floating and planar joints with "joint type not supported".
//
// Frames (REP-103): a link frame L coincides with the frame of the joint that has L as its child.
// A body frame B is the frame of the body's root link. Poses are named X_AB (pose of B in A).
// Units: [m], [kg], [kg m^2], [rad], [N m] or [N], [rad/s] or [m/s].
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mloco::robots {

class RobotSemantics;

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

/// "revolute", "continuous", "prismatic", "fixed".
const char* jointTypeName(JointType type);

/// A primitive collision or visual shape.
struct Shape {
  enum Kind { Box, Cylinder, Sphere };
  Kind kind = Box;
  /// Box: full edge lengths x, y, z. Cylinder: radius, length (along the local z axis), 0.
  /// Sphere: radius, 0, 0. [m]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Pose of the shape in its owner's frame: the link frame in Link, the body frame in Body.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  int link = -1;  ///< index of the link the shape was declared in
};

/// The eight corners of a shape's bounding box in the shape's frame (a sphere's: its cube) [m].
std::array<Eigen::Vector3d, 8> boundingCorners(const Shape& shape);

/// Mass properties. A link without <inertial> has mass 0 (allowed only for frame links, see parse()).
struct Inertial {
  double mass = 0.0;                                  ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass in the owner frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, owner axes [kg m^2]
};

struct Link {
  std::string name;
  int parent_joint = -1;          ///< -1 for the root link
  std::vector<int> child_joints;  ///< indices into RobotModel::joints()
  Inertial inertial;              ///< in the link frame
  std::vector<Shape> collisions;  ///< poses in the link frame
  std::vector<Shape> visuals;     ///< poses in the link frame
};

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  /// Joint frame J (= child link frame at q = 0) in the parent link frame.
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  /// Unit axis in the joint frame (also the child link frame); zero for fixed joints.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  /// Position limits [rad] or [m]; -inf/+inf for continuous and fixed joints.
  double lower = 0.0, upper = 0.0;
  double effort = 0.0;    ///< max |torque| [N m] or |force| [N]; > 0 for actuated joints, 0 for passive
  double velocity = 0.0;  ///< max |rate| [rad/s] or [m/s]; > 0 for actuated joints, >= 0 for passive
  /// False for a passive movable joint (URDF `effort="0"`): it gets no motor torque, only damping.
  bool actuated = false;
  double damping = 0.0;   ///< viscous damping [N m s/rad] or [N s/m], >= 0
  double friction = 0.0;  ///< Coulomb friction [N m] or [N], >= 0
  int q_index = -1;       ///< coordinate in q (index into movableJoints()); -1 for fixed joints
  int parent_body = -1;   ///< body holding the parent link
  int child_body = -1;    ///< body holding the child link (== parent_body for fixed joints)
};

/// A rigid body for simulation: a link plus every link joined to it by fixed joints (transitively),
/// the body frame B being the frame of its root link. For each movable joint j the child link is the
/// root of its child body, so at q = 0 the joint frame coincides with the child body frame: the
/// anchor is the child body origin and the axis is joints()[j].axis in child body axes (see
/// RobotModel::jointAnchorInParentBody for the parent side).
struct Body {
  std::string name;  ///< name of the root link
  int root_link = -1;
  std::vector<int> links;                                      ///< root link first
  std::vector<std::pair<int, Eigen::Isometry3d>> link_frames;  ///< (link, X_BL) for each link
  Inertial inertial;                                           ///< combined, in the body frame
  std::vector<Shape> collisions;  ///< poses in the body frame; Shape::link names the source link
  std::vector<Shape> visuals;     ///< poses in the body frame
  int parent_joint = -1;          ///< movable joint whose child is this body; -1 for body 0
  int parent_body = -1;           ///< -1 for body 0
};

class RobotModel {
 public:
  /// Reads and validates a URDF file. Throws core::InputError with ExitCode::MissingFile if the file
  /// cannot be read, ExitCode::BadInput for malformed or invalid content.
  static RobotModel loadFile(const std::string& path);
  /// Parses URDF text; `source` names it in error messages (a path, or e.g. "<gorilla2>").
  /// Rejects: XML nested deeper than 64 elements and more <link> or <joint> elements than
  /// core::limits().links (both found by a linear scan before the XML is parsed), XML/URDF syntax
  /// errors (urdfdom's messages), kinematic cycles, links with two parents, a joint that is its own
  /// parent, links not connected to the root (named), names that are not UTF-8, non-finite numbers
  /// anywhere, values outside the physical ranges of README.md ("Limits": origins within 1e3 m,
  /// masses 0 or in [1e-6, 1e6] kg, ...), negative masses, zero mass on a link with collision
  /// geometry or on a body that a movable joint moves, inertia that is not positive definite or breaks
  /// the triangle inequality, zero joint axes, lower >= upper, negative effort, velocity <= 0 on
  /// actuated joints (a continuous joint needs a <limit> too, for effort and velocity), negative
  /// damping/friction, shape sizes <= 0, collision meshes, floating/planar joints. A movable joint with
  /// effort="0" is passive (Joint::actuated false). Visual meshes are skipped (drawing only); mimic
  /// tags are ignored.
  /// Body 0 alone may be massless (a bare root such as <link name="world"/> with no massive link
  /// fixed to it); such a model is a valid description, but a simulator needs a mass to build it.
  static RobotModel parse(const std::string& xml, const std::string& source);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  /// Links in depth-first order from the root (links()[0] is the root); children of a link in
  /// alphabetical order of their joint names.
  const std::vector<Link>& links() const { return links_; }
  /// Joints in the same depth-first order: every joint comes after the joint of its parent link.
  const std::vector<Joint>& joints() const { return joints_; }
  /// Bodies after merging fixed joints, parent before child; bodies()[0] holds the root link.
  const std::vector<Body>& bodies() const { return bodies_; }
  /// Indices of non-fixed joints in joint order; q and qd vectors are indexed like this.
  const std::vector<int>& movableJoints() const { return movable_; }
  int dof() const { return static_cast<int>(movable_.size()); }

  /// Index by name, or -1 if there is none.
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;
  int bodyIndex(const std::string& name) const;  ///< by body name (= its root link's name)
  /// Index into q of the named movable joint; throws core::InputError(source(), "joint 'NAME'", ...,
  /// BadInput) if the model has none: a command that needs a joint names it and the file.
  int qIndex(const std::string& joint_name) const;
  int bodyOfLink(int link) const { return link_body_[link]; }
  /// Pose of a link in the frame of the body that holds it.
  const Eigen::Isometry3d& linkInBody(int link) const { return X_BL_[link]; }

  double totalMass() const { return total_mass_; }

  /// What the links and joints are for (robots/robot_semantics.hpp); empty when the robot came
  /// without a semantics file. loadFile() and defaultRobot() attach it.
  const RobotSemantics& semantics() const;
  /// Attaches semantics read for this model (once, while loading).
  void setSemantics(RobotSemantics semantics);

  /// Joint frame of movable joint `joint` in its parent body frame (constant): the hinge anchor is
  /// its translation and the axis (parent body axes) is its rotation times joints()[joint].axis.
  Eigen::Isometry3d jointFrameInParentBody(int joint) const;

  /// Forward kinematics: pose of every link in W given the root link pose and q (size dof()).
  std::vector<Eigen::Isometry3d> linkPoses(const Eigen::Isometry3d& X_WRoot, const Eigen::VectorXd& q) const;
  /// Pose of every body frame in W (taken from the link poses of body root links).
  std::vector<Eigen::Isometry3d> bodyPoses(const std::vector<Eigen::Isometry3d>& link_poses) const;
  /// World axis-aligned bounds of all collision shapes; empty box if there are none.
  Eigen::AlignedBox3d collisionBounds(const std::vector<Eigen::Isometry3d>& link_poses) const;
  /// Height of the collision bounds at q = 0 with the root at identity: lowest to highest point [m].
  double standingHeight() const;
  /// Centre of mass of the whole robot in W [m].
  Eigen::Vector3d centreOfMass(const std::vector<Eigen::Isometry3d>& link_poses) const;

 private:
  RobotModel() = default;

  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Body> bodies_;
  std::vector<int> movable_;
  std::vector<int> link_body_;
  std::vector<Eigen::Isometry3d> X_BL_;
  double total_mass_ = 0.0;
  std::shared_ptr<const RobotSemantics> semantics_;

  friend class RobotModelBuilder;
};

/// The embedded Gorilla Robot II model (robots/gorilla2/gorilla2.urdf), source "<gorilla2>", with
/// its semantics (robots/gorilla2/gorilla2.semantics.yaml).
RobotModel defaultRobot();

/// Lowest-level shape helper: axis-aligned bounds of a shape placed at X_WS.
Eigen::AlignedBox3d shapeBounds(const Shape& shape, const Eigen::Isometry3d& X_WS);

}  // namespace mloco::robots
