#include "world/world_file.hpp"

#include "core/errors.hpp"
#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/utf8.hpp"
#include "core/yaml_node.hpp"
#include "world/ramp_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <sstream>
#include "embedded_default_world.hpp"

namespace mloco::world {
namespace {

using core::YamlNode;

// Physical ranges (docs/world-format.md, "Ranges"): values beyond them are mistakes, and would make
// ODE assert or the planner allocate without bound.
constexpr double kMinTimestep = 1e-5;     // [s]; finer steps only make an episode endless
constexpr double kMaxTimestep = 0.01;     // [s]; coarser steps make the 1 kHz PD layer unstable
constexpr double kMaxCoordinate = 1e4;    // [m]: |x|, |y|, |z| of every point, bound and height
constexpr double kMaxLength = 1e3;        // [m]: branch lengths, wall thickness and height, depths
constexpr double kMinRadius = 1e-4;       // [m]: branch radius
constexpr double kMaxRadius = 10.0;       // [m]
constexpr double kMaxGravity = 1000.0;    // [m/s^2], about 100 g
constexpr double kMaxFriction = 100.0;    // [-]
constexpr double kMaxAngle = 1000.0;      // [rad]: yaw
constexpr double kMinCell = 1e-3;         // [m]: rough-ground cell
constexpr double kMaxRoughSamples = 4e6;  // heightfield samples of one rough area (2000 x 2000)
constexpr double kMinDirection = 1e-6;    // length of a direction vector before normalising
constexpr double kMaxDirection = 1e6;
constexpr double kMinRampRun = 0.01;           // [m]: horizontal length of a ramp
constexpr double kMaxRampGrade = 0.25 * M_PI;  // [rad]: 45 degrees
constexpr std::size_t kMaxRamps = 500;         // ramps of one world

std::string format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string formatVec(const Eigen::Vector2d& v) {
  return "[" + format(v.x()) + ", " + format(v.y()) + "]";
}

/// The elements of an optional list; an absent or empty (`key:`) list has none.
std::vector<YamlNode> listOf(const YamlNode& root, const std::string& key) {
  const auto list = root.find(key);
  if (!list || list->isNull()) return {};
  return list->items();
}

/// Remembers which field defined each name, so that a duplicate names both places.
class NameRegistry {
 public:
  void add(const std::string& name, const YamlNode& where) {
    const auto [it, inserted] = paths_.emplace(name, where.path());
    if (!inserted) where.fail("duplicate name '" + name + "' (already used by " + it->second + ")");
  }

