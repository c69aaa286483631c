// Planner benchmarks: planning time on a 200 m x 200 m mixed map at 0.25 m (each repetition one
// seeded start/goal pair; median and p95 over the repetitions) for the first anytime pass (weighted
// A*, refined) and for the exact lattice search, with the route time relative to the exact one; the
// one-off map preparation; FCL footprint checks per second. main() comes from the shared bench main.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <random>

#include "planner/lattice_heuristic.hpp"
#include "planner/route_planner.hpp"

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

struct Fixture {
  world::EnvironmentMap map = world::EnvironmentMap::fromWorld(mixedWorld(1), 0.25);
  planner::ModeSet modes = planner::ModeSet::defaults();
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
    benchmark::DoNotOptimize(heuristic.compute(f.map.linear(cg->x(), cg->y()), f.map.linear(cs->x(), cs->y()), [] { return false; }));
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
      const Eigen::Vector2d p = w.from + u(rng) * (w.to - w.from) + Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5);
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
