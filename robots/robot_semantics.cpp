#include "robots/robot_semantics.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "embedded_gorilla2_semantics.hpp"
#include "robots/robot_model.hpp"

namespace mloco::robots {
namespace {

constexpr const char* kRoleNames[kJointRoleCount] = {
    "shoulder_yaw", "shoulder_pitch", "shoulder_roll", "elbow",       "gripper",
    "hip_roll",     "hip_pitch",      "knee",          "ankle_pitch", "ankle_roll"};

Side readSide(const core::YamlNode& n) {
  const std::string s = n.asString();
  if (s == "left") return Side::Left;
  if (s == "right") return Side::Right;
  n.fail("expected left or right, got '" + s + "'");
}

int readLink(const core::YamlNode& n, const RobotModel& model) {
  const std::string name = n.asString();
  const int link = model.linkIndex(name);
  if (link < 0) n.fail("the robot has no link '" + name + "'");
  return link;
}

/// The q index of joint `name`; failures are reported at `n`.
int jointQ(const std::string& name, const core::YamlNode& n, const RobotModel& model) {
  const int joint = model.jointIndex(name);
  if (joint < 0) n.fail("the robot has no joint '" + name + "'");
  const int q = model.joints()[joint].q_index;
  if (q < 0) n.fail("joint '" + name + "' is fixed; a role needs a movable joint");
  return q;
}

int readJoint(const core::YamlNode& n, const RobotModel& model) {
  return jointQ(n.asString(), n, model);
}

EndEffectorKind readKind(const core::YamlNode& n) {
  const std::string s = n.asString();
  if (s == "sole") return EndEffectorKind::Sole;
  if (s == "knuckle") return EndEffectorKind::Knuckle;
  if (s == "hook") return EndEffectorKind::Hook;
  n.fail("expected sole, knuckle or hook, got '" + s + "'");
}

int markerIndex(const core::YamlNode& n, const std::vector<Marker>& markers) {
  const std::string name = n.asString();
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == name) return static_cast<int>(i);
  n.fail("no tracker marker named '" + name + "'");
}

}  // namespace

const char* sideName(Side side) {
  return side == Side::Left ? "left" : "right";
}

const char* roleName(JointRole role) {
  return kRoleNames[static_cast<int>(role)];
}

const char* toString(EndEffectorKind kind) {
  switch (kind) {
    case EndEffectorKind::Sole:
      return "sole";
    case EndEffectorKind::Knuckle:
      return "knuckle";
    case EndEffectorKind::Hook:
      return "hook";
  }
  return "?";
}

RobotSemantics RobotSemantics::parse(const std::string& yaml, const std::string& source,
                                     const RobotModel& model) {
  return read(core::YamlNode::parse(yaml, source), model);
}

RobotSemantics RobotSemantics::loadFile(const std::string& path, const RobotModel& model) {
  return read(core::YamlNode::loadFile(path), model);
}

