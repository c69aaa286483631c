#include "world/environment_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "core/errors.hpp"
#include "world/ramp_geometry.hpp"
#include "world/rough_terrain.hpp"

namespace mloco::world {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// 1D squared distance transform of f (lower envelope of parabolas), Felzenszwalb & Huttenlocher 2012.
void transform1d(const std::vector<float>& f, std::vector<float>& d, std::vector<int>& v,
                 std::vector<float>& z) {
  const int n = static_cast<int>(f.size());
  int k = 0;
  int first = 0;
  while (first < n && !std::isfinite(f[first])) ++first;
  if (first == n) {
    std::fill(d.begin(), d.end(), kInf);
    return;
  }
  v[0] = first;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = first + 1; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    float s = 0.0f;
    while (true) {
      const int p = v[k];
      s = ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float diff = float(q - v[k]);
    d[q] = diff * diff + f[v[k]];
  }
}

// The first pass of the transform on a binary image (0 blocked, infinity free), along the columns:
// each cell's distance along its column to the nearest blocked cell, by a scan down and a scan up,
// squared. It gives what transform1d gives on each column (squares of whole numbers, exact in
// float), but walks the grid row by row instead of striding down each column.
void columnPass(std::vector<float>& grid, int wx, int wy, const StopFn& stop) {
  for (int iy = 1; iy < wy; ++iy) {
    if ((iy & 63) == 0) pollStop(stop);
    float* row = grid.data() + std::size_t(iy) * wx;
    const float* above = row - wx;
    for (int ix = 0; ix < wx; ++ix) row[ix] = std::min(row[ix], above[ix] + 1.0f);
  }
  for (int iy = wy - 2; iy >= 0; --iy) {
    if ((iy & 63) == 0) pollStop(stop);
    float* row = grid.data() + std::size_t(iy) * wx;
    const float* below = row + wx;
    for (int ix = 0; ix < wx; ++ix) row[ix] = std::min(row[ix], below[ix] + 1.0f);
  }
  for (float& g : grid) g *= g;
}

// Marks every cell the oriented wall box (square caps included: WallSpec::boxLength) overlaps (a
// conservative raster).
void rasteriseWall(EnvironmentMap& map, const WallSpec& wall, std::vector<float>& cls) {
  const Eigen::Vector2d axis = wall.to - wall.from;
  const double len = axis.norm();
  const Eigen::Vector2d u = len > 0.0 ? Eigen::Vector2d(axis / len) : Eigen::Vector2d(1.0, 0.0);
  const Eigen::Vector2d n(-u.y(), u.x());
  const Eigen::Vector2d centre = 0.5 * (wall.from + wall.to);
  const double hw = 0.5 * wall.thickness;
  const double hl = 0.5 * wall.boxLength();
  const double r = map.resolution();
  // Separating-axis test of the cell square against the wall rectangle (the caps reach hw * sqrt 2
  // beyond an end in x or y at most).
  const double lo_x = std::min(wall.from.x(), wall.to.x()) - 2.0 * hw - r;
  const double hi_x = std::max(wall.from.x(), wall.to.x()) + 2.0 * hw + r;
  const double lo_y = std::min(wall.from.y(), wall.to.y()) - 2.0 * hw - r;
  const double hi_y = std::max(wall.from.y(), wall.to.y()) + 2.0 * hw + r;
  const int ix0 = std::max(0, int(std::floor((lo_x - map.origin().x()) / r)));
  const int ix1 = std::min(map.sizeX() - 1, int(std::floor((hi_x - map.origin().x()) / r)));
  const int iy0 = std::max(0, int(std::floor((lo_y - map.origin().y()) / r)));
  const int iy1 = std::min(map.sizeY() - 1, int(std::floor((hi_y - map.origin().y()) / r)));
  const double half = 0.5 * r;
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const Eigen::Vector2d d = map.cellCenter(ix, iy) - centre;
      // cell axes (x, y) and wall axes (u, n)
      const double ex = half * (std::abs(u.x()) + std::abs(u.y()));
      const double ey = half * (std::abs(n.x()) + std::abs(n.y()));
      const bool sep_u = std::abs(d.dot(u)) >= hl + ex;
      const bool sep_n = std::abs(d.dot(n)) >= hw + ey;
      const double wx = hl * std::abs(u.x()) + hw * std::abs(n.x());
      const double wy = hl * std::abs(u.y()) + hw * std::abs(n.y());
      const bool sep_x = std::abs(d.x()) >= half + wx;
      const bool sep_y = std::abs(d.y()) >= half + wy;
      if (!(sep_u || sep_n || sep_x || sep_y)) cls[map.linear(ix, iy)] = float(TerrainClass::Obstacle);
    }
}

