// Statistical test against an exact oracle: Dijkstra over cell x heading (8) x mode, plus the grasp
// points, where every edge is a motion the ValidityChecker accepts (turns of 45 degrees on the spot,
// straight moves along the heading, mode changes in place, branch-to-branch swings). It shares only
// the map and the mode models with the planner, not its lattice or its edge tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>

#include "planner/route_planner.hpp"

namespace mloco::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double oracle(const ValidityChecker& ck, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const auto& map = ck.map();
  const int nm = int(ck.modes().modes.size());
  const int cells = map.cellCount();
  // Node ids: ground (cell, heading, mode); branch points after them (heading-free).
  std::vector<int> branch_base(nm, -1);
  int n = cells * 8 * nm;
  for (int m = 0; m < nm; ++m)
    if (ck.modes().modes[m].kind == ModeModel::Kind::Branch) {
      branch_base[m] = n;
      n += int(ck.network(m).points.size());
    }
  const int goal = n;
  auto stateOf = [&](int id) -> PlanState {
    for (int m = 0; m < nm; ++m)
      if (branch_base[m] >= 0 && id >= branch_base[m] &&
          id < branch_base[m] + int(ck.network(m).points.size())) {
        const auto& p = ck.network(m).points[id - branch_base[m]].position;
        return {p.x(), p.y(), 0.0, m};
      }
    const int m = id / (cells * 8);
    const int h = (id / cells) % 8;
    const int c = id % cells;
    const Eigen::Vector2d p = map.cellCenter(c % map.sizeX(), c / map.sizeX());
    return {p.x(), p.y(), h * M_PI / 4, m};
  };
  auto groundId = [&](int c, int h, int m) { return (m * 8 + h) * cells + c; };
  std::vector<double> g(n + 1, kInf);
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> open;
  auto relax = [&](int v, double cost) {
    if (cost < g[v]) {
      g[v] = cost;
      open.emplace(cost, v);
    }
  };
  const auto cs = map.cellAt(from);
  const auto cg = map.cellAt(to);
  const int start_cell = map.linear(cs->x(), cs->y());
  const int goal_cell = map.linear(cg->x(), cg->y());
  for (int m = 0; m < nm; ++m) {
    if (ck.modes().modes[m].kind != ModeModel::Kind::Ground) continue;
    for (int h = 0; h < 8; ++h) {
      const PlanState s{from.x(), from.y(), h * M_PI / 4, m};
      PlanState c = stateOf(groundId(start_cell, h, m));
      if (ck.isValid(s) && ck.motionValid(s, c)) relax(groundId(start_cell, h, m), ck.motionCost(s, c));
    }
  }
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > g[u]) continue;
    if (u == goal) return d;
    const PlanState s = stateOf(u);
    auto tryMove = [&](const PlanState& t, int v) {
      if (g[u] + 0.0 < g[v] && ck.motionValid(s, t)) relax(v, g[u] + ck.motionCost(s, t));
    };
    const bool branch = ck.modes().modes[s.mode].kind == ModeModel::Kind::Branch;
    if (!branch) {
      const int c = u % cells;
      const int h = (u / cells) % 8;
      const int ix = c % map.sizeX(), iy = c / map.sizeX();
      const int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
      for (int dh : {1, 7})
        tryMove({s.x, s.y, ((h + dh) % 8) * M_PI / 4, s.mode}, groundId(c, (h + dh) % 8, s.mode));
      if (map.inside(ix + dx[h], iy + dy[h])) {
        const int nc = map.linear(ix + dx[h], iy + dy[h]);
        // No corner cutting, as in the planner's lattice and the Moving AI rules.
        const bool diag = (h & 1) != 0;
        if (!diag || (ck.cellPassable(s.mode, ix + dx[h], iy) && ck.cellPassable(s.mode, ix, iy + dy[h])))
          tryMove(stateOf(groundId(nc, h, s.mode)), groundId(nc, h, s.mode));
      }
      for (int m = 0; m < nm; ++m) {
        if (m == s.mode) continue;
        if (ck.modes().modes[m].kind == ModeModel::Kind::Ground) {
          tryMove({s.x, s.y, s.yaw, m}, groundId(c, h, m));
        } else {
          const auto& net = ck.network(m);
          for (int k = 0; k < int(net.points.size()); ++k) {
            const auto p = net.points[k].position.head<2>();
            if (!net.points[k].from_ground || map.cellAt(p) != map.cellAt(s.position())) continue;
            const PlanState at{p.x(), p.y(), std::atan2(p.y() - s.y, p.x() - s.x), s.mode};
            if ((p - s.position()).norm() < 1e-12) {
              tryMove({p.x(), p.y(), s.yaw, m}, branch_base[m] + k);
            } else if (ck.motionValid({s.x, s.y, at.yaw, s.mode}, at) &&
                       ck.motionValid(s, {s.x, s.y, at.yaw, s.mode}) &&
                       ck.motionValid(at, {p.x(), p.y(), at.yaw, m})) {
              relax(branch_base[m] + k, g[u] + ck.motionCost(s, at) + ck.modes().transition(s.mode, m)->time);
            }
          }
        }
      }
      if (c == goal_cell) {
        const PlanState t{to.x(), to.y(), s.yaw, s.mode};
        tryMove(t, goal);
      }
    } else {
      const auto& net = ck.network(s.mode);
      const int k = u - branch_base[s.mode];
      for (int li : net.links_from[k]) {
        const int q = net.links[li].to;
        tryMove(stateOf(branch_base[s.mode] + q), branch_base[s.mode] + q);
      }
      if (net.points[k].from_ground) {
        const auto cell = map.cellAt(s.position());
        const Eigen::Vector2d centre = map.cellCenter(cell->x(), cell->y());
        for (int m = 0; m < nm; ++m) {
          if (ck.modes().modes[m].kind != ModeModel::Kind::Ground || !ck.modes().transition(s.mode, m))
            continue;
          for (int h = 0; h < 8; ++h) {
            const PlanState sg{s.x, s.y, h * M_PI / 4, m};
            const PlanState sc{centre.x(), centre.y(), h * M_PI / 4, m};
            if (ck.motionValid({s.x, s.y, sg.yaw, s.mode}, sg) && ck.motionValid(sg, sc))
              relax(groundId(map.linear(cell->x(), cell->y()), h, m),
                    g[u] + ck.motionCost(s, sg) + ck.motionCost(sg, sc));
          }
        }
      }
    }
  }
  return kInf;
}