RobotSemantics RobotSemantics::read(const core::YamlNode& root, const RobotModel& model) {
  const std::string& source = root.source();
  root.allowKeys({"robot", "limbs", "end_effectors", "postures", "motors", "tracker"});
  RobotSemantics s;
  s.source_ = source;
  s.reflected_inertia_.assign(static_cast<std::size_t>(model.dof()), 0.0);
  if (auto motors = root.find("motors"))
    for (const auto& m : motors->items()) {
      m.allowKeys({"joints", "reflected_inertia"});
      const core::YamlNode& value = m.at("reflected_inertia");
      const double inertia = value.asNumber();
      if (!(inertia >= 0.0 && inertia <= 100.0)) value.fail("must be in [0, 100] kg m^2");
      for (const auto& j : m.at("joints").items()) {
        const int q = readJoint(j, model);
        if (s.reflected_inertia_[q] > 0.0) j.fail("this joint's motor is given twice");
        s.reflected_inertia_[q] = inertia;
      }
    }
  for (auto& side : s.roles_) side.fill(-1);
  if (auto limbs = root.find("limbs")) {
    for (const auto& [name, limb] : limbs->entries()) {
      limb.allowKeys({"side", "joints"});
      auto& roles = s.roles_[sideIndex(readSide(limb.at("side")))];
      for (const auto& [role, joint] : limb.at("joints").entries()) {
        int r = 0;
        while (r < kJointRoleCount && role != kRoleNames[r]) ++r;
        if (r == kJointRoleCount) joint.fail("unknown joint role '" + role + "'");
        if (roles[r] >= 0) joint.fail("role '" + role + "' is given twice for this side");
        roles[r] = readJoint(joint, model);
      }
    }
  }
  if (auto effectors = root.find("end_effectors")) {
    for (const auto& e : effectors->items()) {
      e.allowKeys({"name", "kind", "side", "link", "contact_links", "finger_link"});
      EndEffector ee;
      ee.name = e.at("name").asString();
      ee.kind = readKind(e.at("kind"));
      ee.side = readSide(e.at("side"));
      ee.link = readLink(e.at("link"), model);
      if (auto c = e.find("contact_links"))
        for (const auto& l : c->items()) ee.contact_links.push_back(readLink(l, model));
      if (auto f = e.find("finger_link")) ee.finger_link = readLink(*f, model);
      if (s.find(ee.kind, ee.side)) e.fail("a second " + std::string(toString(ee.kind)) + " on this side");
      s.end_effectors_.push_back(std::move(ee));
    }
  }
  if (auto postures = root.find("postures")) {
    for (const auto& [name, joints] : postures->entries()) {
      Posture p;
      p.name = name;
      for (const auto& [joint, value] : joints.entries())
        p.joints.emplace_back(jointQ(joint, value, model), value.asNumber());
      s.postures_.push_back(std::move(p));
    }
  }
  if (auto tracker = root.find("tracker")) {
    tracker->allowKeys({"markers", "cog"});
    if (auto markers = tracker->find("markers"))
      for (const auto& m : markers->items()) {
        m.allowKeys({"name", "link", "role", "side"});
        Marker marker{m.at("name").asString(), readLink(m.at("link"), model), m.string("role", ""), false,
                      Side::Left};
        if (auto side = m.find("side")) {
          marker.sided = true;
          marker.side = readSide(*side);
        }
        s.markers_.push_back(std::move(marker));
      }
    if (auto cog = tracker->find("cog"))
      for (const auto& g : cog->items()) {
        g.allowKeys({"fraction", "segments"});
        CogGroup group;
        group.fraction = g.at("fraction").asPositive();
        for (const auto& seg : g.at("segments").items()) {
          const auto ends = seg.items();
          if (ends.size() != 2) seg.fail("a segment is [marker, marker]");
          group.segments.push_back({markerIndex(ends[0], s.markers_), markerIndex(ends[1], s.markers_)});
        }
        s.cog_.push_back(std::move(group));
      }
  }
  return s;
}

int RobotSemantics::requireQ(Side side, JointRole role, const std::string& who) const {
  const int index = q(side, role);
  if (index < 0)
    throw core::InputError(source_.empty() ? "<no semantics>" : source_,
                           std::string("limbs.") + sideName(side) + "." + roleName(role),
                           who + " needs this joint, and the robot's semantics do not name it");
  return index;
}

double RobotSemantics::reflectedInertia(int q) const {
  return q >= 0 && q < static_cast<int>(reflected_inertia_.size()) ? reflected_inertia_[q] : 0.0;
}

const EndEffector* RobotSemantics::find(EndEffectorKind kind, Side side) const {
  for (const auto& e : end_effectors_)
    if (e.kind == kind && e.side == side) return &e;
  return nullptr;
}

int RobotSemantics::marker(const std::string& role) const {
  for (std::size_t i = 0; i < markers_.size(); ++i)
    if (markers_[i].role == role && !markers_[i].sided) return static_cast<int>(i);
  return -1;
}

int RobotSemantics::marker(const std::string& role, Side side) const {
  for (std::size_t i = 0; i < markers_.size(); ++i)
    if (markers_[i].role == role && markers_[i].sided && markers_[i].side == side) return static_cast<int>(i);
  return -1;
}

int RobotSemantics::requireMarker(const std::string& role, const std::string& who) const {
  const int i = marker(role);
  if (i < 0)
    throw core::InputError(source_.empty() ? "<no semantics>" : source_, "tracker.markers",
                           who + " needs a marker with role " + role);
  return i;
}

int RobotSemantics::requireMarker(const std::string& role, Side side, const std::string& who) const {
  const int i = marker(role, side);
  if (i < 0)
    throw core::InputError(source_.empty() ? "<no semantics>" : source_, "tracker.markers",
                           who + " needs a marker with role " + role + " on the " + sideName(side));
  return i;
}

const Posture* RobotSemantics::posture(const std::string& name) const {
  for (const auto& p : postures_)
    if (p.name == name) return &p;
  return nullptr;
}