// Cell index range [lo, hi] whose centres may lie in [a, b] along one axis (clamped to the map).
std::pair<int, int> cellSpan(double a, double b, double origin, double r, int size) {
  const double lo = std::floor((a - origin) / r - 0.5) - 1.0;
  const double hi = std::ceil((b - origin) / r - 0.5) + 1.0;
  return {int(std::clamp(lo, 0.0, double(size - 1))), int(std::clamp(hi, -1.0, double(size - 1)))};
}

template <class F>
void forCellsIn(const EnvironmentMap& map, const Rect& area, F&& f) {
  const double r = map.resolution();
  const auto [x0, x1] = cellSpan(area.min.x(), area.max.x(), map.origin().x(), r, map.sizeX());
  const auto [y0, y1] = cellSpan(area.min.y(), area.max.y(), map.origin().y(), r, map.sizeY());
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      if (area.contains(map.cellCenter(ix, iy))) f(ix, iy);
}

std::string number(double v) {
  std::ostringstream ss;
  ss.precision(6);
  ss << v;
  return ss.str();
}

// Heights from the same heightfield the simulation uses; roughness is the local standard deviation of
// the heights over a disc about a footprint's size.
void fillRough(const EnvironmentMap& map, const WorldSpec& world, const RoughSpec& rough,
               std::vector<float>& elevation, std::vector<float>& roughness, std::vector<float>& slope,
               std::vector<float>& cls) {
  constexpr double kRoughnessRadius = 0.25;  // [m]
  const HeightGrid heights = makeRoughHeights(rough);
  forCellsIn(map, rough.area, [&](int ix, int iy) {
    const Eigen::Vector2d p = map.cellCenter(ix, iy);
    const int i = map.linear(ix, iy);
    elevation[i] = float(world.ground.height + heights.at(p.x(), p.y()));
    roughness[i] = float(heights.roughnessAt(p.x(), p.y(), kRoughnessRadius));
    slope[i] = float(std::atan(heights.slopeAt(p.x(), p.y())));
    cls[i] = float(TerrainClass::Rough);
  });
}

// A ramp's slab where its upper surface is above what the cell already holds (or the cell is water):
// its height and slope, class Ground, no roughness.
void fillRamp(const EnvironmentMap& map, const WorldSpec& world, const RampSpec& ramp,
              std::vector<float>& elevation, std::vector<float>& roughness, std::vector<float>& slope,
              std::vector<float>& cls) {
  const double base = rampBase(world, ramp);
  const RampSlab slab = rampSlab(ramp, base);
  // Bounding rectangle of the slab's footprint: the top face and the bank beyond the higher end.
  const RampFrame f = rampFrame(ramp);
  const double reach = slab.size.z() * std::sin(f.grade);
  Rect area{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()),
            Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};
  for (const Eigen::Vector3d& corner : rampCorners(ramp))
    for (double out : {0.0, reach}) {
      const Eigen::Vector2d p = corner.head<2>() + out * f.along;
      area.min = area.min.cwiseMin(p);
      area.max = area.max.cwiseMax(p);
    }
  forCellsIn(map, area, [&](int ix, int iy) {
    const auto surface = rampSurfaceAt(ramp, base, map.cellCenter(ix, iy));
    const int i = map.linear(ix, iy);
    if (!surface) return;
    const bool water = !std::isnan(cls[i]) && cls[i] == float(TerrainClass::Water);
    if (!(water || std::isnan(elevation[i]) || surface->height >= elevation[i])) return;
    elevation[i] = float(surface->height);
    slope[i] = float(surface->slope);
    roughness[i] = 0.0f;
    cls[i] = float(TerrainClass::Ground);
  });
}

}  // namespace

