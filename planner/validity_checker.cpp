#include "planner/validity_checker.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mloco::planner {

namespace {

using world::TerrainClass;
constexpr double kHalfDiagonal = 0.70710678118654752;
constexpr double kColumnHeight = 1000.0;  // obstacle cells and the map frame are solid columns [m]
constexpr double kFootLift = 0.02;        // ground footprints float this far above the ground [m]

fcl::Transform3d pose(double x, double y, double z, double yaw) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.translation() = fcl::Vector3d(x, y, z);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

std::shared_ptr<fcl::CollisionGeometryd> shapeOf(const Footprint& f) {
  if (f.shape == Footprint::Shape::Box) return std::make_shared<fcl::Boxd>(f.length, f.width, f.height);
  return std::make_shared<fcl::Cylinderd>(f.radius, f.height);
}

}  // namespace

struct ValidityChecker::Geometry {
  enum CellKind : std::uint8_t { kFree = 0, kSolid = 1, kWall = 2 };
  // Walls as exact FCL boxes (with their heights), one broad phase built once.
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> walls;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> footprints;  // per mode, moved for each query
  std::vector<float> clearance;  // lower bound of the distance from a cell centre to obstacles [m]
  // Per cell: free; solid (an obstacle or out-of-bounds square, decided exactly on the raster); or an
  // obstacle cell of a wall's conservative raster (the wall's FCL box decides).
  std::vector<std::uint8_t> kind;
  // The reference (every solid cell, row runs merged, as an FCL box, plus walls and a frame), built on
  // first use by referenceCollides() only.
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> reference_objects;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> reference;

  static std::unique_ptr<fcl::CollisionObjectd> box(double cx, double cy, double cz, double yaw, double lx,
                                                    double ly, double lz) {
    auto shape = std::make_shared<fcl::Boxd>(lx, ly, lz);
    auto object = std::make_unique<fcl::CollisionObjectd>(shape, pose(cx, cy, cz, yaw));
    object->computeAABB();
    return object;
  }
};

namespace {

// Whether the footprint f at (x, y) with heading (c, s) = (cos, sin) overlaps the axis-aligned square
// of half-width h about (qx, qy) with positive area (separating axes; a circle by its distance).
bool overlapsSquare(const Footprint& f, double x, double y, double c, double s, double qx, double qy,
                    double h) {
  constexpr double kTouch = 1e-9;  // touching is not overlapping
  const double dx = qx - x;
  const double dy = qy - y;
  if (f.shape == Footprint::Shape::Cylinder) {
    const double ex = std::max(std::abs(dx) - h, 0.0);
    const double ey = std::max(std::abs(dy) - h, 0.0);
    return ex * ex + ey * ey < (f.radius - kTouch) * (f.radius - kTouch);
  }
  const double a = 0.5 * f.length;
  const double b = 0.5 * f.width;
  const double ac = std::abs(c), as = std::abs(s);
  if (std::abs(dx) >= h + a * ac + b * as - kTouch) return false;
  if (std::abs(dy) >= h + a * as + b * ac - kTouch) return false;
  if (std::abs(dx * c + dy * s) >= a + h * (ac + as) - kTouch) return false;
  if (std::abs(-dx * s + dy * c) >= b + h * (ac + as) - kTouch) return false;
  return true;
}

}  // namespace

ValidityChecker::ValidityChecker(const world::EnvironmentMap& map, const ModeSet& modes, const StopFn& stop,
                                 const std::vector<SpeedPenalty>& penalties)
    : map_(map), modes_(modes), geometry_(std::make_unique<Geometry>()) {
  // The lattice holds a layer of cells per ground mode: its node indices must stay ints.
  double layers = 0.0;
  for (const auto& m : modes_.modes) layers += m.kind == ModeModel::Kind::Ground;
  if (layers * map.cellCount() > double(world::limits::kMaxCellsLimit))
    throw core::InputError(map.source, "modes",
                           std::to_string(int(layers)) + " ground modes x " +
                               std::to_string(map.cellCount()) +
                               " cells are more lattice nodes than the limit of " +
                               std::to_string(world::limits::kMaxCellsLimit));
  const int n = map.cellCount();
  const double r = map.resolution();
  const auto& elevation = map.layer(world::layers::kElevation);
  elevation_ = &elevation;

  // Slope over about a footprint's scale (0.2 m each side), so that sensor-scale bumps count as roughness.
  const int k = std::max(1, int(std::lround(0.2 / r)));
  slope_.assign(n, std::numeric_limits<float>::quiet_NaN());
  auto e = [&](int ix, int iy) {
    return map.inside(ix, iy) ? elevation[map.linear(ix, iy)] : std::numeric_limits<float>::quiet_NaN();
  };
  for (int iy = 0; iy < map.sizeY(); ++iy) {
    pollStop(stop);
    for (int ix = 0; ix < map.sizeX(); ++ix) {
      const float c = e(ix, iy);
      if (std::isnan(c)) continue;
      auto diff = [&](int dx, int dy) {
        const float a = e(ix + dx * k, iy + dy * k);
        const float b = e(ix - dx * k, iy - dy * k);
        if (!std::isnan(a) && !std::isnan(b)) return double(a - b) / (2.0 * k * r);
        if (!std::isnan(a)) return double(a - c) / (k * r);
        if (!std::isnan(b)) return double(c - b) / (k * r);
        return 0.0;
      };
      slope_[map.linear(ix, iy)] = float(std::atan(std::hypot(diff(1, 0), diff(0, 1))));
    }
  }

  // Terrain per cell, once.
  class_ = map.classCodes();
  applyPenalties(penalties);
  std::vector<std::int8_t>& cls = class_;
  std::vector<bool> blocked(n, false);
  for (int i = 0; i < n; ++i)
    blocked[i] =
        cls[i] < 0 || cls[i] == int(TerrainClass::Obstacle) || cls[i] == int(TerrainClass::OutOfBounds);
  geometry_->clearance = world::distanceTransform(blocked, map.sizeX(), map.sizeY(), true, stop);
  for (auto& v : geometry_->clearance) v = float(std::max(0.0, (v - kHalfDiagonal) * r));

  passable_.resize(modes_.modes.size());
  under_.resize(modes_.modes.size());
  networks_.resize(modes_.modes.size());
  no_steps_.assign(modes_.modes.size(), 0);
  for (int mi = 0; mi < int(modes_.modes.size()); ++mi) {
    pollStop(stop);
    const ModeModel& m = modes_.modes[mi];
    shapes_.push_back(m.footprint.inflated(m.margin));
    reach_.push_back(shapes_.back().circumRadius());
    geometry_->footprints.push_back(std::make_unique<fcl::CollisionObjectd>(shapeOf(shapes_.back())));
    if (m.kind == ModeModel::Kind::Branch) {
      networks_[mi] = world::BranchNetwork::build(map, m.reach, m.grasp_min, m.grasp_max, m.grasp_spacing,
                                                  m.max_branch_radius);
      continue;
    }
    buildTerrainUnder(mi, stop);
    // Ground the mode cannot stand on, apart from solid obstacles (those are FCL geometry).
    std::vector<bool> unsupported(n, false);
    bool any_unsupported = false;
    for (int i = 0; i < n; ++i) {
      unsupported[i] = cls[i] < 0 || (!blocked[i] && m.speed[cls[i]] <= 0.0);
      any_unsupported = any_unsupported || unsupported[i];
    }
    // Without such ground (a plain grid of free and solid cells) every distance is infinite.
    const std::vector<float> support =
        any_unsupported ? world::distanceTransform(unsupported, map.sizeX(), map.sizeY(), false, stop)
                        : std::vector<float>(n, std::numeric_limits<float>::infinity());
    auto& pass = passable_[mi];
    pass.assign(n, 0);
    const double need = m.footprint.halfWidth();
    for (int i = 0; i < n; ++i) {
      if (blocked[i] || m.speed[cls[i]] <= 0.0) continue;
      if (!(slope_[i] <= m.max_slope)) continue;
      if ((double(support[i]) - kHalfDiagonal) * r < need) continue;
      pass[i] = 1;
    }
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int i = 0; i < n; ++i)
      if (pass[i]) {
        lo = std::min(lo, elevation[i]);
        hi = std::max(hi, elevation[i]);
      }
    // The float difference the step test computes is monotone in the exact one: none can exceed this.
    no_steps_[mi] = !(std::abs(hi - lo) > m.max_step);
  }

  // Obstacle geometry: solid cells on the raster, walls (and the cells of their raster) for FCL.
  auto& kind = geometry_->kind;
  kind.assign(n, Geometry::kFree);
  for (int i = 0; i < n; ++i)
    if (cls[i] == int(TerrainClass::Obstacle) || cls[i] == int(TerrainClass::OutOfBounds))
      kind[i] = Geometry::kSolid;
  for (const auto& w : map.walls()) {
    pollStop(stop);
    markWallCells(w);
    const Eigen::Vector2d d = w.to - w.from;
    const Eigen::Vector2d c = 0.5 * (w.from + w.to);
    double base = 0.0;
    if (auto cell = map.cellAt(c)) {
      const float ec = elevation[map.linear(cell->x(), cell->y())];
      if (!std::isnan(ec)) base = ec;
    }
    geometry_->walls.push_back(Geometry::box(c.x(), c.y(), base + 0.5 * w.height, std::atan2(d.y(), d.x()),
                                             std::max(w.boxLength(), 1e-3), w.thickness, w.height));
  }
  std::vector<fcl::CollisionObjectd*> raw;
  for (auto& o : geometry_->walls) raw.push_back(o.get());
  geometry_->manager.registerObjects(raw);
  geometry_->manager.setup();
}

// Obstacle cells within half a wall's thickness (plus half a cell diagonal) of its axis, which runs on
// through the caps (half a thickness beyond each end), belong to the wall: the wall's FCL box decides
// there, not the cell's square.
void ValidityChecker::markWallCells(const world::WallSpec& w) {
  const double r = map_.resolution();
  const double reach = 0.5 * w.thickness + kHalfDiagonal * r + 1e-9;
  const Eigen::Vector2d axis = w.to - w.from;
  const double len = axis.norm();
  const Eigen::Vector2d cap =
      0.5 * w.thickness * (len > 0.0 ? Eigen::Vector2d(axis / len) : Eigen::Vector2d(1.0, 0.0));
  const Eigen::Vector2d from = w.from - cap;
  const Eigen::Vector2d to = w.to + cap;
  const Eigen::Vector2d lo = from.cwiseMin(to) - Eigen::Vector2d::Constant(reach);
  const Eigen::Vector2d hi = from.cwiseMax(to) + Eigen::Vector2d::Constant(reach);
  const Eigen::Vector2d o = map_.origin();
  const int x0 = int(std::clamp(std::floor((lo.x() - o.x()) / r), 0.0, double(map_.sizeX() - 1)));
  const int x1 = int(std::clamp(std::floor((hi.x() - o.x()) / r), -1.0, double(map_.sizeX() - 1)));
  const int y0 = int(std::clamp(std::floor((lo.y() - o.y()) / r), 0.0, double(map_.sizeY() - 1)));
  const int y1 = int(std::clamp(std::floor((hi.y() - o.y()) / r), -1.0, double(map_.sizeY() - 1)));
  const Eigen::Vector2d ab = to - from;
  const double l2 = ab.squaredNorm();
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const int i = map_.linear(ix, iy);
      if (geometry_->kind[i] == Geometry::kFree || class_[i] != int(TerrainClass::Obstacle)) continue;
      const Eigen::Vector2d p = map_.cellCenter(ix, iy);
      const double t = l2 > 0.0 ? std::clamp((p - from).dot(ab) / l2, 0.0, 1.0) : 0.0;
      if ((from + t * ab - p).norm() <= reach) geometry_->kind[i] = Geometry::kWall;
    }
}

ValidityChecker::~ValidityChecker() = default;

void ValidityChecker::buildTerrainUnder(int mode, const StopFn& stop) {
  // The ground under the footprint sets the speed, not the ground under its centre: beside rocks,
  // with its feet on them, a mode walks as on rocks. Each passable class slower than a cell's own
  // reaches reach_[mode] (the circumradius of the footprint with its margin) round its cells.
  const ModeModel& m = modes_.modes[mode];
  const int n = map_.cellCount();
  for (int c = 0; c < world::kTerrainClassCount; ++c) {
    if (!(m.speed[c] > 0.0)) continue;
    std::vector<bool> slower(n, false);
    bool any = false;
    for (int i = 0; i < n; ++i) {
      slower[i] = class_[i] == c;
      any = any || slower[i];
    }
    if (!any) continue;
    bool beside_faster = false;
    for (int i = 0; i < n && !beside_faster; ++i)
      beside_faster = class_[i] >= 0 && m.speed[class_[i]] > m.speed[c];
    if (!beside_faster) continue;
    pollStop(stop);
    const std::vector<float> d = world::distanceTransform(slower, map_.sizeX(), map_.sizeY(), false, stop);
    if (under_[mode].empty()) under_[mode] = class_;
    const double r = map_.resolution();
    for (int i = 0; i < n; ++i) {
      const int now = under_[mode][i];
      if (now < 0 || !(m.speed[now] > m.speed[c])) continue;
      if ((double(d[i]) - kHalfDiagonal) * r < reach_[mode]) under_[mode][i] = static_cast<std::int8_t>(c);
    }
  }
}

double ValidityChecker::speedAt(int mode, int ix, int iy) const {
  const int cell = map_.linear(ix, iy);
  const ModeModel& m0 = modes_.modes[mode];
  const int c = m0.kind == ModeModel::Kind::Branch ? class_[cell] : classFor(mode, cell);
  if (c < 0) return 0.0;
  const ModeModel& m = modes_.modes[mode];
  return m.kind == ModeModel::Kind::Branch ? m.branch_speed : m.speed[c] / slowAt(mode, cell);
}

void ValidityChecker::applyPenalties(const std::vector<SpeedPenalty>& penalties) {
  const double r = map_.resolution();
  for (const SpeedPenalty& p : penalties) {
    if (!p.center.allFinite() || !(p.radius > 0.0 && p.radius < 1e3) || !(p.factor >= 1.0 && p.factor < 1e6))
      throw core::InputError(map_.source, "penalties",
                             "a penalty needs a finite centre, a radius in (0, 1000) m and a factor in [1, 1e6)");
    bool named = p.mode.empty();
    for (int mode = 0; mode < int(modes_.modes.size()); ++mode) {
      const ModeModel& m = modes_.modes[mode];
      if (m.kind != ModeModel::Kind::Ground || !(p.mode.empty() || p.mode == m.name)) continue;
      named = true;
      if (slow_.empty()) slow_.resize(modes_.modes.size());
      if (slow_[mode].empty()) slow_[mode].assign(map_.cellCount(), 1.0f);
      // The cells whose centres lie in the disc: the box of cells around it, each tested.
      const Eigen::Vector2d c = (p.center - map_.origin()) / r;
      const double k = p.radius / r + 1.0;
      auto index = [](double v, int size) { return int(std::clamp(v, 0.0, double(size))); };
      const int x0 = index(c.x() - k, map_.sizeX()), x1 = index(c.x() + k, map_.sizeX());
      const int y0 = index(c.y() - k, map_.sizeY()), y1 = index(c.y() + k, map_.sizeY());
      for (int iy = y0; iy < y1; ++iy)
        for (int ix = x0; ix < x1; ++ix)
          if ((map_.cellCenter(ix, iy) - p.center).norm() <= p.radius) {
            float& f = slow_[mode][map_.linear(ix, iy)];
            f = std::max(f, float(p.factor));
          }
    }
    if (!named)
      throw core::InputError(map_.source, "penalties", "no ground mode named '" + p.mode + "' to penalise");
  }
}

double ValidityChecker::footprintZ(int mode, double x, double y) const {
  const ModeModel& m = modes_.modes[mode];
  if (m.kind == ModeModel::Kind::Branch) {
    double best = std::numeric_limits<double>::infinity();
    double bz = 0.0;
    for (const auto& br : map_.branches()) {
      const double d = world::horizontalDistanceToBranch(br, {x, y});
      if (d < best) {
        best = d;
        bz = br.center.z();
      }
    }
    return bz - 0.5 * m.footprint.height;
  }
  double z = 0.5 * m.footprint.height + kFootLift;
  if (auto cell = map_.cellAt({x, y})) {
    const float e = map_.at(world::layers::kElevation, cell->x(), cell->y());
    if (!std::isnan(e)) z += e;
  }
  return z;
}

bool ValidityChecker::cellsCollide(int mode, double x, double y, double yaw, bool* near_wall) const {
  const Footprint& f = shapes_[mode];
  const double reach = reach_[mode];
  const double r = map_.resolution();
  const Eigen::Vector2d o = map_.origin();
  // A cylinder's test does not depend on the heading.
  const bool box = f.shape == Footprint::Shape::Box;
  const double c = box ? std::cos(yaw) : 1.0, s = box ? std::sin(yaw) : 0.0;
  const int x0 = int(std::floor((x - reach - o.x()) / r)), x1 = int(std::floor((x + reach - o.x()) / r));
  const int y0 = int(std::floor((y - reach - o.y()) / r)), y1 = int(std::floor((y + reach - o.y()) / r));
  const auto& kind = geometry_->kind;
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      // Beyond the map edge everything is solid (the frame).
      const std::uint8_t k = map_.inside(ix, iy) ? kind[map_.linear(ix, iy)] : std::uint8_t(Geometry::kSolid);
      if (k == Geometry::kFree) continue;
      const double qx = o.x() + (ix + 0.5) * r, qy = o.y() + (iy + 0.5) * r;
      if (!overlapsSquare(f, x, y, c, s, qx, qy, 0.5 * r)) continue;
      if (k == Geometry::kSolid) return true;
      *near_wall = true;
    }
  return false;
}

CellStencil ValidityChecker::stencil(int mode, const Eigen::Vector2d& offset, double yaw) const {
  CellStencil st{mode, offset, yaw, {}};
  const Footprint& f = shapes_[mode];
  const double r = map_.resolution();
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double reach = f.circumRadius();
  const int x0 = int(std::floor((offset.x() - reach) / r + 0.5)),
            x1 = int(std::floor((offset.x() + reach) / r + 0.5));
  const int y0 = int(std::floor((offset.y() - reach) / r + 0.5)),
            y1 = int(std::floor((offset.y() + reach) / r + 0.5));
  for (int j = y0; j <= y1; ++j)
    for (int i = x0; i <= x1; ++i)
      if (overlapsSquare(f, offset.x(), offset.y(), c, s, i * r, j * r, 0.5 * r)) st.cells.emplace_back(i, j);
  return st;
}

bool ValidityChecker::stencilCollides(const CellStencil& st, int ix, int iy) const {
  const auto& kind = geometry_->kind;
  const int sx = map_.sizeX(), sy = map_.sizeY();
  bool near_wall = false;
  for (const Eigen::Vector2i& o : st.cells) {
    const int x = ix + o.x(), y = iy + o.y();
    if (x < 0 || y < 0 || x >= sx || y >= sy) return true;  // beyond the edge: the frame
    const std::uint8_t k = kind[std::size_t(y) * sx + x];
    if (k == Geometry::kSolid) return true;
    near_wall |= k == Geometry::kWall;
  }
  if (!near_wall) return false;
  const Eigen::Vector2d p = map_.cellCenter(ix, iy) + st.offset;
  return wallsCollide(st.mode, p.x(), p.y(), st.yaw);
}

bool ValidityChecker::wallsCollide(int mode, double x, double y, double yaw) const {
  ++fcl_checks_;
  fcl::CollisionObjectd& fp = *geometry_->footprints[mode];
  fp.setTransform(pose(x, y, footprintZ(mode, x, y), yaw));
  fp.computeAABB();
  fcl::DefaultCollisionData<double> data;
  geometry_->manager.collide(&fp, &data, fcl::DefaultCollisionFunction<double>);
  return data.result.isCollision();
}

void ValidityChecker::buildReference() const {
  Geometry& g = *geometry_;
  const double r = map_.resolution();
  for (const auto& w : g.walls) {
    const auto& box = static_cast<const fcl::Boxd&>(*w->collisionGeometry());
    const Eigen::Vector3d t = w->getTranslation();
    const double yaw = std::atan2(w->getRotation()(1, 0), w->getRotation()(0, 0));
    g.reference_objects.push_back(
        Geometry::box(t.x(), t.y(), t.z(), yaw, box.side.x(), box.side.y(), box.side.z()));
  }
  for (int iy = 0; iy < map_.sizeY(); ++iy) {
    int ix = 0;
    while (ix < map_.sizeX()) {
      if (g.kind[map_.linear(ix, iy)] != Geometry::kSolid) {
        ++ix;
        continue;
      }
      int end = ix + 1;
      while (end < map_.sizeX() && g.kind[map_.linear(end, iy)] == Geometry::kSolid) ++end;
      const Eigen::Vector2d lo = map_.cellCenter(ix, iy) - Eigen::Vector2d(0.5 * r, 0.5 * r);
      const double len = (end - ix) * r;
      g.reference_objects.push_back(
          Geometry::box(lo.x() + 0.5 * len, lo.y() + 0.5 * r, 0.0, 0.0, len, r, kColumnHeight));
      ix = end;
    }
  }
  const world::Rect b = map_.bounds();
  const Eigen::Vector2d size = b.max - b.min;
  const double t = 1000.0;  // frame thickness [m]: everything beyond the edge is solid
  auto frame = [&](double cx, double cy, double lx, double ly) {
    g.reference_objects.push_back(Geometry::box(cx, cy, 0.0, 0.0, lx, ly, kColumnHeight));
  };
  frame(b.min.x() - 0.5 * t, b.min.y() + 0.5 * size.y(), t, size.y() + 2 * t);
  frame(b.max.x() + 0.5 * t, b.min.y() + 0.5 * size.y(), t, size.y() + 2 * t);
  frame(b.min.x() + 0.5 * size.x(), b.min.y() - 0.5 * t, size.x(), t);
  frame(b.min.x() + 0.5 * size.x(), b.max.y() + 0.5 * t, size.x(), t);
  for (auto& o : g.reference_objects) o->computeAABB();
  std::vector<fcl::CollisionObjectd*> raw;
  for (auto& o : g.reference_objects) raw.push_back(o.get());
  g.reference = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  g.reference->registerObjects(raw);
  g.reference->setup();
}

bool ValidityChecker::referenceCollides(int mode, double x, double y, double yaw) const {
  if (!geometry_->reference) buildReference();
  fcl::CollisionObjectd fp(shapeOf(shapes_[mode]));
  fp.setTransform(pose(x, y, footprintZ(mode, x, y), yaw));
  fp.computeAABB();
  fcl::DefaultCollisionData<double> data;
  geometry_->reference->collide(&fp, &data, fcl::DefaultCollisionFunction<double>);
  return data.result.isCollision();
}

