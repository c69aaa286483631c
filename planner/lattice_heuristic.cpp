#include "planner/lattice_heuristic.hpp"

#include <algorithm>
#include <cmath>

namespace mloco::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr std::uint16_t kNoStep = 0xffff;
constexpr std::size_t kAhead = 16;  // prefetch distance in a bucket
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
// The backward search goes on until its frontier is this fraction beyond the start's cost-to-go, so
// that the forward A*, which ends at the lattice optimum a little above the relaxed one, meets settled
// values only.
constexpr double kFrontierMargin = 0.03;

// The largest float not above x: distances stored as floats stay lower bounds.
float roundDown(double x) {
  const float f = float(x);
  return double(f) > x ? std::nextafter(f, -kInfF) : f;
}

double headingOf(const Eigen::Vector2d& d) {
  return d.norm() > 1e-12 ? std::atan2(d.y(), d.x()) : 0.0;
}

// Headings a lattice move along `d` may have: its direction, or any of the eight without one.
std::vector<double> headingsOf(const Eigen::Vector2d& d) {
  if (d.norm() > 1e-12) return {std::atan2(d.y(), d.x())};
  std::vector<double> all;
  for (int k = 0; k < 8; ++k) all.push_back(k * M_PI / 4);
  return all;
}

}  // namespace

std::vector<std::uint16_t> latticeSteps(const ValidityChecker& checker, const std::vector<int>& ground_modes,
                                        const StopFn& stop) {
  const auto& map = checker.map();
  const int cells = map.cellCount();
  const double r = map.resolution();
  const auto& elevation = map.layer(world::layers::kElevation);
  std::vector<std::uint16_t> steps(std::size_t(ground_modes.size()) * cells, 0);
  std::vector<std::uint8_t> open_cell(cells, 0);  // clearance proves the footprint free at and around it
  for (int gi = 0; gi < int(ground_modes.size()); ++gi) {
    const int m = ground_modes[gi];
    // Every step midpoint lies within half a cell diagonal of the cell centre.
    const double roomy = checker.modes().modes[m].footprint.circumRadius() + 0.5 * M_SQRT2 * r;
    std::uint16_t* s = steps.data() + std::size_t(gi) * cells;
    // The footprint at the cell centre at heading h, and midway along the step in direction d.
    std::vector<CellStencil> at_centre, midway;
    for (int h = 0; h < 4; ++h) {
      at_centre.push_back(checker.stencil(m, Eigen::Vector2d::Zero(), h * M_PI / 4));
      midway.push_back(checker.stencil(m, 0.5 * r * Eigen::Vector2d(kDx[h], kDy[h]), h * M_PI / 4));
    }
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      pollStop(stop);
      for (int ix = 0; ix < map.sizeX(); ++ix) {
        const int c = map.linear(ix, iy);
        if (!checker.cellPassable(m, ix, iy)) continue;
        open_cell[c] = checker.clearance(ix, iy) >= roomy;
        if (open_cell[c]) {
          s[c] = 0xf00u;
          continue;
        }
        for (int h = 0; h < 4; ++h)
          if (!checker.stencilCollides(at_centre[h], ix, iy)) s[c] |= std::uint16_t(1u << (8 + h));
      }
    }
    // Each undirected step once, from the cell to its east, north-east, north and north-west neighbour.
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      pollStop(stop);
      for (int ix = 0; ix < map.sizeX(); ++ix) {
        const int c = map.linear(ix, iy);
        for (int d = 0; d < 4; ++d) {
          const int nx = ix + kDx[d];
          const int ny = iy + kDy[d];
          if (!map.inside(nx, ny)) continue;
          const int n = map.linear(nx, ny);
          const unsigned head = 1u << (8 + d);
          if (!(s[c] & head) || !(s[n] & head)) continue;
          if (std::abs(elevation[n] - elevation[c]) > checker.modes().modes[m].max_step) continue;
          if ((d & 1) && (!checker.cellPassable(m, nx, iy) || !checker.cellPassable(m, ix, ny))) continue;
          if (!open_cell[c] && !open_cell[n] && checker.stencilCollides(midway[d], ix, iy)) continue;
          s[c] |= std::uint16_t(1u << d);
          s[n] |= std::uint16_t(1u << (d + 4));
        }
      }
    }
  }
  return steps;
}

