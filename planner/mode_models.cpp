#include "planner/mode_models.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "embedded_default_modes.hpp"

namespace mloco::planner {

namespace {

using world::TerrainClass;

// Documented physical ranges (docs/planner.md): values outside them are refused, so that no cost,
// footprint or grasp spacing underflows or overflows downstream.
constexpr double kMinLength = 1e-3, kMaxLength = 100.0;  // [m]
constexpr double kMinSpeed = 1e-3, kMaxSpeed = 100.0;    // [m/s]
constexpr double kMaxTime = 1e6;                         // [s]

double checkRange(const core::YamlNode& node, double v, double lo, double hi, const char* unit) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream ss;
    ss << "must lie in [" << lo << ", " << hi << "] " << unit << ", found " << v;
    node.fail(ss.str());
  }
  return v;
}

double ranged(const core::YamlNode& node, const char* key, double v, double lo, double hi, const char* unit) {
  return node.has(key) ? checkRange(node.at(key), v, lo, hi, unit) : v;
}

// A speed: 0 (cannot go there) or within [kMinSpeed, kMaxSpeed].
double speedOf(const core::YamlNode& speed, const char* key) {
  const double v = speed.nonNegative(key, 0.0);
  return v == 0.0 ? 0.0 : ranged(speed, key, v, kMinSpeed, kMaxSpeed, "m/s (or 0: cannot go there)");
}

Footprint parseFootprint(const core::YamlNode& node) {
  node.allowKeys({"shape", "length", "width", "radius", "height"});
  Footprint f;
  const std::string shape = node.at("shape").asString();
  if (shape == "box") {
    f.shape = Footprint::Shape::Box;
    f.length = checkRange(node.at("length"), node.at("length").asPositive(), kMinLength, kMaxLength, "m");
    f.width = checkRange(node.at("width"), node.at("width").asPositive(), kMinLength, kMaxLength, "m");
    if (node.has("radius")) node.at("radius").fail("a box has length and width, not a radius");
  } else if (shape == "cylinder") {
    f.shape = Footprint::Shape::Cylinder;
    f.radius = checkRange(node.at("radius"), node.at("radius").asPositive(), kMinLength, kMaxLength, "m");
    if (node.has("length") || node.has("width")) node.fail("a cylinder has a radius, not length/width");
  } else {
    node.at("shape").fail("expected 'box' or 'cylinder', found '" + shape + "'");
  }
  f.height = ranged(node, "height", node.positive("height", 1.0), kMinLength, kMaxLength, "m");
  return f;
}

ModeModel parseMode(const core::YamlNode& node) {
  node.allowKeys({"name", "kind", "footprint", "margin", "speed", "max_slope", "max_step", "branch_speed",
                  "reach", "grasp_height", "grasp_spacing", "max_branch_radius"});
  ModeModel m;
  m.name = node.at("name").asString();
  const std::string kind = node.at("kind").asString();
  if (kind == "ground")
    m.kind = ModeModel::Kind::Ground;
  else if (kind == "branch")
    m.kind = ModeModel::Kind::Branch;
  else
    node.at("kind").fail("expected 'ground' or 'branch', found '" + kind + "'");
  m.footprint = parseFootprint(node.at("footprint"));
  m.margin = ranged(node, "margin", node.nonNegative("margin", 0.05), 0.0, 10.0, "m");
  if (m.kind == ModeModel::Kind::Ground) {
    for (const char* key : {"branch_speed", "reach", "grasp_height", "grasp_spacing", "max_branch_radius"})
      if (node.has(key)) node.at(key).fail("only a branch mode has this field");
    const core::YamlNode speed = node.at("speed");
    speed.allowKeys({"ground", "rough", "water"});
    m.speed[int(TerrainClass::Ground)] = speedOf(speed, "ground");
    m.speed[int(TerrainClass::Rough)] = speedOf(speed, "rough");
    m.speed[int(TerrainClass::Water)] = speedOf(speed, "water");
    if (m.topSpeed() <= 0.0) speed.fail("a ground mode needs a speed > 0 on some terrain class");
    m.max_slope = node.nonNegative("max_slope", 0.5);  // 0: level ground only
    if (m.max_slope >= M_PI / 2) node.at("max_slope").fail("must be below pi/2 [rad]");
    m.max_step = ranged(node, "max_step", node.nonNegative("max_step", 0.1), 0.0, kMaxLength, "m");
  } else {
    for (const char* key : {"speed", "max_slope", "max_step"})
      if (node.has(key)) node.at(key).fail("a branch mode has branch_speed and reach instead");
    m.branch_speed = checkRange(node.at("branch_speed"), node.at("branch_speed").asPositive(), kMinSpeed,
                                kMaxSpeed, "m/s");
    m.reach = checkRange(node.at("reach"), node.at("reach").asPositive(), kMinLength, kMaxLength, "m");
    if (node.has("max_branch_radius"))
      m.max_branch_radius = checkRange(node.at("max_branch_radius"),
                                       node.at("max_branch_radius").asPositive(), 1e-4, 10.0, "m");
    const core::YamlNode range = node.at("grasp_height");
    const Eigen::Vector2d g = range.asVec2();
    if (!(g.x() >= 0.0 && g.x() <= g.y() && g.y() <= kMaxLength))
      range.fail("expected [min, max] with 0 <= min <= max <= 100 [m]");
    m.grasp_min = g.x();
    m.grasp_max = g.y();
    m.grasp_spacing =
        ranged(node, "grasp_spacing", node.positive("grasp_spacing", 0.25), kMinLength, kMaxLength, "m");
  }
  return m;
}

}  // namespace

Footprint Footprint::inflated(double margin) const {
  Footprint f = *this;
  if (shape == Shape::Box) {
    f.length += 2.0 * margin;
    f.width += 2.0 * margin;
  } else {
    f.radius += margin;
  }
  return f;
}

double Footprint::circumRadius() const {
  return shape == Shape::Box ? 0.5 * std::hypot(length, width) : radius;
}

double ModeModel::topSpeed() const {
  if (kind == Kind::Branch) return branch_speed;
  return *std::max_element(speed.begin(), speed.end());
}

int ModeSet::index(const std::string& name) const {
  for (int i = 0; i < int(modes.size()); ++i)
    if (modes[i].name == name) return i;
  return -1;
}

const TransitionModel* ModeSet::transition(int from, int to) const {
  for (const auto& t : transitions)
    if (t.from == from && t.to == to) return &t;
  return nullptr;
}

double ModeSet::topSpeed() const {
  double v = 0.0;
  for (const auto& m : modes) v = std::max(v, m.topSpeed());
  return v;
}

ModeSet ModeSet::fromYaml(const core::YamlNode& root) {
  root.allowKeys({"modes", "transitions"});
  ModeSet set;
  const core::YamlNode modes = root.at("modes");
  if (!modes.isSequence() || modes.size() == 0) modes.fail("expected a non-empty list of modes");
  for (const auto& item : modes.items()) {
    ModeModel m = parseMode(item);
    if (set.index(m.name) >= 0) item.at("name").fail("mode '" + m.name + "' is defined twice");
    set.modes.push_back(m);
  }
  bool any_ground = false;
  for (const auto& m : set.modes) any_ground |= m.kind == ModeModel::Kind::Ground;
  if (!any_ground) modes.fail("needs at least one ground mode");
  if (auto transitions = root.find("transitions")) {
    if (!transitions->isSequence() && !transitions->isNull()) transitions->fail("expected a list");
    if (transitions->isSequence())
      for (const auto& item : transitions->items()) {
        item.allowKeys({"from", "to", "time", "on"});
        TransitionModel t;
        const std::string from = item.at("from").asString();
        const std::string to = item.at("to").asString();
        t.from = set.index(from);
        t.to = set.index(to);
        if (t.from < 0) item.at("from").fail("no mode named '" + from + "'");
        if (t.to < 0) item.at("to").fail("no mode named '" + to + "'");
        if (t.from == t.to) item.fail("a transition needs two different modes");
        if (set.transition(t.from, t.to)) item.fail("transition " + from + " -> " + to + " is defined twice");
        t.time = checkRange(item.at("time"), item.at("time").asNonNegative(), 0.0, kMaxTime, "s");
        const core::YamlNode on = item.at("on");
        if (!on.isSequence() || on.size() == 0) on.fail("expected a non-empty list of terrain classes");
        for (const auto& c : on.items()) {
          const auto cls = world::terrainClassFromName(c.asString());
          if (!cls || *cls == TerrainClass::Obstacle || *cls == TerrainClass::OutOfBounds)
            c.fail("expected a terrain class the robot can stand on: ground, rough or water");
          t.on[int(*cls)] = true;
        }
        set.transitions.push_back(t);
      }
  }
  return set;
}

ModeSet ModeSet::parse(const std::string& yaml_text, const std::string& source) {
  return fromYaml(core::YamlNode::parse(yaml_text, source));
}

ModeSet ModeSet::loadFile(const std::string& path) {
  return fromYaml(core::YamlNode::loadFile(path));
}

ModeSet ModeSet::defaults() {
  return parse(defaultModesText(), "<default modes>");
}

ModeSet ModeSet::subset(const std::vector<std::string>& names) const {
  ModeSet out;
  std::vector<int> old_index;
  for (const auto& n : names) {
    const int i = index(n);
    if (i < 0) throw core::InputError("<modes>", n, "no mode with this name");
    old_index.push_back(i);
    out.modes.push_back(modes[i]);
  }
  for (const auto& t : transitions) {
    const auto f = std::find(old_index.begin(), old_index.end(), t.from);
    const auto to = std::find(old_index.begin(), old_index.end(), t.to);
    if (f == old_index.end() || to == old_index.end()) continue;
    TransitionModel c = t;
    c.from = int(f - old_index.begin());
    c.to = int(to - old_index.begin());
    out.transitions.push_back(c);
  }
  return out;
}

std::string defaultModesText() {
  return std::string(embedded::default_modes, embedded::default_modes_size);
}

}  // namespace mloco::planner
