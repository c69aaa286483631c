// Planner benchmarks: planning time on a 200 m x 200 m mixed map at 0.25 m (each repetition one
// seeded start/goal pair; median and p95 over the repetitions) for the first anytime pass (weighted
// A*, refined) and for the exact lattice search, with the route time relative to the exact one; the
// one-off map preparation; FCL footprint checks per second; Moving AI maps: preparation, and mloco
// against plain A* and A* with string pulling on the same queries. main() comes from the shared bench main.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iterator>
#include <memory>
#include <queue>
#include <random>

#include "planner/lattice_heuristic.hpp"
#include "planner/route_planner.hpp"
#include "world/map_import.hpp"

namespace {

using namespace mloco;

// Walls, rough patches and three 2 m rivers, each crossed by three rows of branches.
world::WorldSpec mixedWorld(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  world::WorldSpec w;
  w.source = "<bench mixed 200 m>";
  w.bounds = {{0.0, 0.0}, {200.0, 200.0}};
  for (int r = 0; r < 3; ++r) {
    const double x = 40.0 + 55.0 * r + 10.0 * u(rng);
    world::WaterSpec river;
    river.area = {{x, 0.0}, {x + 2.0, 200.0}};
    w.water.push_back(river);
    for (int row = 0; row < 3; ++row) {
      const double y = 20.0 + 160.0 * u(rng);
      // 0.6 m apart from 0.6 m before the bank to 0.4 m past the far bank.
      for (int i = 0; i < 6; ++i) {
        world::BranchSpec b;
        b.center = {x - 0.6 + 0.6 * i, y, 2.0};
        b.direction = {0.0, 1.0, 0.0};
        b.length = 1.0;
        w.branches.push_back(b);
      }
    }
  }
  for (int i = 0; i < 40; ++i) {
    world::RoughSpec r;
    const Eigen::Vector2d c(200.0 * u(rng), 200.0 * u(rng));
    const Eigen::Vector2d half(3.0 + 8.0 * u(rng), 3.0 + 8.0 * u(rng));
    r.area = {(c - half).cwiseMax(0.0), (c + half).cwiseMin(200.0)};
    r.amplitude = 0.04;
    r.cell = 0.25;
    r.seed = seed * 100 + i;
    w.rough.push_back(r);
  }
  for (int i = 0; i < 120; ++i) {
    const Eigen::Vector2d a(200.0 * u(rng), 200.0 * u(rng));
    const double ang = M_PI * u(rng);
    const Eigen::Vector2d b = a + (2.0 + 10.0 * u(rng)) * Eigen::Vector2d(std::cos(ang), std::sin(ang));
    w.walls.push_back({"w" + std::to_string(i), a, b, 0.2, 1.5});
  }
  return w;
}

// The planner tests' designed mode set (tests/data/planner_test_modes.yaml): the measured default
// modes cannot cross a river (no measured ground -> branch change both ways), so on the mixed map
// every query would only prove unreachability.
planner::ModeSet designedModes() {
  return planner::ModeSet::parse(R"(
modes:
  - name: biped
    kind: ground
    footprint: {shape: cylinder, radius: 0.18, height: 1.0}
    speed: {ground: 0.5, rough: 0.12}
    max_slope: 0.35
    max_step: 0.08
  - name: quadruped
    kind: ground
    footprint: {shape: box, length: 0.8, width: 0.6, height: 0.7}
    speed: {ground: 0.6, rough: 0.4}
    max_slope: 0.5
    max_step: 0.12
  - name: brachiation
    kind: branch
    footprint: {shape: cylinder, radius: 0.25, height: 1.0}
    branch_speed: 0.8
    reach: 0.9
    grasp_height: [1.6, 2.3]
    grasp_spacing: 0.25
    max_branch_radius: 0.02375
transitions:
  - {from: biped, to: quadruped, time: 2.0, on: [ground]}
  - {from: quadruped, to: biped, time: 2.0, on: [ground]}
  - {from: biped, to: brachiation, time: 3.0, on: [ground]}
  - {from: brachiation, to: biped, time: 2.0, on: [ground]}
  - {from: quadruped, to: brachiation, time: 4.0, on: [ground]}
  - {from: brachiation, to: quadruped, time: 3.0, on: [ground]}
)",
                                 "<planner test modes>");
}