Eigen::VectorXd RobotSemantics::apply(const std::string& name, Eigen::VectorXd base) const {
  const Posture* p = posture(name);
  if (!p)
    throw core::InputError(source_.empty() ? "<no semantics>" : source_, "postures." + name,
                           "the robot has no posture of this name");
  for (const auto& [q, value] : p->joints) base[q] = value;
  return base;
}

double RobotSemantics::armLength(const RobotModel& model, Side side) const {
  const int yaw = q(side, JointRole::ShoulderYaw);
  const EndEffector* hook = find(EndEffectorKind::Hook, side);
  if (yaw < 0 || !hook) return 0.0;
  const auto poses = model.linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.dof()));
  const int shoulder = model.joints()[model.movableJoints()[yaw]].child_link;
  return (poses[hook->link].translation() - poses[shoulder].translation()).norm();
}

void attachSemanticsFile(RobotModel& model, const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) model.setSemantics(RobotSemantics::loadFile(path, model));
}

void attachDefaultSemantics(RobotModel& model) {
  model.setSemantics(
      RobotSemantics::parse(std::string(embedded::gorilla2_semantics, embedded::gorilla2_semantics_size),
                            "<gorilla2.semantics.yaml>", model));
}

const RobotSemantics& RobotModel::semantics() const {
  static const RobotSemantics none;
  return semantics_ ? *semantics_ : none;
}

void RobotModel::setSemantics(RobotSemantics semantics) {
  semantics_ = std::make_shared<const RobotSemantics>(std::move(semantics));
}

world::HookGeometry RobotSemantics::hookGeometry(const RobotModel& model, Side side) const {
  world::HookGeometry hook;
  const EndEffector* e = find(EndEffectorKind::Hook, side);
  if (!e) return hook;
  const auto poses = model.linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.dof()));
  const Eigen::Isometry3d X_GW = poses[e->link].inverse();
  std::vector<int> links = e->contact_links;
  if (e->finger_link >= 0) links.push_back(e->finger_link);
  constexpr double inf = std::numeric_limits<double>::infinity();
  double behind = -inf, ahead = inf, floor = -inf, behind_top = inf, ahead_top = inf;
  int ahead_link = -1;
  for (int l : links)
    for (const Shape& shape : model.links()[l].collisions) {
      const Eigen::AlignedBox3d b = shapeBounds(shape, X_GW * poses[l] * shape.pose);
      if (b.min().y() > 0.0 || b.max().y() < 0.0) continue;
      const bool spans_z = b.min().z() <= 0.0 && b.max().z() >= 0.0;
      if (spans_z && b.max().x() <= 0.0 && b.max().x() > behind) {
        behind = b.max().x();
        behind_top = b.max().z();
      }
      if (spans_z && b.min().x() >= 0.0 && b.min().x() < ahead) {
        ahead = b.min().x();
        ahead_top = b.max().z();
        ahead_link = l;
      }
      if (b.min().x() <= 0.0 && b.max().x() >= 0.0 && b.max().z() <= 0.0)
        floor = std::max(floor, b.max().z());
    }
  if (!std::isfinite(behind) || !std::isfinite(ahead)) return hook;
  hook.valid = true;
  hook.behind = behind;
  hook.ahead = ahead;
  hook.floor = std::isfinite(floor) ? floor : -inf;
  hook.mouth = std::min(behind_top, ahead_top);
  if (e->finger_link >= 0 && ahead_link == e->finger_link) {
    // The finger's wall moves with it: its face (x = ahead in G at q = 0) in the finger's frame.
    const Eigen::Isometry3d X_FG = poses[e->finger_link].inverse() * poses[e->link];
    hook.has_finger_face = true;
    hook.finger_face_F = X_FG * Eigen::Vector3d(ahead, 0.0, 0.0);
    hook.finger_normal_F = X_FG.rotation() * -Eigen::Vector3d::UnitX();
  }
  if (e->finger_link >= 0) {
    for (const Joint& j : model.joints())
      if (j.child_link == e->finger_link && j.actuated) {
        const double lever = (poses[e->link].translation() - poses[j.child_link].translation()).norm();
        if (lever > 1e-6) hook.finger_pinch = j.effort / lever;
      }
  }
  return hook;
}

double RobotSemantics::graspableRadius(const RobotModel& model, Side side) const {
  const world::HookGeometry hook = hookGeometry(model, side);
  return hook.valid ? 0.5 * (hook.ahead - hook.behind) : 0.0;
}

std::string semanticsPathFor(const std::string& urdf_path) {
  std::filesystem::path p(urdf_path);
  p.replace_extension(".semantics.yaml");
  return p.string();
}

}  // namespace mloco::robots