// A 16 m x 12 m map at 0.25 m: rough blotches, walls, a river with a row of branches, which some
// maps leave out.
world::EnvironmentMap randomMap(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  world::WorldSpec w;
  w.source = "<random " + std::to_string(seed) + ">";
  w.bounds = {{0.0, 0.0}, {16.0, 12.0}};
  const double river_x = 9.0 + 2.0 * u(rng);
  world::WaterSpec river;
  river.area = {{river_x, 0.0}, {river_x + 1.5, 12.0}};
  w.water.push_back(river);
  if (u(rng) < 0.85) {
    const double y = 2.0 + 8.0 * u(rng);
    for (int i = 0; i < 6; ++i) {  // from 0.55 m before the bank to 0.7 m past the far one
      world::BranchSpec b;
      b.center = {river_x - 0.55 + 0.55 * i, y, 2.0};
      b.direction = {0.0, 1.0, 0.0};
      b.length = 1.0;
      w.branches.push_back(b);
    }
  }
  for (int i = 0; i < 4; ++i) {
    world::RoughSpec r;
    const Eigen::Vector2d c(1.0 + 7.0 * u(rng), 1.0 + 10.0 * u(rng));
    r.area = {c - Eigen::Vector2d(1.5, 1.5), c + Eigen::Vector2d(1.5, 1.5)};
    r.amplitude = 0.03;
    r.seed = seed * 10 + i;
    w.rough.push_back(r);
  }
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector2d a(1.0 + 7.5 * u(rng), 1.0 + 10.0 * u(rng));
    const double ang = M_PI * u(rng);
    const Eigen::Vector2d b = a + 2.5 * Eigen::Vector2d(std::cos(ang), std::sin(ang));
    w.walls.push_back({"w" + std::to_string(i), a, b, 0.2, 1.5});
  }
  return world::EnvironmentMap::fromWorld(w, 0.25);
}

TEST(PlannerOracle, RouteTimeWithinFivePercentOnRandomMaps) {
  const ModeSet modes = ModeSet::loadFile(MLOCO_SOURCE_DIR "/tests/data/planner_test_modes.yaml");
  int compared = 0, within = 0, unreachable_agree = 0, disagreements = 0;
  double worst = 0.0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const world::EnvironmentMap map = randomMap(seed);
    RoutePlanner planner(map, modes);
    PlanRequest req;
    req.from = {0.6, 6.0};
    req.to = {15.4, 6.0};
    req.seed = seed;
    req.time_budget = 20.0;
    const PlanResult r = planner.plan(req);
    const double best = oracle(planner.checker(), req.from, req.to);
    if (!std::isfinite(best)) {
      if (r.status == PlanResult::Status::Unreachable)
        ++unreachable_agree;
      else
        ++disagreements;
      continue;
    }
    ++compared;
    if (r.status != PlanResult::Status::Found) continue;
    EXPECT_TRUE(planner.pathValid(r.states)) << "seed " << seed;
    // Never better than a true optimum by more than the any-angle gain over an 8-connected oracle.
    EXPECT_GT(r.cost, 0.85 * best) << "seed " << seed;
    if (r.cost <= 1.05 * best) ++within;
    worst = std::max(worst, r.cost / best);
  }
  EXPECT_EQ(disagreements, 0) << "the oracle found no route but the planner did";
  ASSERT_GE(compared, 10);
  // Success floor: at least 90% of the reachable maps within 5% of the oracle's time.
  EXPECT_GE(double(within) / compared, 0.9) << within << " of " << compared;
  RecordProperty("within_5_percent", within);
  RecordProperty("compared", compared);
  RecordProperty("unreachable_agree", unreachable_agree);
  RecordProperty("worst_ratio_permille", int(std::lround(1000.0 * worst)));
}

}  // namespace
}  // namespace mloco::planner