 private:
  std::map<std::string, std::string> paths_;
};

/// `value` lies in [lo, hi], else `node` fails naming the range and `unit`.
double inRange(const YamlNode& node, double value, double lo, double hi, const std::string& unit) {
  if (!(value >= lo && value <= hi))
    node.fail("must be in [" + format(lo) + ", " + format(hi) + "] " + unit + ", got " + format(value));
  return value;
}

double number(const YamlNode& node, double lo, double hi, const std::string& unit) {
  return inRange(node, node.asNumber(), lo, hi, unit);
}

/// An optional number of a map in [lo, hi]; `positive` also refuses 0 with the reader's "must be > 0".
double optional(const YamlNode& item, const std::string& key, double fallback, double lo, double hi,
                const std::string& unit, bool positive = false) {
  const auto value = item.find(key);
  if (!value) return fallback;
  return inRange(*value, positive ? value->asPositive() : value->asNumber(), lo, hi, unit);
}

Eigen::Vector2d point2(const YamlNode& node) {
  const Eigen::Vector2d v = node.asVec2();
  if (v.cwiseAbs().maxCoeff() > kMaxCoordinate)
    node.fail("coordinates must be within +-" + format(kMaxCoordinate) + " m, got " + formatVec(v));
  return v;
}

Eigen::Vector3d point3(const YamlNode& node) {
  const Eigen::Vector3d v = node.asVec3();
  if (v.cwiseAbs().maxCoeff() > kMaxCoordinate)
    node.fail("coordinates must be within +-" + format(kMaxCoordinate) + " m, got [" + format(v.x()) + ", " +
              format(v.y()) + ", " + format(v.z()) + "]");
  return v;
}

/// {min: [x, y], max: [x, y]} with min < max on both axes.
Rect readRect(const YamlNode& node) {
  node.allowKeys({"min", "max"});
  Rect rect{point2(node.at("min")), point2(node.at("max"))};
  if (!(rect.min.x() < rect.max.x() && rect.min.y() < rect.max.y()))
    node.fail("min " + formatVec(rect.min) + " must be below max " + formatVec(rect.max) +
              " in both x and y");
  return rect;
}

bool rectInside(const Rect& inner, const Rect& outer) {
  return outer.contains(inner.min) && outer.contains(inner.max);
}

void requireInside(const Rect& bounds, const Rect& area, const YamlNode& where) {
  if (!rectInside(area, bounds))
    where.fail("area " + formatVec(area.min) + ".." + formatVec(area.max) + " is outside the world bounds " +
               formatVec(bounds.min) + ".." + formatVec(bounds.max));
}

void requireInside(const Rect& bounds, const Eigen::Vector2d& point, const YamlNode& where,
                   const std::string& what) {
  if (!bounds.contains(point))
    where.fail(what + " " + formatVec(point) + " is outside the world bounds " + formatVec(bounds.min) +
               ".." + formatVec(bounds.max));
}

/// A non-zero vector, normalised. Its length (computed without overflow) must lie in
/// [kMinDirection, kMaxDirection]: 1e308 or 1e-300 components are mistakes, not directions.
Eigen::Vector3d readDirection(const YamlNode& node) {
  const Eigen::Vector3d v = node.asVec3();
  const double largest = v.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) node.fail("direction must not be the zero vector");
  const double norm = largest * (v / largest).norm();
  if (!(norm >= kMinDirection && norm <= kMaxDirection))
    node.fail("direction length must be in [" + format(kMinDirection) + ", " + format(kMaxDirection) +
              "], got " + format(norm));
  return (v / largest).normalized();
}

std::string defaultName(const char* prefix, std::size_t index) {
  return prefix + std::to_string(index + 1);
}

std::string readName(const YamlNode& item, const char* prefix, std::size_t index) {
  const auto name = item.find("name");
  if (!name) return defaultName(prefix, index);
  const std::string text = name->asString();
  if (text.empty()) name->fail("name must not be empty");
  if (!core::isValidUtf8(text)) name->fail("name is not valid UTF-8 text");
  return text;
}

/// Both ends of a branch lie inside the bounds (in the ground plane).
void requireBranchInside(const Rect& bounds, const BranchSpec& branch, const YamlNode& where) {
  if (std::abs(branch.center.z()) > kMaxCoordinate)
    where.fail("branch '" + branch.name + "' height " + format(branch.center.z()) + " m is beyond +-" +
               format(kMaxCoordinate) + " m");
  const Eigen::Vector3d half = 0.5 * branch.length * branch.direction;
  for (const Eigen::Vector3d& end :
       {Eigen::Vector3d(branch.center - half), Eigen::Vector3d(branch.center + half)})
    requireInside(bounds, Eigen::Vector2d(end.x(), end.y()), where, "branch '" + branch.name + "' end");
}

void readGround(const YamlNode& node, GroundSpec& ground) {
  node.allowKeys({"enabled", "height", "friction"});
  ground.enabled = node.flag("enabled", ground.enabled);
  ground.height = optional(node, "height", ground.height, -kMaxCoordinate, kMaxCoordinate, "m");
  if (const auto friction = node.find("friction"))
    ground.friction = inRange(*friction, friction->asNonNegative(), 0.0, kMaxFriction, "");
}

void readPatches(const YamlNode& root, WorldSpec& world, NameRegistry& names) {
  const auto items = listOf(root, "patches");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YamlNode& item = items[i];
    item.allowKeys({"name", "area", "top"});
    PatchSpec patch;
    patch.name = readName(item, "patch", i);
    names.add(patch.name, item);
    patch.area = readRect(item.at("area"));
    requireInside(world.bounds, patch.area, item.at("area"));
    const YamlNode top = item.at("top");
    patch.top = number(top, -kMaxCoordinate, kMaxCoordinate, "m");
    if (world.ground.enabled && !(patch.top > world.ground.height))
      top.fail("patch top " + format(patch.top) + " must be above the ground height " +
               format(world.ground.height));
    world.patches.push_back(patch);
  }
}

