// Simulation speed: simulated seconds per CPU second (Google Benchmark rates divide by CPU time)
// for the robot hanging from one hand, from two,
// and standing (at the world's 1 ms step, one core), and the cost of one step against the number of
// contacts.
#include <benchmark/benchmark.h>

#include "locomotion/control_loop.hpp"
#include "locomotion/hold/hold_posture.hpp"
#include "robots/robot_simulation.hpp"
#include "world/world_file.hpp"

namespace {

using namespace mloco;

void runEpisode(benchmark::State& state, const world::StartSpec& start, world::WorldSpec::Solver solver) {
  const robots::RobotModel model = robots::defaultRobot();
  world::WorldSpec spec = world::defaultWorld();
  spec.solver = solver;
  const robots::StartPose pose = robots::resolveStart(model, spec, start);
  const int steps = 2000;
  double simulated = 0.0;
  for (auto _ : state) {
    robots::RobotSimulation sim(spec, model, pose);
    locomotion::hold::HoldPosture hold(pose.q, pose.holding);
    hold.configure({&model, &spec, sim.timestep()});
    locomotion::ControlLoop loop(sim);
    loop.switchTo(hold);
    loop.run(0.0, {}, steps);
    simulated += sim.time();
    benchmark::DoNotOptimize(sim.robot().positions().data());
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

world::StartSpec hang(std::vector<world::Hand> hands) {
  return world::StartSpec::hang("bar1", std::move(hands));
}

world::StartSpec stand() {
  return world::StartSpec::stand({-1.0, 0.0});
}

void BM_HangOneHand(benchmark::State& state) {
  runEpisode(state, hang({world::Hand::Right}), static_cast<world::WorldSpec::Solver>(state.range(0)));
}
void BM_HangTwoHands(benchmark::State& state) {
  runEpisode(state, hang({world::Hand::Left, world::Hand::Right}),
             static_cast<world::WorldSpec::Solver>(state.range(0)));
}
void BM_Stand(benchmark::State& state) {
  runEpisode(state, stand(), static_cast<world::WorldSpec::Solver>(state.range(0)));
}
// Argument 0 = direct solver, 1 = quick solver.
BENCHMARK(BM_HangOneHand)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HangTwoHands)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stand)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// One world step with N boxes resting on the ground (about 4 contacts each).
void BM_StepVersusContacts(benchmark::State& state) {
  world::WorldSpec spec;
  spec.solver = static_cast<world::WorldSpec::Solver>(state.range(1));
  world::World w(spec, 1);
  const int boxes = static_cast<int>(state.range(0));
  for (int i = 0; i < boxes; ++i) {
    dBodyID b = dBodyCreate(w.ode());
    dMass m;
    dMassSetBoxTotal(&m, 1.0, 0.1, 0.1, 0.1);
    dBodySetMass(b, &m);
    dBodySetPosition(b, 0.3 * (i % 10), 0.3 * (i / 10), 0.0502);
    w.addRobotGeom(dCreateBox(nullptr, 0.1, 0.1, 0.1), w.addBody(b, "box"), i);
  }
  for (int i = 0; i < 200; ++i) w.step();
  for (auto _ : state) w.step();
  state.counters["contacts"] = w.contactCount();
}
BENCHMARK(BM_StepVersusContacts)->ArgsProduct({{1, 5, 10, 20, 40}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace
