// Walking speed of the simulation: simulated seconds per CPU second (the rate counter divides by
// CPU time) while each ground mode walks
// 4 s on flat ground (one core), beside BM_Stand (simulation_bench.cpp: the robot holding its
// standing posture), the baseline of the same world step. Issue target: >= 5x real time.
#include <benchmark/benchmark.h>

#include "locomotion/walking/walk_run.hpp"
#include "robots/robot_model.hpp"
#include "world/world_spec.hpp"

namespace {

using namespace mloco;

world::WorldSpec flatWorld() {
  world::WorldSpec spec;
  spec.name = "flat";
  spec.bounds = {{-20.0, -20.0}, {20.0, 20.0}};
  spec.start = world::StartSpec::stand({0.0, 0.0});
  return spec;
}

void walk(benchmark::State& state, const std::string& mode, const std::string& posture) {
  locomotion::walking::WalkSetup setup;
  setup.world = flatWorld();
  setup.model = std::make_shared<const robots::RobotModel>(robots::defaultRobot());
  setup.mode = mode;
  setup.posture = posture;
  setup.goal.heading = 0.0;
  setup.goal.distance = 50.0;  // farther than 4 s can take it
  setup.duration = 4.0;
  double simulated = 0.0;
  for (auto _ : state) {
    const locomotion::walking::WalkResult r = locomotion::walking::runWalk(setup);
    simulated += r.duration;
    benchmark::DoNotOptimize(r.distance);
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_WalkQuadruped(benchmark::State& state) {
  walk(state, "quadruped", "knuckle_stance");
}
void BM_WalkBiped(benchmark::State& state) {
  walk(state, "biped", "");
}
BENCHMARK(BM_WalkQuadruped)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_WalkBiped)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