void readRough(const YamlNode& root, WorldSpec& world, NameRegistry& names) {
  const auto items = listOf(root, "rough");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YamlNode& item = items[i];
    item.allowKeys({"name", "area", "amplitude", "cell", "seed"});
    RoughSpec rough;
    rough.name = readName(item, "rough", i);
    names.add(rough.name, item);
    rough.area = readRect(item.at("area"));
    requireInside(world.bounds, rough.area, item.at("area"));
    if (const auto amplitude = item.find("amplitude"))
      rough.amplitude = inRange(*amplitude, amplitude->asNonNegative(), 0.0, kMaxLength, "m");
    rough.cell = optional(item, "cell", rough.cell, kMinCell, kMaxLength, "m", true);
    const Eigen::Vector2d size = rough.area.max - rough.area.min;
    const double samples = (std::floor(size.x() / rough.cell) + 1) * (std::floor(size.y() / rough.cell) + 1);
    if (samples > kMaxRoughSamples)
      (item.has("cell") ? item.at("cell") : item)
          .fail("the area needs " + format(samples) + " heightfield samples at cell " + format(rough.cell) +
                " m, more than the limit of " + format(kMaxRoughSamples) + "; use a coarser cell");
    if (size.minCoeff() < 2.0 * rough.cell)
      (item.has("cell") ? item.at("cell") : item)
          .fail("cell " + format(rough.cell) + " is too coarse: the area needs at least 2 cells per side");
    if (const auto seed = item.find("seed")) {
      const long value = seed->asInteger();
      if (value < 0 || value > static_cast<long>(std::numeric_limits<std::uint32_t>::max()))
        seed->fail("seed must be in 0..4294967295");
      rough.seed = static_cast<std::uint32_t>(value);
    }
    world.rough.push_back(rough);
  }
}

void readWalls(const YamlNode& root, WorldSpec& world, NameRegistry& names) {
  const auto items = listOf(root, "walls");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YamlNode& item = items[i];
    item.allowKeys({"name", "from", "to", "thickness", "height"});
    WallSpec wall;
    wall.name = readName(item, "wall", i);
    names.add(wall.name, item);
    wall.from = point2(item.at("from"));
    wall.to = point2(item.at("to"));
    requireInside(world.bounds, wall.from, item.at("from"), "wall end");
    requireInside(world.bounds, wall.to, item.at("to"), "wall end");
    if (!((wall.to - wall.from).norm() > 1e-9)) item.at("to").fail("wall has zero length");
    wall.thickness = optional(item, "thickness", wall.thickness, 0.0, kMaxLength, "m", true);
    wall.height = optional(item, "height", wall.height, 0.0, kMaxLength, "m", true);
    world.walls.push_back(wall);
  }
}

void readWater(const YamlNode& root, WorldSpec& world, NameRegistry& names) {
  const auto items = listOf(root, "water");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YamlNode& item = items[i];
    item.allowKeys({"name", "kind", "area", "depth"});
    WaterSpec water;
    if (const auto kind = item.find("kind")) {
      const std::string text = kind->asString();
      if (text == "water")
        water.kind = WaterSpec::Kind::Water;
      else if (text == "gap")
        water.kind = WaterSpec::Kind::Gap;
      else
        kind->fail("kind must be 'water' or 'gap', got '" + text + "'");
    }
    water.name = readName(item, water.kind == WaterSpec::Kind::Gap ? "gap" : "water", i);
    names.add(water.name, item);
    water.area = readRect(item.at("area"));
    requireInside(world.bounds, water.area, item.at("area"));
    water.depth = optional(item, "depth", water.depth, 0.0, kMaxLength, "m", true);
    world.water.push_back(water);
  }
}