struct Fixture {
  world::EnvironmentMap map = world::EnvironmentMap::fromWorld(mixedWorld(1), 0.25);
  planner::ModeSet modes = designedModes();
  planner::RoutePlanner planner{map, modes};

  // A start and goal on opposite sides, both standable, from `seed`.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> query(std::uint32_t seed) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto pick = [&](double x0, double x1) {
      while (true) {
        const Eigen::Vector2d p(x0 + (x1 - x0) * u(rng), 5.0 + 190.0 * u(rng));
        for (int m = 0; m < 2; ++m)
          if (planner.checker().isValid({p.x(), p.y(), 0.0, m})) return p;
      }
    };
    return {pick(2.0, 30.0), pick(170.0, 198.0)};
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

double percentile95(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[std::min(s.size() - 1, std::size_t(std::ceil(0.95 * s.size())) - 1)];
}

constexpr std::uint32_t kPairs = 15;

// One repetition per seeded start/goal pair; `weights` is the anytime schedule. The exact lattice
// route (weight 1, refined) is computed after the timed run as the reference optimum.
void planMixed(benchmark::State& state, std::vector<double> weights, std::uint32_t& repetition) {
  Fixture& f = fixture();
  const std::uint32_t seed = repetition++ % kPairs + 1;  // every variant plans the same pairs
  const auto [from, to] = f.query(seed);
  planner::PlanRequest req;
  req.from = from;
  req.to = to;
  req.seed = seed;
  req.time_budget = 10.0;
  req.weights = weights;
  planner::PlanResult r;
  for (auto _ : state) {
    r = f.planner.plan(req);
    benchmark::DoNotOptimize(r.cost);
  }
  req.weights = {1.0};
  const planner::PlanResult exact = f.planner.plan(req);
  const bool found = r.status == planner::PlanResult::Status::Found;
  state.counters["found"] = found ? 1.0 : 0.0;
  state.counters["route_s"] = r.cost;
  state.counters["vs_exact"] = found && exact.cost > 0.0 ? r.cost / exact.cost : 0.0;
  state.counters["vs_lattice_opt"] = found && exact.lattice_cost > 0.0 ? r.cost / exact.lattice_cost : 0.0;
  state.counters["expansions"] = double(r.expansions);
  // Wall clock to the first lattice route (heuristic + search) and the whole plan() [ms].
  state.counters["search_ms"] = 1e3 * r.first_solution_time;
  state.counters["plan_ms"] = 1e3 * r.planning_time;
}

void BM_PlanMixed200mAnytime(benchmark::State& state) {
  static std::uint32_t repetition = 0;
  planMixed(state, {double(state.range(0)) / 10.0}, repetition);
}
void BM_PlanMixed200mExact(benchmark::State& state) {
  static std::uint32_t repetition = 0;
  planMixed(state, {1.0}, repetition);
}
// Argument: the first pass's heuristic weight x 10.
BENCHMARK(BM_PlanMixed200mAnytime)
    ->Arg(20)
    ->Arg(13)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(kPairs)
    ->ComputeStatistics("p95", percentile95)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_PlanMixed200mExact)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(kPairs)
    ->ComputeStatistics("p95", percentile95)
    ->ReportAggregatesOnly(true);

