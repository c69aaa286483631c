#include "robots/robot_model.hpp"

#include "robots/robot_semantics.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "core/errors.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/utf8.hpp"
#include "embedded_gorilla2_urdf.hpp"

namespace mloco::robots {

std::array<Eigen::Vector3d, 8> boundingCorners(const Shape& shape) {
  Eigen::Vector3d half = 0.5 * shape.size;
  if (shape.kind == Shape::Cylinder)
    half = Eigen::Vector3d(shape.size.x(), shape.size.x(), 0.5 * shape.size.y());
  else if (shape.kind == Shape::Sphere)
    half = Eigen::Vector3d::Constant(shape.size.x());
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; ++k)
    c[k] = Eigen::Vector3d((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(),
                           (k & 4 ? 1 : -1) * half.z());
  return c;
}
namespace {

using core::InputError;

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

// Physical ranges of the values a URDF gives (README.md, "Limits"): beyond them a value is a mistake,
// and magnitudes such as 1e300 would overflow the checks below or make ODE assert.
constexpr double kMaxLength = 1e3;     // [m]: |origin xyz| components, shape sizes
constexpr double kMinSize = 1e-6;      // [m]: shape sizes
constexpr double kMinMass = 1e-6;      // [kg] of a link that has mass
constexpr double kMaxMass = 1e6;       // [kg]
constexpr double kMinInertia = 1e-12;  // [kg m^2]: largest principal moment of a link with mass
constexpr double kMaxInertia = 1e6;    // [kg m^2]
constexpr double kMinAxis = 1e-6;      // length of an axis vector before normalising
constexpr double kMaxAxis = 1e6;
constexpr double kMaxLimit = 1e4;     // [rad] or [m]: |lower|, |upper|
constexpr double kMaxEffort = 1e7;    // [N m] or [N]
constexpr double kMaxVelocity = 1e6;  // [rad/s] or [m/s]
constexpr double kMaxDamping = 1e6;   // [N m s/rad], and friction [N m]
constexpr int kMaxXmlDepth = 64;      // nesting of XML elements (a URDF needs about 6)

std::string linkField(const std::string& link, const std::string& what) {
  return "link '" + link + "' " + what;
}

std::string jointField(const std::string& joint, const std::string& what) {
  return "joint '" + joint + "' " + what;
}

// Collects what urdfdom logs while it parses. console_bridge has one global handler, so parsing is
// serialised; the previous handler is restored afterwards.
class LogCapture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

std::mutex& parseMutex() {
  static std::mutex mutex;
  return mutex;
}

// urdfdom names the element in brackets ("... for Link [arm]", "Joint [j] ..."); use it as the field.
std::string fieldFromMessages(const std::vector<std::string>& messages) {
  static const std::regex named(R"(\b(link|joint)\b[^\[]*\[([^\]]*)\])", std::regex::icase);
  for (const auto& message : messages) {
    std::smatch match;
    if (std::regex_search(message, match, named)) {
      std::string kind = match[1].str();
      std::transform(kind.begin(), kind.end(), kind.begin(), ::tolower);
      return kind + " '" + match[2].str() + "'";
    }
  }
  return "xml";
}

/// A linear scan of the XML before urdfdom sees it: refuses nesting deeper than kMaxXmlDepth (deep
/// nesting makes XML parsers recurse to a stack overflow and take quadratic time) and more <link> or
/// <joint> elements than the link budget, before any DOM is built.
void prescanXml(const std::string& xml, const std::string& source) {
  const std::size_t n = xml.size();
  int depth = 0;
  std::uint64_t links = 0, joints = 0;
  const auto skipTo = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? n : at + std::strlen(end);
  };
  std::size_t i = 0;
  while (i < n) {
    const std::size_t lt = xml.find('<', i);
    if (lt == std::string::npos) break;
    if (xml.compare(lt, 4, "<!--") == 0) {
      i = skipTo(lt + 4, "-->");
    } else if (xml.compare(lt, 9, "<![CDATA[") == 0) {
      i = skipTo(lt + 9, "]]>");
    } else if (xml.compare(lt, 2, "<?") == 0) {
      i = skipTo(lt + 2, "?>");
    } else if (xml.compare(lt, 2, "<!") == 0) {
      i = skipTo(lt + 2, ">");
    } else if (xml.compare(lt, 2, "</") == 0) {
      if (depth > 0) --depth;
      i = skipTo(lt + 2, ">");
    } else {
      std::size_t j = lt + 1;
      const std::size_t name_begin = j;
      while (j < n && !std::isspace(static_cast<unsigned char>(xml[j])) && xml[j] != '>' && xml[j] != '/')
        ++j;
      const std::string name = xml.substr(name_begin, j - name_begin);
      // To the end of the tag, skipping quoted attribute values (they may hold '>').
      char quote = 0;
      while (j < n && (quote || xml[j] != '>')) {
        if (quote) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        }
        ++j;
      }
      const bool self_closing = j < n && j > lt && xml[j - 1] == '/';
      if (name == "link" && depth == 1) ++links;
      if (name == "joint" && depth == 1) ++joints;
      if (!self_closing && ++depth > kMaxXmlDepth)
        throw InputError(source, "xml",
                         "elements nested deeper than " + std::to_string(kMaxXmlDepth) +
                             " levels (a URDF needs about 6); refused before parsing");
      i = j + 1;
    }
  }
  const std::uint64_t budget = core::limits().links;
  core::requireWithinBudget(links, budget, "links", "--limit-links", source, "robot");
  core::requireWithinBudget(joints, budget, "joints", "--limit-links", source, "robot");
}

/// urdfdom links own their children through shared_ptr: a kinematic cycle is a reference cycle that
/// would leak, and a long chain would be destroyed recursively. Cutting the child lists lets the
/// model's link map free every link, one by one.
void cutTree(urdf::ModelInterface& model) {
  for (auto& entry : model.links_)
    if (entry.second) {
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
    }
}

urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& xml, const std::string& source) {
  std::lock_guard<std::mutex> lock(parseMutex());
  LogCapture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!thrown.empty()) capture.errors.push_back(thrown);
  if (!capture.errors.empty() || !model) {
    if (model) cutTree(*model);  // urdfdom may log an error and still return a (cyclic) model
    std::string reason;
    for (const auto& message : capture.errors) reason += (reason.empty() ? "" : "; ") + message;
    if (reason.empty()) reason = "not a valid URDF document";
    throw InputError(source, fieldFromMessages(capture.errors), reason);
  }
  return model;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = rotation.normalized().toRotationMatrix();
  return X;
}

bool finitePose(const urdf::Pose& pose) {
  return std::isfinite(pose.position.x) && std::isfinite(pose.position.y) && std::isfinite(pose.position.z) &&
         std::isfinite(pose.rotation.x) && std::isfinite(pose.rotation.y) && std::isfinite(pose.rotation.z) &&
         std::isfinite(pose.rotation.w);
}

/// Finite, a unit rotation, and every xyz component within kMaxLength.
void checkPose(const urdf::Pose& pose, const std::string& source, const std::string& field) {
  if (!finitePose(pose)) throw InputError(source, field, "origin must be finite");
  const Eigen::Vector3d p(pose.position.x, pose.position.y, pose.position.z);
  if (p.cwiseAbs().maxCoeff() > kMaxLength)
    throw InputError(
        source, field,
        "origin xyz " + vec(p) + " lies beyond +-" + num(kMaxLength) + " m (the physical range)");
  const double q = std::sqrt(pose.rotation.x * pose.rotation.x + pose.rotation.y * pose.rotation.y +
                             pose.rotation.z * pose.rotation.z + pose.rotation.w * pose.rotation.w);
  if (!(std::abs(q - 1.0) < 1e-6)) throw InputError(source, field, "origin rotation is not a valid rotation");
}