/// A ramp's ends: a run of at least kMinRampRun, a grade of at most kMaxRampGrade, the lower end not
/// below the ground, the top face's corners inside the bounds.
void checkRamp(const YamlNode& item, const WorldSpec& world, const RampSpec& ramp) {
  const double run = rampRun(ramp);
  if (!(run >= kMinRampRun && run <= kMaxLength))
    item.at("to").fail("the ramp's horizontal run from 'from' to 'to' must be in [" + format(kMinRampRun) +
                       ", " + format(kMaxLength) + "] m, got " + format(run));
  const double grade = rampGrade(ramp);
  if (!(grade <= kMaxRampGrade))
    item.at("to").fail("the ramp's grade atan(rise / run) must be at most 45 degrees, got " +
                       format(grade * 180.0 / M_PI) + " degrees (rise " +
                       format(std::abs(ramp.to.z() - ramp.from.z())) + " m over " + format(run) + " m)");
  const double low = std::min(ramp.from.z(), ramp.to.z());
  if (world.ground.enabled && low < world.ground.height)
    item.at(ramp.from.z() <= ramp.to.z() ? "from" : "to")
        .fail("the ramp's lower end at z = " + format(low) + " m is below the ground height " +
              format(world.ground.height) + " m");
  for (const Eigen::Vector3d& corner : rampCorners(ramp))
    requireInside(world.bounds, Eigen::Vector2d(corner.head<2>()), item, "ramp '" + ramp.name + "' corner");
}

void readRamps(const YamlNode& root, WorldSpec& world, NameRegistry& names) {
  const auto items = listOf(root, "ramps");
  if (items.size() > kMaxRamps)
    root.at("ramps").fail("has " + std::to_string(items.size()) + " ramps, more than the limit of " +
                          std::to_string(kMaxRamps));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YamlNode& item = items[i];
    item.allowKeys({"name", "from", "to", "width"});
    RampSpec ramp;
    ramp.name = readName(item, "ramp", i);
    names.add(ramp.name, item);
    ramp.from = point3(item.at("from"));
    ramp.to = point3(item.at("to"));
    ramp.width = optional(item, "width", ramp.width, 0.0, kMaxLength, "m", true);
    checkRamp(item, world, ramp);
    world.ramps.push_back(ramp);
  }
}

/// The direction/length/radius fields shared by branches and ladders.
void readBranchShape(const YamlNode& item, BranchSpec& branch) {
  if (const auto direction = item.find("direction")) branch.direction = readDirection(*direction);
  branch.length = optional(item, "length", branch.length, 0.0, kMaxLength, "m", true);
  branch.radius = optional(item, "radius", branch.radius, kMinRadius, kMaxRadius, "m", true);
}

void readBranches(const YamlNode& root, WorldSpec& world, NameRegistry& names) {
  const auto items = listOf(root, "branches");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YamlNode& item = items[i];
    item.allowKeys({"name", "center", "direction", "length", "radius"});
    BranchSpec branch;
    branch.name = item.at("name").asString();
    if (branch.name.empty()) item.at("name").fail("name must not be empty");
    if (!core::isValidUtf8(branch.name)) item.at("name").fail("name is not valid UTF-8 text");
    names.add(branch.name, item.at("name"));
    branch.center = point3(item.at("center"));
    readBranchShape(item, branch);
    requireBranchInside(world.bounds, branch, item);
    world.branches.push_back(branch);
  }
}