// The per-query part of the lattice heuristic: the backward search from the goal of each pair.
void BM_HeuristicMixed200m(benchmark::State& state) {
  Fixture& f = fixture();
  const auto& checker = f.planner.checker();
  static const std::vector<int> ground{0, 1};
  static const std::vector<std::uint16_t> steps = planner::latticeSteps(checker, ground);
  static planner::LatticeHeuristic heuristic(checker, ground, steps);
  static std::uint32_t repetition = 0;
  const auto [from, to] = f.query(repetition++ % kPairs + 1);
  const auto cs = f.map.cellAt(from);
  const auto cg = f.map.cellAt(to);
  for (auto _ : state)
    benchmark::DoNotOptimize(heuristic.compute(f.map.linear(cg->x(), cg->y()), f.map.linear(cs->x(), cs->y()),
                                               [] { return false; }));
  state.counters["settled"] = double(heuristic.settled());
}
BENCHMARK(BM_HeuristicMixed200m)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(kPairs)
    ->ComputeStatistics("p95", percentile95)
    ->ReportAggregatesOnly(true);

void BM_PrepareMixed200m(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    planner::RoutePlanner p(f.map, f.modes);
    benchmark::DoNotOptimize(&p);
  }
}
BENCHMARK(BM_PrepareMixed200m)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_FclFootprintChecks(benchmark::State& state) {
  Fixture& f = fixture();
  const int mode = int(state.range(0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Poses near walls, where the clearance shortcut does not decide and FCL must.
  std::vector<Eigen::Vector3d> poses;
  for (const auto& w : f.map.walls())
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2d p =
          w.from + u(rng) * (w.to - w.from) + Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5);
      poses.emplace_back(p.x(), p.y(), 2 * M_PI * u(rng));
    }
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto& p = poses[i++ % poses.size()];
    hits += f.planner.checker().referenceCollides(mode, p.x(), p.y(), p.z());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["collision_fraction"] = double(hits) / double(state.iterations());
}
BENCHMARK(BM_FclFootprintChecks)->Arg(0)->Arg(1);  // 0 biped (cylinder), 1 quadruped (box)

}  // namespace

// ---- Moving AI maps: preparation, and mloco side by side with two grid peers ---------------------
// The peers solve the same queries on the same map in the same run: plain 8-connected A* (octile
// heuristic, no corner cutting, binary heap) over the cells the walker may stand on, and the same A*
// followed by greedy string pulling (a waypoint is dropped while the straight line to the next one
// stays on passable cells, sampled every quarter cell). mloco plans with one small ground mode.
namespace movingai {

const std::string kDir = std::string(MLOCO_SHARED_DIR) + "/benchmarks/movingai/";
const char* const kMaps[] = {"random512-10-0", "den520d", "maze512-1-0"};
constexpr int kQueries = 30;

planner::ModeSet walker() {
  return planner::ModeSet::parse(R"(
modes:
  - name: walker
    kind: ground
    footprint: {shape: cylinder, radius: 0.1, height: 1.0}
    speed: {ground: 1.0, rough: 1.0}
    max_step: 0.5
)",
                                 "<walker>");
}

struct Problem {
  world::EnvironmentMap map;
  std::vector<world::MovingAiScenario> queries;
};

Problem& problem(int index) {
  static std::vector<std::unique_ptr<Problem>> cache(std::size(kMaps));
  if (!cache[index]) {
    const std::string name = kMaps[index];
    auto scenarios = world::loadMovingAiScenarios(kDir + name + ".map.scen");
    std::vector<world::MovingAiScenario> picked;
    for (int k = 0; k < kQueries; ++k)
      picked.push_back(scenarios[(scenarios.size() - 1) * (k + 1) / kQueries]);
    cache[index] = std::make_unique<Problem>(Problem{world::loadMovingAiMap(kDir + name + ".map"), picked});
  }
  return *cache[index];
}

// Plain 8-connected A* on the passable cells; returns the cell path (empty if none).
class GridAStar {
 public:
  explicit GridAStar(const world::EnvironmentMap& map) : map_(map), nx_(map.sizeX()), ny_(map.sizeY()) {
    const auto codes = map.classCodes();
    passable_.resize(codes.size());
    for (std::size_t i = 0; i < codes.size(); ++i)
      passable_[i] =
          codes[i] == int(world::TerrainClass::Ground) || codes[i] == int(world::TerrainClass::Rough);
    g_.assign(codes.size(), 0.0);
    parent_.assign(codes.size(), -1);
    stamp_.assign(codes.size(), 0);
  }

  std::vector<int> search(int start, int goal) {
    ++generation_;
    expansions_ = 0;
    const int gx = goal % nx_, gy = goal / nx_;
    auto h = [&](int c) {
      const int dx = std::abs(c % nx_ - gx), dy = std::abs(c / nx_ - gy);
      return double(std::max(dx, dy)) + (M_SQRT2 - 1.0) * std::min(dx, dy);
    };
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    auto reach = [&](int c, double g, int from) {
      if (stamp_[c] >= 2 * generation_ && g >= g_[c]) return;
      stamp_[c] = 2 * generation_;
      g_[c] = g;
      parent_[c] = from;
      open.push({g + h(c), c});
    };
    reach(start, 0.0, -1);
    static constexpr int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    while (!open.empty()) {
      const int u = open.top().second;
      open.pop();
      if (stamp_[u] == 2 * generation_ + 1) continue;
      stamp_[u] = 2 * generation_ + 1;
      if (u == goal) break;
      ++expansions_;
      const int ux = u % nx_, uy = u / nx_;
      for (int d = 0; d < 8; ++d) {
        const int x = ux + dx[d], y = uy + dy[d];
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_ || !passable_[y * nx_ + x]) continue;
        if ((d & 1) && (!passable_[uy * nx_ + x] || !passable_[y * nx_ + ux])) continue;  // no corner cutting
        const int v = y * nx_ + x;
        if (stamp_[v] == 2 * generation_ + 1) continue;
        reach(v, g_[u] + ((d & 1) ? M_SQRT2 : 1.0), u);
      }
    }
    std::vector<int> path;
    if (stamp_[goal] != 2 * generation_ + 1) return path;
    for (int c = goal; c >= 0; c = parent_[c]) path.push_back(c);
    std::reverse(path.begin(), path.end());
    return path;
  }

  Eigen::Vector2d centre(int c) const { return map_.cellCenter(c % nx_, c / nx_); }

  // Whether the segment a-b stays on passable cells (sampled every quarter cell).
  bool lineOfSight(int a, int b) const {
    const Eigen::Vector2d pa = centre(a), pb = centre(b);
    const int n = std::max(1, int(std::ceil(4.0 * (pb - pa).norm() / map_.resolution())));
    for (int i = 0; i <= n; ++i) {
      const auto cell = map_.cellAt(pa + (pb - pa) * (double(i) / n));
      if (!cell || !passable_[map_.linear(cell->x(), cell->y())]) return false;
    }
    return true;
  }

  double length(const std::vector<int>& path) const {
    double l = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) l += (centre(path[i]) - centre(path[i - 1])).norm();
    return l;
  }

  std::vector<int> pull(const std::vector<int>& path) const {
    if (path.size() < 3) return path;
    std::vector<int> out{path.front()};
    std::size_t anchor = 0;
    for (std::size_t i = 2; i < path.size(); ++i)
      if (!lineOfSight(path[anchor], path[i])) {
        out.push_back(path[i - 1]);
        anchor = i - 1;
      }
    out.push_back(path.back());
    return out;
  }

 private:
  const world::EnvironmentMap& map_;
  int nx_, ny_;
  std::vector<std::uint8_t> passable_;
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 0;

 public:
  std::size_t expansions_ = 0;  ///< cells expanded by the last search()
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void report(benchmark::State& state, const std::vector<double>& ms, const std::vector<double>& ratio,
            int found) {
  state.counters["found"] = found;
  state.counters["median_ms"] = median(ms);
  state.counters["p95_ms"] = ms.empty() ? 0.0 : percentile95(ms);
  state.counters["ratio_median"] = median(ratio);
  state.counters["ratio_max"] = ratio.empty() ? 0.0 : *std::max_element(ratio.begin(), ratio.end());
}