// Principal moments must be positive and obey I1 <= I2 + I3 (any real mass distribution does).
void checkInertia(const Eigen::Matrix3d& inertia, const std::string& source, const std::string& field) {
  if (!inertia.allFinite()) throw InputError(source, field, "inertia has non-finite entries");
  if (inertia.cwiseAbs().maxCoeff() > kMaxInertia)
    throw InputError(source, field, "inertia entries must be within +-" + num(kMaxInertia) + " kg m^2");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
  const Eigen::Vector3d moments = solver.eigenvalues();
  const double scale = std::max(moments.cwiseAbs().maxCoeff(), 1e-300);
  if (moments.minCoeff() <= 1e-12 * scale)
    throw InputError(source, field,
                     "inertia must be positive definite (principal moments " + vec(moments) + ")");
  if (moments.maxCoeff() < kMinInertia)
    throw InputError(source, field,
                     "inertia is implausibly small (principal moments " + vec(moments) +
                         ", the largest must be >= " + num(kMinInertia) + " kg m^2)");
  // Lenient enough for third-party values rounded to a few digits (a thin plate sits on the bound).
  const double tolerance = 1e-3 * scale;
  for (int i = 0; i < 3; ++i) {
    const double others = moments.sum() - moments[i];
    if (moments[i] > others + tolerance)
      throw InputError(source, field,
                       "inertia breaks the triangle inequality (principal moments " + vec(moments) +
                           ": each must not exceed the sum of the other two)");
  }
}

Eigen::Isometry3d jointMotion(const Joint& joint, double q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case JointType::Revolute:
    case JointType::Continuous:
      X.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
      break;
    case JointType::Prismatic:
      X.translation() = q * joint.axis;
      break;
    case JointType::Fixed:
      break;
  }
  return X;
}

// Mass properties of `part` (in frame P) added to `sum` (in frame B), with X_BP the pose of P in B.
Inertial combine(const Inertial& sum, const Inertial& part, const Eigen::Isometry3d& X_BP) {
  if (part.mass <= 0.0) return sum;
  Inertial out;
  out.mass = sum.mass + part.mass;
  const Eigen::Vector3d com_part = X_BP * part.com;
  out.com = (sum.mass * sum.com + part.mass * com_part) / out.mass;
  auto shifted = [&](const Inertial& in, const Eigen::Vector3d& com_B, const Eigen::Matrix3d& I_B) {
    const Eigen::Vector3d r = com_B - out.com;
    return Eigen::Matrix3d(I_B +
                           in.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  };
  const Eigen::Matrix3d R = X_BP.linear();
  out.inertia =
      shifted(sum, sum.com, sum.inertia) + shifted(part, com_part, R * part.inertia * R.transpose());
  return out;
}

}  // namespace

const char* jointTypeName(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
  }
  return "fixed";
}

// Turns urdfdom's tree into a validated RobotModel.
class RobotModelBuilder {
 public:
  RobotModelBuilder(const urdf::ModelInterface& urdf, const std::string& source)
      : urdf_(urdf), source_(source) {}

  RobotModel build() {
    model_.name_ = urdf_.getName();
    model_.source_ = source_;
    if (!urdf_.getRoot()) throw InputError(source_, "robot", "has no root link");
    checkTopology();
    // Depth-first from the root, children in alphabetical order of their joint names, with an explicit
    // stack: a chain of any length cannot overflow the call stack.
    addLink(*urdf_.getRoot(), -1);
    std::vector<std::pair<urdf::JointSharedPtr, int>> pending;  // (joint, index of its parent link)
    pushChildren(*urdf_.getRoot(), 0, pending);
    std::unordered_set<const urdf::Link*> visited{urdf_.getRoot().get()};
    while (!pending.empty()) {
      const auto [child, parent_index] = pending.back();
      pending.pop_back();
      const auto child_link = urdf_.getLink(child->child_link_name);
      if (!child_link)
        throw InputError(source_, jointField(child->name, "child"),
                         "link '" + child->child_link_name + "' does not exist");
      if (!visited.insert(child_link.get()).second)
        throw InputError(source_, jointField(child->name, "child"),
                         "link '" + child_link->name + "' is reached a second time (through joint '" +
                             child->name + "' from link '" + model_.links_[parent_index].name +
                             "'): the joints form a kinematic cycle or give the link two parents");
      const int joint_index = addJoint(*child, parent_index);
      model_.links_[parent_index].child_joints.push_back(joint_index);
      const int index = static_cast<int>(model_.links_.size());
      model_.joints_[joint_index].child_link = index;
      addLink(*child_link, joint_index);
      pushChildren(*child_link, index, pending);
    }
    if (visited.size() != urdf_.links_.size()) {
      std::vector<std::string> cut_off;
      for (const auto& [name, link] : urdf_.links_)
        if (link && !visited.count(link.get())) cut_off.push_back(name);
      std::string list;
      for (std::size_t i = 0; i < cut_off.size() && i < 10; ++i) list += (i ? ", '" : "'") + cut_off[i] + "'";
      if (cut_off.size() > 10) list += " and " + std::to_string(cut_off.size() - 10) + " more";
      throw InputError(source_, "link " + list,
                       std::to_string(cut_off.size()) + " link(s) not connected to the root link '" +
                           urdf_.getRoot()->name +
                           "' (their joints form a kinematic cycle cut off from the root)");
    }
    buildBodies();
    return std::move(model_);
  }

 private:
  /// What urdfdom leaves unchecked: a joint that is its own parent, and names that are not UTF-8.
  void checkTopology() {
    for (const auto& [name, joint] : urdf_.joints_) {
      if (!joint) continue;
      if (!core::isValidUtf8(name))
        throw InputError(source_, "joint", "a joint name is not valid UTF-8 text");
      if (joint->parent_link_name == joint->child_link_name)
        throw InputError(
            source_, jointField(name, "parent"),
            "link '" + joint->child_link_name + "' is both the parent and the child of the joint");
    }
    for (const auto& [name, link] : urdf_.links_)
      if (!core::isValidUtf8(name)) throw InputError(source_, "link", "a link name is not valid UTF-8 text");
  }