/// The branch budget applied to one ladder's rungs (the world's total is checked in readWorld).
void requireLadderBudget(const YamlNode& node, std::uint64_t rungs) {
  core::requireWithinBudget(rungs, core::limits().branches, "branches", "--limit-branches", node.source(),
                            node.path());
}

/// Gaps between consecutive ladder branches: `count` + `spacing` (even) or `spacings` (uneven).
std::vector<double> readLadderGaps(const YamlNode& item) {
  const bool even = item.has("count") || item.has("spacing");
  if (item.has("spacings")) {
    if (even) item.fail("give either 'count' and 'spacing' (even ladder) or 'spacings' (uneven), not both");
    std::vector<double> gaps;
    for (const auto& gap : item.at("spacings").items())
      gaps.push_back(inRange(gap, gap.asPositive(), 0.0, kMaxLength, "m"));
    if (gaps.empty()) item.at("spacings").fail("needs at least one gap");
    return gaps;
  }
  if (!item.has("count")) item.fail("a ladder needs 'count' and 'spacing', or a list 'spacings' of gaps");
  const YamlNode count_node = item.at("count");
  const long count = count_node.asInteger();
  if (count < 1) count_node.fail("count must be at least 1");
  requireLadderBudget(count_node, static_cast<std::uint64_t>(count));
  if (count == 1) {
    if (item.has("spacing")) item.at("spacing").asPositive();  // validated even when unused
    return {};
  }
  const YamlNode spacing_node = item.at("spacing");
  const double spacing = inRange(spacing_node, spacing_node.asPositive(), 0.0, kMaxLength, "m");
  return std::vector<double>(static_cast<std::size_t>(count - 1), spacing);
}

void readLadders(const YamlNode& root, WorldSpec& world, NameRegistry& names) {
  const auto items = listOf(root, "ladders");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YamlNode& item = items[i];
    item.allowKeys({"name", "start", "step", "count", "spacing", "spacings", "rise", "heights", "direction",
                    "length", "radius"});
    const std::string prefix = item.at("name").asString();
    if (prefix.empty()) item.at("name").fail("name must not be empty");
    if (!core::isValidUtf8(prefix)) item.at("name").fail("name is not valid UTF-8 text");
    const Eigen::Vector3d start = point3(item.at("start"));
    const Eigen::Vector3d step = item.has("step") ? readDirection(item.at("step")) : Eigen::Vector3d::UnitX();
    const std::vector<double> gaps = readLadderGaps(item);
    const std::size_t count = gaps.size() + 1;

    std::vector<double> heights(count, 0.0);
    if (item.has("heights")) {
      if (item.has("rise")) item.fail("give either 'rise' or 'heights', not both");
      const auto list = item.at("heights").items();
      if (list.size() != count)
        item.at("heights").fail("has " + std::to_string(list.size()) + " entries but the ladder has " +
                                std::to_string(count) + " branches");
      for (std::size_t k = 0; k < count; ++k)
        heights[k] = number(list[k], -kMaxCoordinate, kMaxCoordinate, "m");
    } else {
      const double rise = optional(item, "rise", 0.0, -kMaxLength, kMaxLength, "m");
      for (std::size_t k = 0; k < count; ++k) heights[k] = rise * static_cast<double>(k);
    }

    BranchSpec shape;
    readBranchShape(item, shape);
    double along = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      if (k > 0) along += gaps[k - 1];
      BranchSpec branch = shape;
      branch.name = prefix + std::to_string(k + 1);
      names.add(branch.name, item);
      branch.center = start + along * step + heights[k] * Eigen::Vector3d::UnitZ();
      requireBranchInside(world.bounds, branch, item);
      world.branches.push_back(branch);
    }
  }
}

Hand readHand(const YamlNode& node) {
  const std::string text = node.asString();
  if (text == "left") return Hand::Left;
  if (text == "right") return Hand::Right;
  node.fail("hand must be 'left' or 'right', got '" + text + "'");
}