const char* terrainClassName(TerrainClass c) {
  switch (c) {
    case TerrainClass::Ground:
      return "ground";
    case TerrainClass::Rough:
      return "rough";
    case TerrainClass::Water:
      return "water";
    case TerrainClass::Obstacle:
      return "obstacle";
    case TerrainClass::OutOfBounds:
      return "out_of_bounds";
  }
  return "unknown";
}

std::optional<TerrainClass> terrainClassFromName(const std::string& name) {
  for (int i = 0; i < kTerrainClassCount; ++i)
    if (name == terrainClassName(TerrainClass(i))) return TerrainClass(i);
  return std::nullopt;
}

void requireCellBudget(const std::string& source, const std::string& field, double size_x, double size_y,
                       std::int64_t max_cells) {
  const std::string size = number(size_x) + " x " + number(size_y) + " cells";
  if (!(size_x >= 1.0 && size_y >= 1.0))
    throw core::InputError(source, field,
                           "the map would be " + size + ": it needs at least one cell each way");
  const double cells = size_x * size_y;
  if (!(cells <= double(max_cells)))
    throw core::InputError(source, field,
                           "the map would be " + size + " (" + number(cells) + "), more than the budget of " +
                               std::to_string(max_cells) + " cells (mloco plan --max-cells)");
}

void requireResolution(const std::string& source, const std::string& field, double resolution) {
  if (!(resolution >= limits::kMinResolution && resolution <= limits::kMaxResolution))
    throw core::InputError(source, field,
                           "resolution " + number(resolution) + " m is outside [" +
                               number(limits::kMinResolution) + ", " + number(limits::kMaxResolution) +
                               "] m");
}

EnvironmentMap::EnvironmentMap(double resolution, const Eigen::Vector2d& origin, int size_x, int size_y,
                               const std::string& source_name)
    : source(source_name), resolution_(resolution), origin_(origin), size_x_(size_x), size_y_(size_y) {
  requireResolution(source, "resolution", resolution);
  requireCellBudget(source, "size", size_x, size_y, limits::kMaxCellsLimit);
  const Eigen::Vector2d far = origin + Eigen::Vector2d(size_x, size_y) * resolution;
  if (!(origin.allFinite() && origin.cwiseAbs().maxCoeff() <= limits::kMaxCoordinate &&
        far.cwiseAbs().maxCoeff() <= limits::kMaxCoordinate))
    throw core::InputError(source, "origin",
                           "the map's corners must lie within +-" + number(limits::kMaxCoordinate) + " m");
}

Rect EnvironmentMap::bounds() const {
  return Rect{origin_, origin_ + Eigen::Vector2d(size_x_, size_y_) * resolution_};
}

std::vector<float>& EnvironmentMap::addLayer(const std::string& name, float fill, const StopFn& stop) {
  auto& l = layers_[name];
  if (!stop) {
    l.assign(std::size_t(cellCount()), fill);
    return l;
  }
  l.clear();
  l.reserve(std::size_t(cellCount()));
  const std::size_t chunk = std::size_t(64) * std::size_t(size_x_);
  while (l.size() < std::size_t(cellCount())) {
    pollStop(stop);
    l.insert(l.end(), std::min(chunk, std::size_t(cellCount()) - l.size()), fill);
  }
  return l;
}

const std::vector<float>& EnvironmentMap::layer(const std::string& name) const {
  auto it = layers_.find(name);
  if (it == layers_.end()) throw core::InputError(source, "layers." + name, "no such layer");
  return it->second;
}