  /// Pushes the child joints of `in` so that they pop in alphabetical order of their names.
  static void pushChildren(const urdf::Link& in, int index,
                           std::vector<std::pair<urdf::JointSharedPtr, int>>& pending) {
    std::vector<urdf::JointSharedPtr> children(in.child_joints.begin(), in.child_joints.end());
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a->name > b->name; });
    for (const auto& child : children) pending.emplace_back(child, index);
  }

  void addLink(const urdf::Link& in, int parent_joint) {
    const int index = static_cast<int>(model_.links_.size());
    Link link;
    link.name = in.name;
    link.parent_joint = parent_joint;
    link.inertial = readInertial(in);
    for (const auto& collision : in.collision_array) {
      if (!collision) continue;
      link.collisions.push_back(
          readShape(in.name, "collision", collision->geometry, collision->origin, index));
    }
    for (const auto& visual : in.visual_array) {
      if (!visual || !visual->geometry) continue;
      // Visual meshes only affect drawing, so they are skipped instead of rejected.
      if (visual->geometry->type == urdf::Geometry::MESH) continue;
      link.visuals.push_back(readShape(in.name, "visual", visual->geometry, visual->origin, index));
    }
    if (!link.collisions.empty() && link.inertial.mass <= 0.0)
      throw InputError(source_, linkField(in.name, "mass"),
                       "mass must be positive for a link with collision geometry (got " +
                           num(link.inertial.mass) + " kg" + (in.inertial ? "" : ", no <inertial>") + ")");
    model_.links_.push_back(link);
  }

  Inertial readInertial(const urdf::Link& in) {
    Inertial out;
    if (!in.inertial) return out;
    const urdf::Inertial& src = *in.inertial;
    const std::string field = linkField(in.name, "mass");
    if (!std::isfinite(src.mass))
      throw InputError(source_, field, "mass must be finite (got " + num(src.mass) + ")");
    if (src.mass < 0.0)
      throw InputError(source_, field, "mass must be positive (got " + num(src.mass) + " kg)");
    if (src.mass > 0.0 && !(src.mass >= kMinMass && src.mass <= kMaxMass))
      throw InputError(source_, field,
                       "mass must be 0 (a frame link) or in [" + num(kMinMass) + ", " + num(kMaxMass) +
                           "] kg (got " + num(src.mass) + ")");
    checkPose(src.origin, source_, linkField(in.name, "inertial origin"));
    Eigen::Matrix3d I;
    I << src.ixx, src.ixy, src.ixz, src.ixy, src.iyy, src.iyz, src.ixz, src.iyz, src.izz;
    out.mass = src.mass;
    if (out.mass > 0.0) {
      const Eigen::Isometry3d X_LI = toIsometry(src.origin);
      checkInertia(I, source_, linkField(in.name, "inertia"));
      out.com = X_LI.translation();
      out.inertia = X_LI.linear() * I * X_LI.linear().transpose();
    } else if (!I.allFinite()) {
      throw InputError(source_, linkField(in.name, "inertia"), "inertia has non-finite entries");
    }
    return out;
  }

  Shape readShape(const std::string& link, const std::string& what, const urdf::GeometrySharedPtr& geometry,
                  const urdf::Pose& origin, int link_index) {
    if (!geometry) throw InputError(source_, linkField(link, what), "has no geometry");
    checkPose(origin, source_, linkField(link, what + " origin"));
    Shape shape;
    shape.pose = toIsometry(origin);
    shape.link = link_index;
    auto positive = [&](double v, const std::string& name) {
      if (!std::isfinite(v) || v <= 0.0)
        throw InputError(source_, linkField(link, what + " " + name),
                         name + " must be positive (got " + num(v) + ")");
      if (!(v >= kMinSize && v <= kMaxLength))
        throw InputError(
            source_, linkField(link, what + " " + name),
            name + " must be in [" + num(kMinSize) + ", " + num(kMaxLength) + "] m (got " + num(v) + ")");
    };
    switch (geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*geometry);
        shape.kind = Shape::Box;
        shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        for (int i = 0; i < 3; ++i) positive(shape.size[i], "box size");
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
        shape.kind = Shape::Cylinder;
        shape.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0.0);
        positive(cylinder.radius, "cylinder radius");
        positive(cylinder.length, "cylinder length");
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
        shape.kind = Shape::Sphere;
        shape.size = Eigen::Vector3d(sphere.radius, 0.0, 0.0);
        positive(sphere.radius, "sphere radius");
        break;
      }
      case urdf::Geometry::MESH:
        throw InputError(source_, linkField(link, what),
                         "mesh geometry not supported; use box/cylinder/sphere");
    }
    return shape;
  }

  int addJoint(const urdf::Joint& in, int parent_link) {
    Joint joint;
    joint.name = in.name;
    joint.parent_link = parent_link;
    switch (in.type) {
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::Prismatic;
        break;
      case urdf::Joint::FIXED:
        joint.type = JointType::Fixed;
        break;
      default:
        throw InputError(source_, jointField(in.name, "type"),
                         std::string("joint type '") +
                             (in.type == urdf::Joint::FLOATING ? "floating"
                              : in.type == urdf::Joint::PLANAR ? "planar"
                                                               : "unknown") +
                             "' not supported; use revolute, continuous, prismatic or fixed");
    }
    checkPose(in.parent_to_joint_origin_transform, source_, jointField(in.name, "origin"));
    joint.X_PJ = toIsometry(in.parent_to_joint_origin_transform);
    const double inf = std::numeric_limits<double>::infinity();
    joint.lower = -inf;
    joint.upper = inf;
    if (joint.type != JointType::Fixed) {
      const Eigen::Vector3d axis(in.axis.x, in.axis.y, in.axis.z);
      // The length is computed from the scaled vector, so components near 1e308 cannot overflow it.
      const double largest = axis.cwiseAbs().maxCoeff();
      if (!axis.allFinite() || !(largest > 0.0))
        throw InputError(source_, jointField(in.name, "axis"),
                         "axis must be a nonzero vector (got " + vec(axis) + ")");
      const double length = largest * (axis / largest).norm();
      if (!(length >= kMinAxis && length <= kMaxAxis))
        throw InputError(
            source_, jointField(in.name, "axis"),
            "axis length must be in [" + num(kMinAxis) + ", " + num(kMaxAxis) + "] (got " + vec(axis) + ")");
      joint.axis = (axis / largest).normalized();
      if (!in.limits)
        throw InputError(source_, jointField(in.name, "limit"),
                         "a movable joint needs <limit effort=... velocity=...> (the PD layer clamps at the "
                         "effort limit)");
      const urdf::JointLimits& limits = *in.limits;
      if (joint.type != JointType::Continuous) {
        if (!std::isfinite(limits.lower) || !std::isfinite(limits.upper))
          throw InputError(source_, jointField(in.name, "limit"), "lower and upper must be finite");
        if (std::abs(limits.lower) > kMaxLimit || std::abs(limits.upper) > kMaxLimit)
          throw InputError(source_, jointField(in.name, "limit"),
                           "lower and upper must be within +-" + num(kMaxLimit) + " (got lower " +
                               num(limits.lower) + ", upper " + num(limits.upper) + ")");
        if (!(limits.lower < limits.upper))
          throw InputError(source_, jointField(in.name, "limit"),
                           "lower must be less than upper (got lower " + num(limits.lower) + ", upper " +
                               num(limits.upper) + ")");
        joint.lower = limits.lower;
        joint.upper = limits.upper;
      }
      // effort="0" is how URDFs declare a passive (unactuated) joint: no motor torque ever.
      if (!std::isfinite(limits.effort) || limits.effort < 0.0 || limits.effort > kMaxEffort)
        throw InputError(source_, jointField(in.name, "limit effort"),
                         "effort must be 0 (a passive joint) or positive up to " + num(kMaxEffort) +
                             " (got " + num(limits.effort) + ")");
      joint.actuated = limits.effort > 0.0;
      const bool velocity_ok = joint.actuated ? limits.velocity > 0.0 : limits.velocity >= 0.0;
      if (!std::isfinite(limits.velocity) || !velocity_ok || limits.velocity > kMaxVelocity)
        throw InputError(source_, jointField(in.name, "limit velocity"),
                         std::string(joint.actuated ? "velocity must be positive" : "velocity must be >= 0") +
                             " and at most " + num(kMaxVelocity) + " (got " + num(limits.velocity) + ")");
      joint.effort = limits.effort;
      joint.velocity = limits.velocity;
      if (in.dynamics) {
        if (!std::isfinite(in.dynamics->damping) || in.dynamics->damping < 0.0 ||
            in.dynamics->damping > kMaxDamping)
          throw InputError(source_, jointField(in.name, "dynamics damping"),
                           "damping must be finite and >= 0 (got " + num(in.dynamics->damping) + ")");
        if (!std::isfinite(in.dynamics->friction) || in.dynamics->friction < 0.0 ||
            in.dynamics->friction > kMaxDamping)
          throw InputError(source_, jointField(in.name, "dynamics friction"),
                           "friction must be finite and >= 0 (got " + num(in.dynamics->friction) + ")");
        joint.damping = in.dynamics->damping;
        joint.friction = in.dynamics->friction;
      }
      joint.q_index = static_cast<int>(model_.movable_.size());
      model_.movable_.push_back(static_cast<int>(model_.joints_.size()));
    }
    model_.joints_.push_back(joint);
    return static_cast<int>(model_.joints_.size()) - 1;
  }

  void buildBodies() {
    const int n = static_cast<int>(model_.links_.size());
    model_.link_body_.assign(n, -1);
    model_.X_BL_.assign(n, Eigen::Isometry3d::Identity());
    auto startBody = [&](int link, int parent_joint, int parent_body) {
      Body body;
      body.name = model_.links_[link].name;
      body.root_link = link;
      body.parent_joint = parent_joint;
      body.parent_body = parent_body;
      model_.bodies_.push_back(body);
      model_.link_body_[link] = static_cast<int>(model_.bodies_.size()) - 1;
    };
    startBody(0, -1, -1);
    // Links are in depth-first order, so a parent link always has its body before its children.
    for (int link = 1; link < n; ++link) {
      Joint& joint = model_.joints_[model_.links_[link].parent_joint];
      joint.parent_body = model_.link_body_[joint.parent_link];
      if (joint.type == JointType::Fixed) {
        model_.link_body_[link] = joint.parent_body;
        model_.X_BL_[link] = model_.X_BL_[joint.parent_link] * joint.X_PJ;
      } else {
        startBody(link, model_.links_[link].parent_joint, joint.parent_body);
      }
      joint.child_body = model_.link_body_[link];
    }
    for (int link = 0; link < n; ++link) {
      Body& body = model_.bodies_[model_.link_body_[link]];
      const Eigen::Isometry3d& X_BL = model_.X_BL_[link];
      const Link& source = model_.links_[link];
      body.links.push_back(link);
      body.link_frames.emplace_back(link, X_BL);
      body.inertial = combine(body.inertial, source.inertial, X_BL);
      for (Shape shape : source.collisions) {
        shape.pose = X_BL * shape.pose;
        body.collisions.push_back(shape);
      }
      for (Shape shape : source.visuals) {
        shape.pose = X_BL * shape.pose;
        body.visuals.push_back(shape);
      }
      model_.total_mass_ += source.inertial.mass;
    }
    for (std::size_t b = 1; b < model_.bodies_.size(); ++b) {
      const Body& body = model_.bodies_[b];
      if (body.inertial.mass <= 0.0)
        throw InputError(source_, linkField(body.name, "mass"),
                         "joint '" + model_.joints_[body.parent_joint].name +
                             "' moves links without mass: a moving body needs positive mass");
    }
    if (model_.bodies_[0].inertial.mass <= 0.0 && !model_.bodies_[0].collisions.empty())
      throw InputError(source_, linkField(model_.bodies_[0].name, "mass"),
                       "root body has collision geometry but no mass");
  }

  const urdf::ModelInterface& urdf_;
  std::string source_;
  RobotModel model_;
};