void requireBranchExists(const WorldSpec& world, const YamlNode& node) {
  const std::string name = node.asString();
  if (world.findBranch(name)) return;
  std::string known;
  for (const auto& b : world.branches) known += (known.empty() ? "" : ", ") + b.name;
  node.fail("no branch named '" + name + "'" +
            (known.empty() ? std::string(" (the world has no branches)") : " (branches: " + known + ")"));
}

StartSpec readStart(const YamlNode& node, const WorldSpec& world) {
  node.allowKeys({"mode", "branch", "second_branch", "hands", "position", "yaw", "lying", "lying_turn"});
  StartSpec start;
  const YamlNode mode = node.at("mode");
  const std::string mode_text = mode.asString();
  if (mode_text == "hang")
    start.mode = StartSpec::Mode::Hang;
  else if (mode_text == "stand")
    start.mode = StartSpec::Mode::Stand;
  else
    mode.fail("mode must be 'hang' or 'stand', got '" + mode_text + "'");

  // Fields of the other mode would be silently ignored, so refuse them.
  const bool hang = start.mode == StartSpec::Mode::Hang;
  for (const char* key : {"branch", "second_branch", "hands"})
    if (!hang && node.has(key)) node.at(key).fail(std::string("'") + key + "' applies to mode hang only");
  for (const char* key : {"position", "yaw", "lying", "lying_turn"})
    if (hang && node.has(key)) node.at(key).fail(std::string("'") + key + "' applies to mode stand only");

  if (hang) {
    if (!node.has("branch"))
      throw core::InputError(node.source(), node.path() + ".branch",
                             "missing required field: mode hang needs the name of the branch "
                             "the first hand holds");
    requireBranchExists(world, node.at("branch"));
    start.branch = node.at("branch").asString();
    if (const auto hands = node.find("hands")) {
      const auto list = hands->items();
      if (list.empty() || list.size() > 2) hands->fail("hands must list one or two of left, right");
      start.hands.clear();
      for (const auto& hand : list) start.hands.push_back(readHand(hand));
      if (start.hands.size() == 2 && start.hands[0] == start.hands[1])
        hands->fail("the same hand is listed twice");
    }
    if (const auto second = node.find("second_branch")) {
      if (start.hands.size() != 2) second->fail("second_branch needs two hands");
      requireBranchExists(world, *second);
      start.second_branch = second->asString();
    }
  } else {
    if (const auto position = node.find("position")) {
      start.position = point2(*position);
      requireInside(world.bounds, start.position, *position, "start position");
      for (const auto& water : world.water)
        if (water.area.contains(start.position))
          position->fail("start position " + formatVec(start.position) + " is in " +
                         (water.kind == WaterSpec::Kind::Gap ? "gap" : "water") + " '" + water.name + "'");
    }
    start.yaw = optional(node, "yaw", start.yaw, -kMaxAngle, kMaxAngle, "rad");
    if (const auto lying = node.find("lying")) {
      const std::string text = lying->asString();
      if (text == "back")
        start.lying = StartSpec::Lying::Back;
      else if (text == "front")
        start.lying = StartSpec::Lying::Front;
      else if (text == "left")
        start.lying = StartSpec::Lying::Left;
      else if (text == "right")
        start.lying = StartSpec::Lying::Right;
      else
        lying->fail("lying must be 'back', 'front', 'left' or 'right', got '" + text + "'");
    }
    if (node.has("lying_turn") && !node.has("lying"))
      node.at("lying_turn").fail("'lying_turn' needs 'lying' (the side it turns from)");
    start.lying_turn = optional(node, "lying_turn", start.lying_turn, -0.5 * M_PI, 0.5 * M_PI, "rad");
  }
  return start;
}

/// The stand start puts the robot's lowest point on the ground or a patch, not on an incline.
void refuseStandOnRamp(const YamlNode& where, const WorldSpec& world) {
  if (world.start->mode != StartSpec::Mode::Stand) return;
  for (const auto& ramp : world.ramps)
    if (rampSurfaceAt(ramp, rampBase(world, ramp), world.start->position))
      where.fail("a stand start at " + formatVec(world.start->position) + " is on ramp '" + ramp.name +
                 "'; start on flat ground or a patch");
}