LatticeHeuristic::LatticeHeuristic(const ValidityChecker& checker, const std::vector<int>& ground_modes,
                                   const std::vector<std::uint16_t>& steps, const StopFn& stop) {
  const auto& map = checker.map();
  const auto& modes = checker.modes().modes;
  cells_ = map.cellCount();
  size_x_ = map.sizeX();
  const double r = map.resolution();

  MapTable<float> inv(std::size_t(ground_modes.size()) * cells_, 0.0f);  // as the lattice holds 1/speed
  for (int gi = 0; gi < int(ground_modes.size()); ++gi)
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      pollStop(stop);
      for (int ix = 0; ix < map.sizeX(); ++ix) {
        const double v = checker.speedAt(ground_modes[gi], ix, iy);
        inv[std::size_t(gi) * cells_ + map.linear(ix, iy)] = v > 0.0 ? float(1.0 / v) : 0.0f;
      }
    }
  const double half_step[2] = {0.5 * r, 0.5 * (r * M_SQRT2)};  // as the lattice charges
  const int modes_n = int(ground_modes.size());
  // The cost of the step from cell c to neighbour k in ground mode slot gi, if the lattice has it.
  auto stepCost = [&](int gi, int c, int k) {
    const std::size_t base = std::size_t(gi) * cells_;
    return half_step[k & 1] * (inv[base + c] + inv[base + c + kDy[k] * size_x_ + kDx[k]]);
  };
  double cheapest = kInf;  // first pass: the cheapest step, which sets the units
  for (int gi = 0; gi < modes_n; ++gi)
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      pollStop(stop);
      for (int c = iy * size_x_; c < (iy + 1) * size_x_; ++c) {
        const unsigned bits = steps[std::size_t(gi) * cells_ + c] & 0xffu;
        for (int k = 0; k < 8; ++k)
          if (bits & (1u << k)) cheapest = std::min(cheapest, stepCost(gi, c, k));
      }
    }
  // Step costs in units of 1/4096 of the cheapest step, rounded down (and capped) so that they stay
  // lower bounds: 16 bits a step keep the table small enough to stream, at 0.03% loss on a cheap step.
  bucket_ = std::isfinite(cheapest) ? cheapest : 1.0;
  inv_bucket_ = 1.0 / bucket_;
  step_unit_ = bucket_ / 4096.0;
  step_cost_.assign(std::size_t(cells_) * 8, kNoStep);
  double longest = 0.0;  // dearest relaxed edge [s]: sizes the bucket ring
  for (int iy = 0; iy < map.sizeY(); ++iy) {
    pollStop(stop);
    for (int c = iy * size_x_; c < (iy + 1) * size_x_; ++c) {
      float best[8] = {kInfF, kInfF, kInfF, kInfF, kInfF, kInfF, kInfF, kInfF};  // over the modes
      unsigned any = 0;
      for (int gi = 0; gi < modes_n; ++gi) {
        const unsigned bits = steps[std::size_t(gi) * cells_ + c] & 0xffu;
        any |= bits;
        for (int k = 0; k < 8; ++k)
          if (bits & (1u << k)) best[k] = std::min(best[k], float(stepCost(gi, c, k)));
      }
      if (!any) continue;
      for (int k = 0; k < 8; ++k) {
        if (best[k] == kInfF) continue;
        // float(cost) may lie above cost by half an ulp: one unit down covers it.
        const double units = std::floor(double(best[k]) / step_unit_) - 1.0;
        std::uint16_t& out = step_cost_[std::size_t(c) * 8 + k];
        out = std::uint16_t(std::clamp(units, 0.0, double(kNoStep - 1)));
        longest = std::max(longest, out * step_unit_);
      }
    }
  }

  std::vector<int> branch_modes;
  for (int m = 0; m < int(modes.size()); ++m)
    if (modes[m].kind == ModeModel::Kind::Branch) branch_modes.push_back(m);
  has_grasp_.assign(cells_, 0);
  for (int bi = 0; bi < int(branch_modes.size()); ++bi) {
    const int bm = branch_modes[bi];
    const auto& net = checker.network(bm);
    grasp_base_.push_back(int(grasp_cell_.size()));
    for (int k = 0; k < int(net.points.size()); ++k) {
      const Eigen::Vector2d p = net.points[k].position.head<2>();
      const int node = cells_ + int(grasp_cell_.size());
      // The lattice's edges from, to and along the branches, tested as the lattice tests them: the
      // heading of a move follows its direction, and where there is none any heading may arrive.
      std::vector<std::pair<int, double>> links;
      for (int li : net.links_from[k]) {
        const int q = net.links[li].to;
        const Eigen::Vector2d pq = net.points[q].position.head<2>();
        const double yaw = headingOf(pq - p);
        const PlanState a{p.x(), p.y(), yaw, bm};
        const PlanState b{pq.x(), pq.y(), yaw, bm};
        if (!checker.motionValid(a, b)) continue;
        links.emplace_back(cells_ + grasp_base_[bi] + q, checker.motionCost(a, b));
        longest = std::max(longest, links.back().second);
      }
      grasp_links_.push_back(std::move(links));
      double on = kInf;
      double off = kInf;
      int cell = -1;
      if (net.points[k].from_ground)
        if (auto c = map.cellAt(p)) cell = map.linear(c->x(), c->y());
      if (cell >= 0) {
        const Eigen::Vector2d centre = map.cellCenter(cell % size_x_, cell / size_x_);
        for (int m : ground_modes) {
          for (double yaw : headingsOf(p - centre)) {
            const PlanState sc{centre.x(), centre.y(), yaw, m};
            const PlanState sg{p.x(), p.y(), yaw, m};
            const PlanState sb{p.x(), p.y(), yaw, bm};
            if (checker.motionValid(sc, sg) && checker.motionValid(sg, sb))
              on = std::min(on, checker.motionCost(sc, sg) + checker.motionCost(sg, sb));
          }
          for (double yaw : headingsOf(centre - p)) {
            const PlanState sb{p.x(), p.y(), yaw, bm};
            const PlanState sg{p.x(), p.y(), yaw, m};
            const PlanState sc{centre.x(), centre.y(), yaw, m};
            if (checker.motionValid(sb, sg) && checker.motionValid(sg, sc))
              off = std::min(off, checker.motionCost(sb, sg) + checker.motionCost(sg, sc));
          }
        }
      }
      grasp_cell_.push_back(std::isfinite(on) ? cell : -1);
      on_cost_.push_back(on);
      off_cost_.push_back(off);
      if (std::isfinite(on)) longest = std::max(longest, on);
      if (std::isfinite(off)) {
        longest = std::max(longest, off);
        has_grasp_[cell] = 1;
        cell_grasps_.emplace_back(cell, node);
      }
    }
  }
  std::sort(cell_grasps_.begin(), cell_grasps_.end());
  // A push lands less than `longest` beyond the bucket being processed, so this ring never wraps onto it.
  buckets_.resize(std::size_t(std::ceil(longest / bucket_)) + 3);
  dist_.assign(std::size_t(cells_) + grasp_cell_.size(), kInfF);
}