std::vector<float>& EnvironmentMap::layer(const std::string& name) {
  auto it = layers_.find(name);
  if (it == layers_.end()) throw core::InputError(source, "layers." + name, "no such layer");
  return it->second;
}

std::vector<std::string> EnvironmentMap::layerNames() const {
  std::vector<std::string> out;
  for (const auto& kv : layers_) out.push_back(kv.first);
  return out;
}

TerrainClass EnvironmentMap::terrainClass(int ix, int iy, bool* known) const {
  if (known) *known = true;
  if (!inside(ix, iy)) return TerrainClass::OutOfBounds;
  const int i = linear(ix, iy);
  const float c = layer(layers::kTerrainClass)[i];
  const float e = layer(layers::kElevation)[i];
  if (std::isnan(c) || std::isnan(e)) {
    if (known) *known = false;
    return std::isnan(c) ? TerrainClass::OutOfBounds : TerrainClass(int(c));
  }
  return TerrainClass(int(c));
}

std::vector<std::int8_t> EnvironmentMap::classCodes() const {
  const auto& cls = layer(layers::kTerrainClass);
  const auto& elevation = layer(layers::kElevation);
  std::vector<std::int8_t> out(cls.size());
  for (std::size_t i = 0; i < cls.size(); ++i)
    out[i] = std::isnan(cls[i]) || std::isnan(elevation[i]) ? std::int8_t(-1) : std::int8_t(cls[i]);
  return out;
}

void EnvironmentMap::updateClearance(const StopFn& stop) {
  const std::vector<std::int8_t> codes = classCodes();
  std::vector<bool> blocked(codes.size(), false);
  for (std::size_t i = 0; i < codes.size(); ++i)
    blocked[i] =
        codes[i] < 0 || codes[i] == int(TerrainClass::Obstacle) || codes[i] == int(TerrainClass::OutOfBounds);
  std::vector<float> d = distanceTransform(blocked, size_x_, size_y_, true, stop);
  const float shift = float(0.5 * std::sqrt(2.0));
  for (auto& v : d) v = std::max(0.0f, (v - shift) * float(resolution_));
  layers_[layers::kClearance] = std::move(d);
}

void EnvironmentMap::validate() const {
  for (const char* required : {layers::kElevation, layers::kTerrainClass})
    if (!hasLayer(required)) throw core::InputError(source, std::string("layers.") + required, "missing");
  for (const auto& kv : layers_) {
    const bool any_known =
        std::any_of(kv.second.begin(), kv.second.end(), [](float v) { return !std::isnan(v); });
    if (!any_known)
      throw core::InputError(source, "layers." + kv.first,
                             "every cell is unknown (NaN): the layer holds no data");
  }
  for (float c : layer(layers::kTerrainClass))
    if (!std::isnan(c) && (c < 0.0f || c >= float(kTerrainClassCount) || c != std::floor(c)))
      throw core::InputError(source, "layers.terrain_class",
                             "value " + std::to_string(c) + " is not a terrain class code (0..4)");
}

std::vector<float> distanceTransform(const std::vector<bool>& blocked, int size_x, int size_y,
                                     bool edge_blocked, const StopFn& stop) {
  // Pad by one cell so that the map edge acts as a blocked border when asked.
  const int pad = edge_blocked ? 1 : 0;
  const int wx = size_x + 2 * pad;
  const int wy = size_y + 2 * pad;
  std::vector<float> grid(std::size_t(wx) * wy, kInf);
  for (int iy = 0; iy < wy; ++iy)
    for (int ix = 0; ix < wx; ++ix) {
      const int x = ix - pad;
      const int y = iy - pad;
      const bool b =
          (x < 0 || y < 0 || x >= size_x || y >= size_y) ? true : bool(blocked[std::size_t(y) * size_x + x]);
      if (b) grid[std::size_t(iy) * wx + ix] = 0.0f;
    }
  columnPass(grid, wx, wy, stop);
  std::vector<float> f(wx), d(wx), z(wx + 1);
  std::vector<int> v(wx);
  for (int iy = 0; iy < wy; ++iy) {
    if ((iy & 63) == 0) pollStop(stop);
    for (int ix = 0; ix < wx; ++ix) f[ix] = grid[std::size_t(iy) * wx + ix];
    transform1d(f, d, v, z);
    for (int ix = 0; ix < wx; ++ix) grid[std::size_t(iy) * wx + ix] = d[ix];
  }
  std::vector<float> out(std::size_t(size_x) * size_y);
  for (int y = 0; y < size_y; ++y)
    for (int x = 0; x < size_x; ++x)
      out[std::size_t(y) * size_x + x] = std::sqrt(grid[std::size_t(y + pad) * wx + (x + pad)]);
  return out;
}