/// Counts branches and ladder rungs before any is built, against core::limits().branches.
void requireBranchBudget(const YamlNode& root) {
  std::uint64_t total = listOf(root, "branches").size();
  for (const auto& ladder : listOf(root, "ladders")) {
    if (!ladder.isMap()) continue;  // reported when the ladder is read
    if (const auto spacings = ladder.find("spacings"); spacings && spacings->isSequence())
      total += spacings->size() + 1;
    else if (const auto count = ladder.find("count"); count && count->isScalar())
      total += static_cast<std::uint64_t>(std::max(1L, count->asInteger()));
    else
      total += 1;
  }
  core::requireWithinBudget(total, core::limits().branches, "branches", "--limit-branches", root.source(),
                            "branches");
}

WorldSpec readWorld(const YamlNode& root) {
  if (!root.isMap()) root.fail("a world file must be a map of fields (name, bounds, branches, ...)");
  root.allowKeys({"name", "bounds", "gravity", "timestep", "solver", "quick_iterations", "ground", "patches",
                  "rough", "walls", "water", "ramps", "branches", "ladders", "start"});
  WorldSpec world;
  world.source = root.source();
  world.name = root.string("name", world.name);
  if (!core::isValidUtf8(world.name)) root.at("name").fail("name is not valid UTF-8 text");
  if (const auto bounds = root.find("bounds")) world.bounds = readRect(*bounds);
  if (const auto gravity = root.find("gravity"))
    world.gravity = inRange(*gravity, gravity->asNonNegative(), 0.0, kMaxGravity, "m/s^2");
  if (const auto solver = root.find("solver")) {
    const std::string name = solver->asString();
    if (name == "direct")
      world.solver = WorldSpec::Solver::Direct;
    else if (name == "quick")
      world.solver = WorldSpec::Solver::Quick;
    else
      solver->fail("solver must be 'direct' or 'quick', got '" + name + "'");
  }
  if (const auto iterations = root.find("quick_iterations")) {
    const long n = iterations->asInteger();
    if (n < 1 || n > 10000) iterations->fail("quick_iterations must be in [1, 10000]");
    world.quick_iterations = static_cast<int>(n);
  }
  if (const auto timestep = root.find("timestep")) {
    world.timestep = timestep->asNumber();
    if (!(world.timestep >= kMinTimestep && world.timestep <= kMaxTimestep))
      timestep->fail("timestep must be in [" + format(kMinTimestep) + ", " + format(kMaxTimestep) +
                     "] s, got " + format(world.timestep));
  }
  if (const auto ground = root.find("ground")) readGround(*ground, world.ground);

  requireBranchBudget(root);
  NameRegistry names;
  readPatches(root, world, names);
  readRough(root, world, names);
  readWalls(root, world, names);
  readWater(root, world, names);
  readRamps(root, world, names);
  readBranches(root, world, names);
  readLadders(root, world, names);
  if (const auto start = root.find("start")) {
    world.start = readStart(*start, world);
    refuseStandOnRamp(start->has("position") ? start->at("position") : *start, world);
  }
  return world;
}

}  // namespace

WorldSpec loadWorldFile(const std::string& path) {
  return readWorld(YamlNode::parse(
      core::readInputFile(path, core::limits().text_bytes, "world", "--limit-text-mb"), path));
}

WorldSpec parseWorld(const std::string& yaml_text, const std::string& source) {
  return readWorld(YamlNode::parse(yaml_text, source));
}

std::string defaultWorldText() {
  return std::string(embedded::default_world, embedded::default_world_size);
}

WorldSpec defaultWorld() {
  return parseWorld(defaultWorldText(), "<default>");
}

}  // namespace mloco::world