// CPU time of this thread [ms]: on a loaded machine the wall clock also counts other jobs' turns.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Map preparation (per-mode layers, footprint raster tests, lattice steps, heuristic tables).
bool haveMaps(benchmark::State& state) {
  if (std::ifstream(kDir + kMaps[state.range(0)] + ".map")) return true;
  state.SkipWithError(("no Moving AI maps in " + kDir).c_str());
  return false;
}

void BM_MovingAiPrepare(benchmark::State& state) {
  if (!haveMaps(state)) return;
  const Problem& p = problem(int(state.range(0)));
  const planner::ModeSet modes = state.range(1) ? planner::ModeSet::defaults() : walker();
  for (auto _ : state) {
    planner::RoutePlanner planner(p.map, modes);
    benchmark::DoNotOptimize(&planner);
  }
  state.SetLabel(std::string(kMaps[state.range(0)]) + (state.range(1) ? " default modes" : " walker"));
}
BENCHMARK(BM_MovingAiPrepare)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(3);

// Arguments: map, planner (0 mloco, 1 plain A*, 2 A* + string pulling). Each iteration plans all
// kQueries queries; the counters are per query.
void BM_MovingAiPlan(benchmark::State& state) {
  if (!haveMaps(state)) return;
  const Problem& p = problem(int(state.range(0)));
  const int who = int(state.range(1));
  static const char* const kWho[] = {"mloco", "A*", "A*+pull"};
  std::unique_ptr<planner::RoutePlanner> mloco;
  std::unique_ptr<GridAStar> astar;
  if (who == 0)
    mloco = std::make_unique<planner::RoutePlanner>(p.map, walker());
  else
    astar = std::make_unique<GridAStar>(p.map);
  std::vector<double> ms, cpu, ratio, search, expanded;
  int found = 0;
  for (auto _ : state) {
    search.clear();
    expanded.clear();
    ms.clear();
    cpu.clear();
    ratio.clear();
    found = 0;
    for (const auto& s : p.queries) {
      const Eigen::Vector2d from = world::movingAiCellCenter(p.map, s.start.x(), s.start.y());
      const Eigen::Vector2d to = world::movingAiCellCenter(p.map, s.goal.x(), s.goal.y());
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = threadCpuMs();
      double length = 0.0;
      if (mloco) {
        planner::PlanRequest req;
        req.from = from;
        req.to = to;
        req.time_budget = 10.0;
        const planner::PlanResult r = mloco->plan(req);
        if (r.status == planner::PlanResult::Status::Found) length = r.route.length();
        search.push_back(1e3 * r.first_solution_time);
        expanded.push_back(double(r.expansions));
      } else {
        const auto a = p.map.cellAt(from), b = p.map.cellAt(to);
        std::vector<int> path = astar->search(p.map.linear(a->x(), a->y()), p.map.linear(b->x(), b->y()));
        expanded.push_back(double(astar->expansions_));
        if (who == 2) path = astar->pull(path);
        if (!path.empty()) length = astar->length(path);
      }
      ms.push_back(msSince(t0));
      cpu.push_back(threadCpuMs() - c0);
      if (length > 0.0) {
        ++found;
        ratio.push_back(length / s.optimal_length);
      }
    }
  }
  report(state, ms, ratio, found);
  if (!search.empty()) state.counters["search_median_ms"] = median(search);  // to the lattice route
  state.counters["expansions_median"] = median(expanded);
  state.counters["cpu_median_ms"] = median(cpu);
  state.counters["cpu_p95_ms"] = cpu.empty() ? 0.0 : percentile95(cpu);
  state.SetLabel(std::string(kMaps[state.range(0)]) + " " + kWho[who]);
}
BENCHMARK(BM_MovingAiPlan)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace movingai