EnvironmentMap EnvironmentMap::fromWorld(const WorldSpec& world, double resolution, std::int64_t max_cells,
                                         const StopFn& stop) {
  const std::string source = world.source.empty() ? world.name : world.source;
  requireResolution(source, "resolution", resolution);
  const Eigen::Vector2d extent = world.bounds.max - world.bounds.min;
  const bool finite = world.bounds.min.allFinite() && world.bounds.max.allFinite();
  if (!(finite && std::max(world.bounds.min.cwiseAbs().maxCoeff(), world.bounds.max.cwiseAbs().maxCoeff()) <=
                      limits::kMaxCoordinate))
    throw core::InputError(source, "bounds", "must lie within +-" + number(limits::kMaxCoordinate) + " m");
  if (!(extent.x() > 0.0 && extent.y() > 0.0))
    throw core::InputError(source, "bounds", "the world has zero extent: max must exceed min in x and y");
  const double nx = std::max(1.0, std::ceil(extent.x() / resolution - 1e-9));
  const double ny = std::max(1.0, std::ceil(extent.y() / resolution - 1e-9));
  requireCellBudget(source, "bounds", nx, ny, max_cells);
  EnvironmentMap map(resolution, world.bounds.min, int(nx), int(ny), source);
  const float ground = world.ground.enabled ? float(world.ground.height) : kNaN;
  auto& elevation = map.addLayer(layers::kElevation, ground, stop);
  auto& roughness = map.addLayer(layers::kRoughness, world.ground.enabled ? 0.0f : kNaN, stop);
  auto& slope = map.addLayer(layers::kSlope, world.ground.enabled ? 0.0f : kNaN, stop);
  auto& cls =
      map.addLayer(layers::kTerrainClass,
                   world.ground.enabled ? float(TerrainClass::Ground) : float(TerrainClass::Water), stop);
  pollStop(stop);
  for (const auto& patch : world.patches)
    forCellsIn(map, patch.area, [&](int ix, int iy) {
      const int i = map.linear(ix, iy);
      elevation[i] = float(patch.top);
      roughness[i] = 0.0f;
      slope[i] = 0.0f;
      cls[i] = float(TerrainClass::Ground);
    });
  for (const auto& rough : world.rough) {
    pollStop(stop);
    fillRough(map, world, rough, elevation, roughness, slope, cls);
  }
  pollStop(stop);
  for (const auto& water : world.water)
    forCellsIn(map, water.area, [&](int ix, int iy) {
      const int i = map.linear(ix, iy);
      elevation[i] = float(world.ground.height - water.depth);
      roughness[i] = 0.0f;
      slope[i] = 0.0f;
      cls[i] = float(TerrainClass::Water);
    });
  for (const auto& ramp : world.ramps) {
    pollStop(stop);
    fillRamp(map, world, ramp, elevation, roughness, slope, cls);
  }
  pollStop(stop);
  for (const auto& wall : world.walls) rasteriseWall(map, wall, cls);
  map.walls_ = world.walls;
  map.branches_ = world.branches;
  map.updateClearance(stop);
  return map;
}