RobotModel RobotModel::parse(const std::string& xml, const std::string& source) {
  prescanXml(xml, source);
  const urdf::ModelInterfaceSharedPtr urdf = parseWithUrdfdom(xml, source);
  struct CutTree {  // on every way out, see cutTree
    urdf::ModelInterface& model;
    ~CutTree() { cutTree(model); }
  } cut{*urdf};
  return RobotModelBuilder(*urdf, source).build();
}

RobotModel RobotModel::loadFile(const std::string& path) {
  RobotModel model =
      parse(core::readInputFile(path, core::limits().text_bytes, "URDF", "--limit-text-mb"), path);
  attachSemanticsFile(model, semanticsPathFor(path));
  return model;
}

int RobotModel::linkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::bodyIndex(const std::string& name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::qIndex(const std::string& joint_name) const {
  const int joint = jointIndex(joint_name);
  if (joint < 0 || joints_[joint].q_index < 0)
    throw InputError(source_, "joint '" + joint_name + "'",
                     "robot '" + name_ + "' has no movable joint of that name, which this command needs" +
                         std::string(joint < 0 ? "" : " (it is fixed)"));
  return joints_[joint].q_index;
}

Eigen::Isometry3d RobotModel::jointFrameInParentBody(int joint) const {
  const Joint& j = joints_.at(joint);
  return X_BL_[j.parent_link] * j.X_PJ;
}

std::vector<Eigen::Isometry3d> RobotModel::linkPoses(const Eigen::Isometry3d& X_WRoot,
                                                     const Eigen::VectorXd& q) const {
  if (q.size() != dof())
    throw std::invalid_argument("linkPoses: q has " + std::to_string(q.size()) + " entries, robot has " +
                                std::to_string(dof()) + " movable joints");
  std::vector<Eigen::Isometry3d> X_WL(links_.size(), X_WRoot);
  for (const Joint& joint : joints_) {
    const double qj = joint.q_index >= 0 ? q[joint.q_index] : 0.0;
    X_WL[joint.child_link] = X_WL[joint.parent_link] * joint.X_PJ * jointMotion(joint, qj);
  }
  return X_WL;
}

std::vector<Eigen::Isometry3d> RobotModel::bodyPoses(const std::vector<Eigen::Isometry3d>& link_poses) const {
  std::vector<Eigen::Isometry3d> X_WB;
  X_WB.reserve(bodies_.size());
  for (const Body& body : bodies_) X_WB.push_back(link_poses.at(body.root_link));
  return X_WB;
}

Eigen::AlignedBox3d shapeBounds(const Shape& shape, const Eigen::Isometry3d& X_WS) {
  const Eigen::Matrix3d R = X_WS.linear();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (shape.kind) {
    case Shape::Box:
      half = R.cwiseAbs() * (0.5 * shape.size);
      break;
    case Shape::Cylinder: {
      const Eigen::Vector3d a = R.col(2);
      for (int i = 0; i < 3; ++i)
        half[i] = shape.size[0] * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i])) +
                  0.5 * shape.size[1] * std::abs(a[i]);
      break;
    }
    case Shape::Sphere:
      half = Eigen::Vector3d::Constant(shape.size[0]);
      break;
  }
  return Eigen::AlignedBox3d(X_WS.translation() - half, X_WS.translation() + half);
}

