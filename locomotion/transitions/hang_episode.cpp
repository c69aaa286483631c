#include "locomotion/transitions/hang_episode.hpp"

#include <algorithm>
#include <random>

#include "core/check.hpp"
#include "locomotion/control_loop.hpp"
#include "locomotion/walking/fall_detector.hpp"
#include "robots/episode_recording.hpp"
#include "robots/robot_simulation.hpp"

namespace mloco::locomotion::transitions {
namespace {

/// Joint rates against their limits, per step.
struct RateMeter {
  double max_ratio = 0.0;
  int max_joint = -1;
  Eigen::VectorXd qd;
  void update(const robots::RobotSimulation& sim) {
    sim.robot().velocities(qd);
    const auto& model = sim.model();
    for (int k = 0; k < model.dof(); ++k) {
      const robots::Joint& j = model.joints()[model.movableJoints()[k]];
      if (j.velocity <= 0.0) continue;
      const double r = std::abs(qd[k]) / j.velocity;
      if (r > max_ratio) {
        max_ratio = r;
        max_joint = k;
      }
    }
  }
};

std::unique_ptr<ModeController> makeMode(const std::string& name, ModeGoal goal,
                                         const HangEpisodeSetup& setup, const world::WorldSpec& world) {
  goal.model = setup.model.get();
  goal.world = &world;
  auto mode = ModeRegistry::builtIn().create(name, goal);
  ModeContext context;
  context.model = setup.model.get();
  context.world = &world;
  context.dt = world.timestep;
  mode->configure(context);
  return mode;
}

}  // namespace

HangVariation HangVariation::ofSeed(std::uint32_t seed) {
  std::mt19937 rng(seed * 7919u + 17u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  HangVariation v;
  v.mass_scale = 1.0 + 0.1 * u(rng);
  v.friction_scale = 0.9 + 0.3 * u(rng);
  v.offset = Eigen::Vector2d(0.05 * u(rng), 0.05 * u(rng));
  v.yaw = 10.0 * M_PI / 180.0 * u(rng);
  return v;
}

HangEpisodeResult runHangEpisode(const HangEpisodeSetup& setup) {
  MLOCO_DEMAND(setup.model && !setup.modes.empty(), "a hang episode needs a model and a mode");
  const robots::RobotModel& model = *setup.model;
  world::WorldSpec world = setup.world;
  world.ground.friction *= setup.friction_scale;
  const robots::StartPose pose = robots::resolveStart(model, world, setup.start);
  robots::SimulationOptions options;
  options.seed = setup.seed;
  options.mocap_noise = setup.tracker_noise;
  robots::RobotSimulation sim(world, model, pose, options);

  std::vector<std::unique_ptr<ModeController>> modes;
  MLOCO_DEMAND(setup.goals.empty() || setup.goals.size() == setup.modes.size(), "one goal per mode");
  for (std::size_t k = 0; k < setup.modes.size(); ++k)
    modes.push_back(
        makeMode(setup.modes[k], setup.goals.empty() ? setup.goal : setup.goals[k], setup, world));
  std::unique_ptr<ModeController> follow;
  if (!setup.follow.empty()) follow = makeMode(setup.follow, setup.follow_goal, setup, world);

  HangEpisodeResult r;
  ControlLoop loop(sim);
  if (setup.record) {
    r.recorder = std::make_shared<world::Recorder>(robots::recordingHeader(sim));
    loop.record(*r.recorder);
  }
  std::size_t active = 0;
  loop.switchTo(*modes[0]);
  double mode_start = sim.time(), follow_end = -1.0;
  walking::FallDetector falls(model);
  RateMeter rates;
  rates.qd = Eigen::VectorXd::Zero(model.dof());
  int held_before[2] = {-1, -1};
  for (int side = 0; side < 2; ++side) {
    const int g = sim.robot().gripper(side == 0 ? robots::Side::Left : robots::Side::Right);
    held_before[side] = g < 0 ? -1 : sim.world().heldBranch(g);
  }

  TickHooks hooks;
  hooks.before_step = [&](const ModeResult& result) {
    if (r.fell) return TickAction::Stop;
    const double t = loop.state().t;
    if (follow_end >= 0.0) return t >= follow_end ? TickAction::Stop : TickAction::Continue;
    if (result.status != ModeStatus::Succeeded) return TickAction::Continue;
    r.durations.push_back(t - mode_start);
    mode_start = t;
    if (++active < modes.size()) {
      loop.switchTo(*modes[active]);
      return TickAction::Continue;
    }
    if (!follow && setup.follow_factory) {
      follow = setup.follow_factory(loop.output().q_des);
      ModeContext context;
      context.model = setup.model.get();
      context.world = &world;
      context.dt = world.timestep;
      follow->configure(context);
    }
    if (!follow) return TickAction::Stop;
    loop.switchTo(*follow);
    follow_end = t + setup.follow_time;
    return TickAction::Continue;
  };
  double peak = 0.0;
  hooks.after_step = [&](const world::StepResult&) {
    rates.update(sim);
    const Eigen::VectorXd& tau = sim.lastTorques();
    for (int k = 0; k < model.dof(); ++k) {
      const robots::Joint& j = model.joints()[model.movableJoints()[k]];
      if (j.effort > 0.0 && std::abs(tau[k]) / j.effort > peak + 1e-9) {
        peak = std::abs(tau[k]) / j.effort;
        r.max_torque_time = sim.time();
      }
    }
    const world::SelfContact& self = sim.world().lastSelfContact();
    if (self.depth > r.max_self_penetration) {
      r.max_self_penetration = self.depth;
      r.max_self_penetration_pair =
          sim.world().bodyName(self.body_a) + "/" + sim.world().bodyName(self.body_b);
    }
    for (int side = 0; side < 2; ++side) {
      const int g = sim.robot().gripper(side == 0 ? robots::Side::Left : robots::Side::Right);
      const int held = g < 0 ? -1 : sim.world().heldBranch(g);
      if (held >= 0 && held != held_before[side])
        r.grasps_in_grip.push_back(sim.world().grasp(g)->branch_in_grip);
      held_before[side] = held;
    }
    const RobotState& s = loop.state();
    if (setup.observe && loop.mode()) setup.observe(s, *loop.mode());
    const bool hanging = s.hook(robots::Side::Left).holding() || s.hook(robots::Side::Right).holding();
    if (!r.fell && !hanging)
      if (auto f = falls.check(s, sim.world().contacts())) {
        r.fell = true;
        r.message = "fell at " + std::to_string(f->time) + " s: " + f->cause;
      }
  };
  const LoopResult end = loop.run(setup.limit, hooks);

  r.diverged = end.end == LoopEnd::Diverged;
  const bool all = r.durations.size() == modes.size();
  ModeController* last = loop.mode();
  const bool follow_failed =
      follow && follow->lifecycle() == ModeLifecycle::Active && follow->result().failed();
  const bool wants_follow = !setup.follow.empty() || static_cast<bool>(setup.follow_factory);
  r.follow_ok =
      follow && all && !r.fell && !follow_failed && follow_end >= 0.0 && sim.time() >= follow_end - 1e-9;
  r.succeeded = all && !r.fell && !r.diverged && (!wants_follow || r.follow_ok);
  if (r.diverged)
    r.message = "the simulation diverged: " + end.message;
  else if (r.message.empty() && last && last->result().failed())
    r.message = last->name() + " failed (" + toString(last->result().reason) + "): " + last->result().message;
  else if (r.message.empty() && !all)
    r.message = end.end == LoopEnd::Limit ? "did not finish within " + std::to_string(setup.limit) + " s"
                                          : std::string(toString(end.end)) + ": " + end.message;
  const RobotState& s = loop.state();
  r.hooks_holding_at_end = s.hook(robots::Side::Left).holding() && s.hook(robots::Side::Right).holding();
  for (const auto& e : s.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact) ++r.soles_on_ground_at_end;
  r.max_torque_ratio = sim.maxEffortRatio();
  r.max_torque_joint = sim.maxEffortJoint();
  r.max_speed_ratio = rates.max_ratio;
  if (rates.max_joint >= 0) r.max_speed_joint = model.joints()[model.movableJoints()[rates.max_joint]].name;
  r.duration = sim.time();
  return r;
}

}  // namespace mloco::locomotion::transitions
