// The supervisor's speed: wall and CPU time of the main job's first traverse (worlds/gate_course.yaml,
// west to east: rocks in quadruped, the gate in biped, two changes of mode) and simulated seconds
// per CPU second over the whole episode (the rate counter divides by CPU time), planning and changes
// of mode included. Compare with
// BM_WalkQuadruped / BM_WalkBiped (walking_bench.cpp) and BM_Stand (simulation_bench.cpp), the
// same world step without a supervisor, in the same run.
#include <benchmark/benchmark.h>

#include "locomotion/supervisor/supervisor.hpp"
#include "robots/robot_model.hpp"
#include "world/world_file.hpp"

namespace {

using namespace mloco;

void BM_TraverseGateCourse(benchmark::State& state) {
  locomotion::supervisor::TraverseSetup setup;
  setup.world = world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/worlds/gate_course.yaml");
  setup.model = std::make_shared<const robots::RobotModel>(robots::defaultRobot());
  setup.from = {0.0, 0.0};
  setup.to = {12.0, 0.0};
  double simulated = 0.0, reached = 0.0, planned = 0.0, executed = 0.0;
  for (auto _ : state) {
    const locomotion::supervisor::TraverseResult r = locomotion::supervisor::traverse(setup);
    simulated += r.executed_time;
    reached += r.reached ? 1.0 : 0.0;
    planned = r.planned_time;
    executed = r.executed_time;
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["reached"] = benchmark::Counter(reached, benchmark::Counter::kAvgIterations);
  state.counters["planned_s"] = planned;
  state.counters["executed_s"] = executed;
}
BENCHMARK(BM_TraverseGateCourse)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