Eigen::AlignedBox3d RobotModel::collisionBounds(const std::vector<Eigen::Isometry3d>& link_poses) const {
  Eigen::AlignedBox3d bounds;  // default-constructed: empty
  for (std::size_t l = 0; l < links_.size(); ++l)
    for (const Shape& shape : links_[l].collisions)
      bounds.extend(shapeBounds(shape, link_poses.at(l) * shape.pose));
  return bounds;
}

double RobotModel::standingHeight() const {
  const Eigen::AlignedBox3d bounds =
      collisionBounds(linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(dof())));
  return bounds.isEmpty() ? 0.0 : bounds.sizes().z();
}

Eigen::Vector3d RobotModel::centreOfMass(const std::vector<Eigen::Isometry3d>& link_poses) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t l = 0; l < links_.size(); ++l)
    sum += links_[l].inertial.mass * (link_poses.at(l) * links_[l].inertial.com);
  return total_mass_ > 0.0 ? Eigen::Vector3d(sum / total_mass_)
                           : Eigen::Vector3d(link_poses.at(0).translation());
}

RobotModel defaultRobot() {
  RobotModel model =
      RobotModel::parse(std::string(embedded::gorilla2_urdf, embedded::gorilla2_urdf_size), "<gorilla2>");
  attachDefaultSemantics(model);
  return model;
}

}  // namespace mloco::robots
