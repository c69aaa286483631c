#pragma once
// What the links and joints of a robot model are for (after SRDF): sides, limbs with their joints
// by role, end effectors (soles, knuckles, hooks) with the links whose contacts they sense, named
// postures, and the tracker's markers with the segments its COG estimate weighs. Read from a small
// YAML file next to the URDF (robots/gorilla2/gorilla2.semantics.yaml; format in
// robots/gorilla2/README.md) and checked against the model: every name must exist in it.
#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "world/hook_geometry.hpp"
#include "world/world_spec.hpp"

namespace mloco::robots {

class RobotModel;
}  // namespace mloco::robots
namespace mloco::core {
class YamlNode;
}
namespace mloco::robots {

/// Left or right (world::Hand names the arms; legs use the same two sides).
using Side = world::Hand;
/// 0 for left, 1 for right: the index of a side in per-side arrays.
inline int sideIndex(Side side) {
  return side == Side::Left ? 0 : 1;
}
inline Side otherSide(Side side) {
  return side == Side::Left ? Side::Right : Side::Left;
}
/// "left" or "right".
const char* sideName(Side side);

/// The joints a locomotion mode addresses by role.
enum class JointRole {
  ShoulderYaw,
  ShoulderPitch,
  ShoulderRoll,
  Elbow,
  Gripper,
  HipRoll,
  HipPitch,
  Knee,
  AnklePitch,
  AnkleRoll,
};
constexpr int kJointRoleCount = 10;
/// The role's key in the semantics file ("shoulder_yaw", ...).
const char* roleName(JointRole role);

enum class EndEffectorKind { Sole, Knuckle, Hook };
const char* toString(EndEffectorKind kind);

struct EndEffector {
  std::string name;
  EndEffectorKind kind = EndEffectorKind::Sole;
  Side side = Side::Left;
  int link = -1;                   ///< frame of the end effector (the grip point of a hook)
  std::vector<int> contact_links;  ///< links whose environment contacts it senses, in order
  int finger_link = -1;            ///< hooks: the closing finger's link, -1 if none
};

struct Marker {
  std::string name;
  int link = -1;     ///< the marker sits at this link's origin
  std::string role;  ///< what it marks: hand, elbow, shoulder, neck, pelvis, ankle ("" = none)
  bool sided = false;
  Side side = Side::Left;  ///< when sided
};

/// A body segment of the COG estimate: midpoint of two markers, weighed by `fraction` of the mass.
struct CogSegment {
  int from = -1, to = -1;  ///< marker indices
};
/// Segments of one kind (both sides of a limb, or the trunk) share a mass fraction.
struct CogGroup {
  double fraction = 0.0;
  std::vector<CogSegment> segments;
};

/// A named configuration: the joints it sets, as (q index, value [rad] or [m]).
struct Posture {
  std::string name;
  std::vector<std::pair<int, double>> joints;
};

class RobotSemantics {
 public:
  /// No semantics: no limbs, end effectors, postures or markers. Hold modes still work.
  RobotSemantics() {
    for (auto& side : roles_) side.fill(-1);
  }
  /// Parses and checks `yaml` against `model`; `source` names it in errors (InputError naming the
  /// file and field on any unknown name, role, kind or side).
  static RobotSemantics parse(const std::string& yaml, const std::string& source, const RobotModel& model);
  static RobotSemantics loadFile(const std::string& path, const RobotModel& model);

  const std::string& source() const { return source_; }
  bool empty() const { return end_effectors_.empty() && markers_.empty(); }

  /// Index into q of the joint with `role` on `side`, -1 when the robot has none.
  int q(Side side, JointRole role) const { return roles_[sideIndex(side)][static_cast<int>(role)]; }
  /// The same, or InputError(source, "limbs...", "a <mode> needs ...") when it is missing.
  int requireQ(Side side, JointRole role, const std::string& who) const;

  const std::vector<EndEffector>& endEffectors() const { return end_effectors_; }
  /// The end effector of this kind on this side, or nullptr.
  const EndEffector* find(EndEffectorKind kind, Side side) const;

  const std::vector<Posture>& postures() const { return postures_; }
  /// The named posture, or nullptr.
  const Posture* posture(const std::string& name) const;
  /// `base` with the named posture's joints set; InputError when it does not exist.
  Eigen::VectorXd apply(const std::string& name, Eigen::VectorXd base) const;

  const std::vector<Marker>& markers() const { return markers_; }
  /// Index of the marker with this role (on `side` for a sided role), -1 when there is none.
  int marker(const std::string& role) const;
  int marker(const std::string& role, Side side) const;
  /// The same, or InputError naming tracker.markers and `who` when it is missing.
  int requireMarker(const std::string& role, const std::string& who) const;
  int requireMarker(const std::string& role, Side side, const std::string& who) const;
  const std::vector<CogGroup>& cogGroups() const { return cog_; }

  /// The inertia of joint q's motor as the joint sees it (gear ratio squared times the rotor's)
  /// [kg m^2]; 0 when the semantics give none.
  double reflectedInertia(int q) const;

  /// Shoulder (the arm's first joint) to the hook's grip point at q = 0 [m]; 0 without that arm.
  double armLength(const RobotModel& model, Side side) const;
  /// The largest branch radius the hook of `side` can enclose [m]: half the opening, along the grip
  /// frame's x axis at q = 0, between the hand's collision shapes behind the grip point (the palm)
  /// and in front of it (the open finger), among the shapes that span the grip point in y and z.
  /// 0 when the side has no hook or the hook has no shape on one side of the grip point.
  double graspableRadius(const RobotModel& model, Side side) const;
  /// The hook of `side` as the world's grasp test sees it (world::HookGeometry, in the grip frame
  /// at q = 0): the palm's face behind the grip point and the open finger's in front of it along x
  /// (among the hand's shapes that span the grip point in y and z), the floor below it along z
  /// (the highest top of the shapes that span it in x), and the mouth (the lower top of the two
  /// walls). Not valid when the side has no hook or a wall is missing.
  world::HookGeometry hookGeometry(const RobotModel& model, Side side) const;

 private:
  static RobotSemantics read(const core::YamlNode& root, const RobotModel& model);

  std::string source_;
  std::array<std::array<int, kJointRoleCount>, 2> roles_{};
  std::vector<EndEffector> end_effectors_;
  std::vector<Posture> postures_;
  std::vector<Marker> markers_;
  std::vector<CogGroup> cog_;
  std::vector<double> reflected_inertia_;  ///< per q index
};

/// Attaches the semantics file at `path` to `model` when the file exists (nothing otherwise).
void attachSemanticsFile(RobotModel& model, const std::string& path);
/// Attaches the embedded gorilla2 semantics.
void attachDefaultSemantics(RobotModel& model);

/// The semantics file that belongs to a URDF: `robot.urdf` -> `robot.semantics.yaml` beside it.
std::string semanticsPathFor(const std::string& urdf_path);

}  // namespace mloco::robots
