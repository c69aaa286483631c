#include "planner/narrow_openings.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace mloco::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr double kEps = 1e-9;

// A wall's box in the ground plane: centre, unit axis u, normal n, half length and half width.
struct Box2 {
  Eigen::Vector2d c, u, n;
  double hl = 0.0, hw = 0.0;
  std::array<Eigen::Vector2d, 4> corners() const {
    return {c + hl * u + hw * n, c - hl * u + hw * n, c - hl * u - hw * n, c + hl * u - hw * n};
  }
  // Half extent along the unit direction d.
  double extent(const Eigen::Vector2d& d) const { return hl * std::abs(u.dot(d)) + hw * std::abs(n.dot(d)); }
};

Box2 wallBox(const world::WallSpec& w) {
  const Eigen::Vector2d axis = w.to - w.from;
  const double len = axis.norm();
  Box2 b;
  b.c = 0.5 * (w.from + w.to);
  b.u = len > 0.0 ? Eigen::Vector2d(axis / len) : Eigen::Vector2d(1.0, 0.0);
  b.n = Eigen::Vector2d(-b.u.y(), b.u.x());
  b.hl = 0.5 * w.boxLength();
  b.hw = 0.5 * w.thickness;
  return b;
}

bool overlap(const Box2& a, const Box2& b) {
  for (const Eigen::Vector2d& d : {a.u, a.n, b.u, b.n})
    if (std::abs((b.c - a.c).dot(d)) >= a.extent(d) + b.extent(d)) return false;
  return true;
}

Eigen::Vector2d closestOnSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// The closest points of two disjoint boxes (a corner of one and a point on an edge of the other).
struct Gap {
  double distance = kInf;
  Eigen::Vector2d a{0.0, 0.0}, b{0.0, 0.0};
};

Gap boxGap(const Box2& a, const Box2& b) {
  Gap g;
  const auto ca = a.corners();
  const auto cb = b.corners();
  for (int side = 0; side < 2; ++side) {
    const auto& from = side == 0 ? ca : cb;
    const auto& edges = side == 0 ? cb : ca;
    for (const Eigen::Vector2d& p : from)
      for (int e = 0; e < 4; ++e) {
        const Eigen::Vector2d q = closestOnSegment(p, edges[e], edges[(e + 1) % 4]);
        const double d = (p - q).norm();
        if (d < g.distance) {
          g.distance = d;
          g.a = side == 0 ? p : q;
          g.b = side == 0 ? q : p;
        }
      }
  }
  return g;
}

// Interval of the projections of a box's corners on the unit direction t, relative to point m.
std::pair<double, double> span(const Box2& b, const Eigen::Vector2d& m, const Eigen::Vector2d& t) {
  const double c = (b.c - m).dot(t);
  const double e = b.extent(t);
  return {c - e, c + e};
}

struct Opening {
  Eigen::Vector2d middle, across, along;  // midpoint of the gap, unit gap direction, unit middle line
  double lo = 0.0, hi = 0.0;              // stretch of the middle line to move nodes onto [m from middle]
};

// The narrow openings between the map's walls.
std::vector<Opening> openings(const ValidityChecker& checker, const std::vector<int>& ground_modes) {
  const double r = checker.map().resolution();
  double reach = 0.0;
  std::vector<double> widths;
  double widest = 0.0;
  for (int m : ground_modes) {
    widths.push_back(2.0 * checker.footprint(m).halfWidth());
    widest = std::max(widest, widths.back());
    reach = std::max(reach, checker.footprint(m).circumRadius());
  }
  const auto narrow = [&](double gap) {
    for (double w : widths)
      if (gap >= w && gap < w + M_SQRT2 * r) return true;
    return false;
  };
  std::vector<Box2> boxes;
  for (const auto& w : checker.map().walls()) boxes.push_back(wallBox(w));
  std::vector<Opening> out;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      const Box2& a = boxes[i];
      const Box2& b = boxes[j];
      const Eigen::Vector2d d = b.c - a.c;
      const Eigen::Vector2d ex(1.0, 0.0), ey(0.0, 1.0);
      // Bounding boxes farther apart than the widest passage: no narrow opening between them.
      if (std::max(std::abs(d.x()) - a.extent(ex) - b.extent(ex),
                   std::abs(d.y()) - a.extent(ey) - b.extent(ey)) > widest + M_SQRT2 * r)
        continue;
      if (overlap(a, b)) continue;
      const Gap g = boxGap(a, b);
      if (!(g.distance > kEps) || !narrow(g.distance)) continue;
      Opening o;
      o.middle = 0.5 * (g.a + g.b);
      o.across = (g.b - g.a) / g.distance;
      o.along = Eigen::Vector2d(-o.across.y(), o.across.x());
      const auto sa = span(a, o.middle, o.along);
      const auto sb = span(b, o.middle, o.along);
      o.lo = std::min(0.0, std::max(sa.first, sb.first)) - reach - r;
      o.hi = std::max(0.0, std::min(sa.second, sb.second)) + reach + r;
      out.push_back(o);
    }
  return out;
}