float ValidityChecker::clearance(int ix, int iy) const {
  return geometry_->clearance[map_.linear(ix, iy)];
}

bool ValidityChecker::footprintCollides(int mode, double x, double y, double yaw) const {
  const auto cell = map_.cellAt({x, y});
  if (!cell) return true;
  return footprintCollidesIn(mode, x, y, yaw, cell->x(), cell->y());
}

bool ValidityChecker::footprintCollidesIn(int mode, double x, double y, double yaw, int ix, int iy) const {
  // The clearance bounds the distance from the cell centre; the point lies this far from it.
  const Eigen::Vector2d offset = Eigen::Vector2d(x, y) - map_.cellCenter(ix, iy);
  const double free = geometry_->clearance[map_.linear(ix, iy)] - offset.norm();
  if (free >= reach_[mode]) return false;
  bool near_wall = false;
  if (cellsCollide(mode, x, y, yaw, &near_wall)) return true;
  return near_wall && wallsCollide(mode, x, y, yaw);
}

bool ValidityChecker::groundValid(int mode, const PlanState& s) const {
  const auto cell = map_.cellAt(s.position());
  if (!cell || !passable_[mode][map_.linear(cell->x(), cell->y())]) return false;
  return !footprintCollides(mode, s.x, s.y, s.yaw);
}

bool ValidityChecker::branchValid(const ModeModel& m, int mode, const PlanState& s) const {
  if (!map_.cellAt(s.position())) return false;
  bool near = false;
  for (const auto& br : map_.branches())
    if (world::horizontalDistanceToBranch(br, s.position()) <= 0.5 * m.reach + 1e-9) {
      near = true;
      break;
    }
  return near && !footprintCollides(mode, s.x, s.y, s.yaw);
}

bool ValidityChecker::isValid(const PlanState& s) const {
  if (s.mode < 0 || s.mode >= int(modes_.modes.size()) || !std::isfinite(s.x) || !std::isfinite(s.y))
    return false;
  const ModeModel& m = modes_.modes[s.mode];
  return m.kind == ModeModel::Kind::Branch ? branchValid(m, s.mode, s) : groundValid(s.mode, s);
}

bool ValidityChecker::transitionAllowedAt(int from, int to, const Eigen::Vector2d& p) const {
  const TransitionModel* t = modes_.transition(from, to);
  if (!t) return false;
  const auto cell = map_.cellAt(p);
  if (!cell) return false;
  bool known = true;
  const TerrainClass c = map_.terrainClass(cell->x(), cell->y(), &known);
  if (!known || !t->on[int(c)]) return false;
  for (int mode : {from, to})
    if (modes_.modes[mode].kind == ModeModel::Kind::Branch) {
      bool under = false;
      for (const auto& g : networks_[mode].points)
        if (g.from_ground && (g.position.head<2>() - p).norm() <= 1e-6) {
          under = true;
          break;
        }
      if (!under) return false;
    }
  return true;
}

bool ValidityChecker::motionValid(const PlanState& a, const PlanState& b) const {
  if (a.mode != b.mode) {
    if ((a.position() - b.position()).norm() > 1e-9) return false;
    return transitionAllowedAt(a.mode, b.mode, a.position()) && isValid(a) && isValid(b);
  }
  if (a.mode < 0 || a.mode >= int(modes_.modes.size())) return false;
  const ModeModel& m = modes_.modes[a.mode];
  const double len = (b.position() - a.position()).norm();
  // A cylinder turning on the spot covers the same ground at every heading.
  if (len == 0.0 && shapes_[a.mode].shape == Footprint::Shape::Cylinder) return isValid(a);
  double dyaw = a.yaw == b.yaw ? 0.0 : std::remainder(b.yaw - a.yaw, 2.0 * M_PI);  // remainder(0) = 0
  const int n = std::max(1, int(std::ceil(std::max(len / (0.25 * map_.resolution()), std::abs(dyaw) / 0.1))));
  if (m.kind == ModeModel::Kind::Ground) return groundMotionValid(a, b, n, dyaw);
  const auto& elevation = *elevation_;
  int last_cell = -1;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    const PlanState s{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.yaw + t * dyaw, a.mode};
    if (!isValid(s)) return false;
    if (m.kind == ModeModel::Kind::Ground) {
      const auto cell = map_.cellAt(s.position());
      const int c = map_.linear(cell->x(), cell->y());
      if (last_cell >= 0 && c != last_cell && std::abs(elevation[c] - elevation[last_cell]) > m.max_step)
        return false;
      last_cell = c;
    }
  }
  return true;
}

// The samples and tests of motionValid()'s loop (isValid() of each state, then the height step between
// consecutive cells), with each sample's cell computed once instead of three times.
bool ValidityChecker::groundMotionValid(const PlanState& a, const PlanState& b, int n, double dyaw) const {
  const int mode = a.mode;
  const double max_step = modes_.modes[mode].max_step;
  const bool steps = !no_steps_[mode];
  const std::vector<std::uint8_t>& pass = passable_[mode];
  const float* elevation = elevation_->data();
  int last_cell = -1;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
    if (!std::isfinite(x) || !std::isfinite(y)) return false;
    const auto cell = map_.cellAt({x, y});
    if (!cell) return false;
    const int c = map_.linear(cell->x(), cell->y());
    if (!pass[c] || footprintCollidesIn(mode, x, y, a.yaw + t * dyaw, cell->x(), cell->y())) return false;
    if (steps && last_cell >= 0 && c != last_cell && std::abs(elevation[c] - elevation[last_cell]) > max_step)
      return false;
    last_cell = c;
  }
  return true;
}

bool ValidityChecker::lineHitsSolid(const PlanState& a, const PlanState& b) const {
  const Footprint& f = shapes_[a.mode];
  const double inner = f.shape == Footprint::Shape::Box ? 0.5 * std::min(f.length, f.width) : f.radius;
  const double r = map_.resolution();
  // motionValid samples at most r/4 apart, so one lies within r/8 of every point of the line; its
  // footprint (containing a disc of radius `inner`) then overlaps a solid square holding that point.
  if (!(inner > 0.13 * r)) return false;
  const double len = (b.position() - a.position()).norm();
  const int n = std::max(1, int(std::ceil(len / (0.5 * r))));
  const auto& kind = geometry_->kind;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    const auto cell = map_.cellAt({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    if (!cell || kind[map_.linear(cell->x(), cell->y())] == Geometry::kSolid) return true;
  }
  return false;
}

double ValidityChecker::motionCost(const PlanState& a, const PlanState& b) const {
  if (a.mode != b.mode) {
    const TransitionModel* t = modes_.transition(a.mode, b.mode);
    return t ? t->time : std::numeric_limits<double>::infinity();
  }
  const double len = (b.position() - a.position()).norm();
  if (len <= 0.0) return 0.0;
  const ModeModel& m = modes_.modes[a.mode];
  if (m.kind == ModeModel::Kind::Branch) return len / m.branch_speed;
  const int n = std::max(1, int(std::ceil(len / (0.25 * map_.resolution()))));
  // Per sample (len / n) / v, the division done again only where the speed changes.
  const double piece = len / n;
  double time = 0.0, last_v = -1.0, dt = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) / n;
    const auto cell = map_.cellAt({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    if (!cell) return std::numeric_limits<double>::infinity();
    const int lin = map_.linear(cell->x(), cell->y());
    const int c = classFor(a.mode, lin);
    const double v = c < 0 ? 0.0 : m.speed[c] / slowAt(a.mode, lin);
    if (v <= 0.0) return std::numeric_limits<double>::infinity();
    if (v != last_v) {
      last_v = v;
      dt = piece / v;
    }
    time += dt;
  }
  return time;
}

}  // namespace mloco::planner