double horizontalDistanceToBranch(const BranchSpec& branch, const Eigen::Vector2d& p) {
  const Eigen::Vector2d c = branch.center.head<2>();
  Eigen::Vector2d dir = branch.direction.head<2>() * (0.5 * branch.length);
  const Eigen::Vector2d a = c - dir;
  const Eigen::Vector2d b = c + dir;
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

BranchNetwork BranchNetwork::build(const EnvironmentMap& map, double reach, double grasp_min,
                                   double grasp_max, double spacing, double max_radius) {
  BranchNetwork net;
  const auto& branches = map.branches();
  double total = 0.0;
  for (const auto& br : branches) total += std::max(1.0, std::floor(br.length / spacing) + 1.0);
  if (!(total <= double(limits::kMaxGraspPoints)))
    throw core::InputError(map.source, "branches",
                           "the branches would hold " + number(total) + " grasp points (one every " +
                               number(spacing) + " m), more than the limit of " +
                               std::to_string(limits::kMaxGraspPoints));
  std::vector<std::pair<int, int>> range;  // first, count of each branch's points
  for (int b = 0; b < int(branches.size()); ++b) {
    const auto& br = branches[b];
    const Eigen::Vector3d dir = br.direction.normalized();
    const int n = br.radius > max_radius ? 0 : std::max(1, int(std::floor(br.length / spacing)) + 1);
    range.emplace_back(int(net.points.size()), n);
    for (int k = 0; k < n; ++k) {
      const double s = n == 1 ? 0.0 : -0.5 * br.length + br.length * k / (n - 1);
      GraspPoint g;
      g.branch = b;
      g.position = br.center + dir * s;
      g.height_above_ground = std::numeric_limits<double>::quiet_NaN();
      if (auto cell = map.cellAt(g.position.head<2>())) {
        const float e = map.at(layers::kElevation, cell->x(), cell->y());
        if (!std::isnan(e)) {
          g.height_above_ground = g.position.z() - e;
          g.from_ground = g.height_above_ground >= grasp_min && g.height_above_ground <= grasp_max;
        }
      }
      net.points.push_back(g);
    }
  }
  // Links in a fixed order: per branch its neighbour links, then those to later branches (by branch,
  // then point). Candidates across branches come from a hash grid of reach-sized cells.
  using Key = std::tuple<int, int, int, int, int>;  // branch a, cross?, branch b, point i, point j
  std::vector<Key> keys;
  for (int b = 0; b < int(range.size()); ++b)
    for (int k = 0; k + 1 < range[b].second; ++k)
      keys.emplace_back(b, 0, b, range[b].first + k, range[b].first + k + 1);
  const double cell = std::max(reach, 1e-6);
  auto key2 = [&](const Eigen::Vector3d& p, int dx, int dy) {
    return (std::int64_t(std::floor(p.x() / cell)) + dx) * 73856093LL ^
           (std::int64_t(std::floor(p.y() / cell)) + dy);
  };
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  for (int i = 0; i < int(net.points.size()); ++i) grid[key2(net.points[i].position, 0, 0)].push_back(i);
  for (int i = 0; i < int(net.points.size()); ++i)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find(key2(net.points[i].position, dx, dy));
        if (it == grid.end()) continue;
        for (int j : it->second) {
          const int bi = net.points[i].branch;
          const int bj = net.points[j].branch;
          if (bj <= bi || (net.points[i].position - net.points[j].position).norm() > reach) continue;
          keys.emplace_back(bi, 1, bj, i, j);
        }
      }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  net.links_from.assign(net.points.size(), {});
  for (const auto& key : keys) {
    const int i = std::get<3>(key);
    const int j = std::get<4>(key);
    const double d = (net.points[i].position - net.points[j].position).norm();
    net.links_from[i].push_back(int(net.links.size()));
    net.links.push_back({i, j, d});
    net.links_from[j].push_back(int(net.links.size()));
    net.links.push_back({j, i, d});
  }
  return net;
}

}  // namespace mloco::world