// Moves the nodes of the cells along opening o's middle line into `moved` (cell -> point; the nearer
// line wins where openings share a cell).
void moveAlong(const world::EnvironmentMap& map, const Opening& o,
               std::map<int, std::pair<double, Eigen::Vector2d>>& moved) {
  const double r = map.resolution();
  const Eigen::Vector2d p0 = o.middle + o.lo * o.along;
  const Eigen::Vector2d p1 = o.middle + o.hi * o.along;
  const Eigen::Vector2d lo = p0.cwiseMin(p1) - Eigen::Vector2d::Constant(r);
  const Eigen::Vector2d hi = p0.cwiseMax(p1) + Eigen::Vector2d::Constant(r);
  const Eigen::Vector2d org = map.origin();
  const int x0 = std::max(0, int(std::floor((lo.x() - org.x()) / r)));
  const int x1 = std::min(map.sizeX() - 1, int(std::floor((hi.x() - org.x()) / r)));
  const int y0 = std::max(0, int(std::floor((lo.y() - org.y()) / r)));
  const int y1 = std::min(map.sizeY() - 1, int(std::floor((hi.y() - org.y()) / r)));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const Eigen::Vector2d c = map.cellCenter(ix, iy);
      const double e = (c - o.middle).dot(o.across);
      const double s = (c - o.middle).dot(o.along);
      if (std::abs(e) > 0.5 * r + kEps || s < o.lo || s > o.hi) continue;
      const Eigen::Vector2d p = c - e * o.across;
      if ((p - c).cwiseAbs().maxCoeff() > 0.5 * r + kEps) continue;  // off the cell's square
      const int cell = map.linear(ix, iy);
      auto it = moved.find(cell);
      if (it == moved.end() || std::abs(e) < it->second.first) moved[cell] = {std::abs(e), p};
    }
}

}  // namespace

std::vector<MovedNode> narrowOpeningNodes(const ValidityChecker& checker,
                                          const std::vector<int>& ground_modes,
                                          const std::vector<std::uint16_t>& steps) {
  const auto& map = checker.map();
  std::map<int, std::pair<double, Eigen::Vector2d>> moved;
  for (const Opening& o : openings(checker, ground_modes)) moveAlong(map, o, moved);
  std::vector<MovedNode> out;
  const int cells = map.cellCount();
  for (const auto& [cell, entry] : moved) {
    const Eigen::Vector2d p = entry.second;
    bool keeps = true;  // every heading free on the centre stays free on the moved point
    for (int gi = 0; gi < int(ground_modes.size()) && keeps; ++gi)
      for (int h = 0; h < 4 && keeps; ++h)
        if (steps[std::size_t(gi) * cells + cell] & (1u << (8 + h)))
          keeps = checker.isValid({p.x(), p.y(), h * M_PI / 4, ground_modes[gi]});
    if (keeps) out.push_back({cell, p});
  }
  return out;  // std::map keeps them sorted by cell
}

void retestMovedSteps(const ValidityChecker& checker, const std::vector<int>& ground_modes,
                      const std::vector<MovedNode>& moved, std::vector<std::uint16_t>& steps) {
  if (moved.empty()) return;
  const auto& map = checker.map();
  const int cells = map.cellCount();
  const auto pointOf = [&](int cell) {
    const auto it = std::lower_bound(moved.begin(), moved.end(), cell,
                                     [](const MovedNode& n, int c) { return n.cell < c; });
    if (it != moved.end() && it->cell == cell) return it->point;
    return map.cellCenter(cell % map.sizeX(), cell / map.sizeX());
  };
  for (int gi = 0; gi < int(ground_modes.size()); ++gi) {
    const int m = ground_modes[gi];
    std::uint16_t* s = steps.data() + std::size_t(gi) * cells;
    for (const MovedNode& node : moved) {
      const int ix = node.cell % map.sizeX();
      const int iy = node.cell / map.sizeX();
      const Eigen::Vector2d& p = node.point;
      const bool here = checker.cellPassable(m, ix, iy);
      s[node.cell] = 0;
      for (int h = 0; h < 4; ++h)
        if (here && checker.isValid({p.x(), p.y(), h * M_PI / 4, m}))
          s[node.cell] |= std::uint16_t(1u << (8 + h));
      for (int d = 0; d < 8; ++d) {
        const int nx = ix + kDx[d];
        const int ny = iy + kDy[d];
        if (!map.inside(nx, ny)) continue;
        const int n = map.linear(nx, ny);
        const unsigned back = 1u << ((d + 4) % 8);
        s[n] = std::uint16_t(s[n] & ~back);
        if (!here || !checker.cellPassable(m, nx, ny)) continue;
        if ((d & 1) && (!checker.cellPassable(m, nx, iy) || !checker.cellPassable(m, ix, ny))) continue;
        const Eigen::Vector2d q = pointOf(n);
        const double yaw = std::atan2(q.y() - p.y(), q.x() - p.x());
        if (!checker.motionValid({p.x(), p.y(), yaw, m}, {q.x(), q.y(), yaw, m})) continue;
        s[node.cell] |= std::uint16_t(1u << d);
        s[n] |= std::uint16_t(back);
      }
    }
  }
}

}  // namespace mloco::planner