bool LatticeHeuristic::compute(int goal_cell, int start_cell, const std::function<bool()>& stop) {
  // Dijkstra with buckets one cheapest cell step wide: a cell step from a node in bucket b lands in a
  // later bucket, so the order within a bucket does not matter; cheaper edges (short branch links,
  // quick transitions) may land in the bucket being processed, which is then worked until nothing in it
  // improves (label correcting). Sums are rounded down to float, so every value stays a lower bound
  // and the result stays consistent.
  std::fill(dist_.begin(), dist_.end(), kInfF);
  for (auto& b : buckets_) b.clear();
  frontier_ = kInfF;
  settled_ = 0;
  std::size_t pending = 0;
  const std::size_t ring = buckets_.size();
  auto relax = [&](int node, double d) {
    const float f = roundDown(d);
    if (f < dist_[node]) {
      dist_[node] = f;
      buckets_[std::size_t(double(f) * inv_bucket_) % ring].emplace_back(f, node);
      ++pending;
    }
  };
  relax(goal_cell, 0.0);
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDy[k] * size_x_ + kDx[k];
  for (std::size_t b = 0; pending > 0; ++b) {
    auto& bucket = buckets_[b % ring];
    while (!bucket.empty()) {
      const auto [d, y] = bucket.back();
      bucket.pop_back();
      --pending;
      if (bucket.size() > kAhead) {
        // The order within a bucket is spatially scattered: fetch a later node's table row early.
        const int z = bucket[bucket.size() - kAhead].second;
        if (z < cells_) {
          __builtin_prefetch(&step_cost_[std::size_t(z) * 8]);
          __builtin_prefetch(&dist_[z]);
          __builtin_prefetch(&dist_[std::max(0, z - size_x_)]);
          __builtin_prefetch(&dist_[std::min(cells_ - 1, z + size_x_)]);
        }
      }
      if (d != dist_[y]) continue;  // superseded by a later push
      if ((++settled_ & 1023u) == 0 && stop()) return false;
      if (y < cells_) {
        // Steps are symmetric: y -> neighbour k exists iff neighbour k -> y does, at the same cost.
        const std::uint16_t* cost = &step_cost_[std::size_t(y) * 8];
        for (int k = 0; k < 8; ++k)
          if (cost[k] != kNoStep) relax(y + offset[k], double(d) + cost[k] * step_unit_);
        if (has_grasp_[y]) {
          auto it = std::lower_bound(cell_grasps_.begin(), cell_grasps_.end(), std::make_pair(y, 0));
          for (; it != cell_grasps_.end() && it->first == y; ++it)
            relax(it->second, double(d) + off_cost_[it->second - cells_]);
        }
      } else {
        const int g = y - cells_;
        for (const auto& [x, t] : grasp_links_[g]) relax(x, double(d) + t);
        if (grasp_cell_[g] >= 0) relax(grasp_cell_[g], double(d) + on_cost_[g]);
      }
    }
    // Every node still unsettled lies at least this far (one bucket short, against rounding).
    const float bound = float(double(b) * bucket_);
    if (dist_[start_cell] < bound && bound >= (1.0 + kFrontierMargin) * dist_[start_cell]) {
      frontier_ = bound;
      return true;
    }
  }
  return true;
}

}  // namespace mloco::planner
