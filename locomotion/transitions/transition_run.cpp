#include "locomotion/transitions/transition_run.hpp"

#include <chrono>
#include <random>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "locomotion/common/joint_rate_meter.hpp"
#include "locomotion/control_loop.hpp"
#include "locomotion/walking/fall_detector.hpp"
#include "robots/episode_recording.hpp"
#include "robots/robot_simulation.hpp"

namespace mloco::locomotion::transitions {
namespace {

struct PairName {
  const char* from;
  const char* to;
  const char* mode;
};
constexpr PairName kPairs[] = {
    {"biped", "quadruped", "biped_to_quadruped"},
    {"quadruped", "biped", "quadruped_to_biped"},
    {"lying", "quadruped", "get_up"},
    {"biped", "hang", "ground_to_hang"},
    {"quadruped", "hang", "ground_to_hang"},
    {"hang", "biped", "hang_to_biped"},
    {"hang", "quadruped", "hang_to_quadruped"},
};

bool isGround(const std::string& m) {
  return m == "biped" || m == "quadruped";
}


int branchIndex(const world::WorldSpec& w, const std::string& name) {
  for (std::size_t i = 0; i < w.branches.size(); ++i)
    if (w.branches[i].name == name) return static_cast<int>(i);
  return -1;
}

world::StartSpec startOf(const TransitionSetup& s, const world::WorldSpec& w, std::string& branch) {
  if (s.from == "hang" || s.to == "hang") {
    if (w.branches.empty())
      throw core::InputError(w.source, "branches", "the world has no branch to hang from");
    branch = s.branch.empty() ? w.branches.front().name : s.branch;
    if (branchIndex(w, branch) < 0)
      throw core::InputError(w.source, "--branch", "no branch named '" + branch + "'");
  }
  if (s.from == "hang") return world::StartSpec::hang(branch, {world::Hand::Left, world::Hand::Right});
  world::StartSpec start = world::StartSpec::stand(s.at, s.yaw);
  if (s.from == "quadruped") start.posture = "knuckle_stance";
  if (s.from == "lying") {
    start.lying = s.lying;
    start.lying_turn = s.lying_turn;
  }
  return start;
}

}  // namespace

Variation seededVariation(std::uint32_t seed) {
  std::mt19937 rng(seed * 2654435761u + 12345u);
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Variation v;
  v.mass_scale = uniform(0.9, 1.1);
  v.friction_scale = uniform(0.6, 1.2);
  v.offset = Eigen::Vector2d(uniform(-0.05, 0.05), uniform(-0.05, 0.05));
  v.yaw = uniform(-10.0, 10.0) * M_PI / 180.0;
  return v;
}

std::string transitionModeName(const std::string& from, const std::string& to) {
  for (const auto& p : kPairs)
    if (from == p.from && to == p.to) return p.mode;
  return "";
}

TransitionResult runTransition(const TransitionSetup& setup, const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  TransitionResult r;
  r.from = setup.from;
  r.to = setup.to;
  r.mode = transitionModeName(setup.from, setup.to);
  const ModeRegistry registry = ModeRegistry::builtIn();
  if (r.mode.empty() || !registry.has(r.mode))
    throw core::Error(core::ExitCode::Usage, "the transition from " + setup.from + " to " + setup.to +
                                                 " is not available yet" +
                                                 (r.mode.empty() ? "" : " (no mode '" + r.mode + "')"));
  const robots::RobotModel& model = *setup.model;
  world::WorldSpec world = setup.world;
  world.ground.friction *= setup.friction_scale;
  std::string branch;
  const world::StartSpec start = startOf(setup, world, branch);
  const robots::StartPose pose = robots::resolveStart(model, world, start);
  robots::SimulationOptions options;
  options.seed = setup.seed;
  options.mocap_noise = setup.tracker_noise;
  robots::RobotSimulation sim(world, model, pose, options);

  ModeGoal goal;
  goal.model = &model;
  goal.world = &world;
  goal.posture = setup.from;
  if (!branch.empty()) goal.branches = {branchIndex(world, branch)};
  auto mode = registry.create(r.mode, goal);
  ModeContext context;
  context.model = &model;
  context.world = &world;
  context.dt = world.timestep;
  mode->configure(context);

  ControlLoop loop(sim);
  if (setup.record) {
    r.recorder = std::make_shared<world::Recorder>(robots::recordingHeader(sim));
    loop.record(*r.recorder);
  }
  loop.switchTo(*mode);
  const walking::FallDetector falls(model);
  const bool watch_falls = isGround(setup.from) && isGround(setup.to);
  JointRateMeter rates;
  rates.qd = Eigen::VectorXd::Zero(model.dof());
  double next_progress = 0.0;
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult& result) {
    if (progress && loop.state().t >= next_progress) {
      progress(loop.state().t);
      next_progress += 0.1;
    }
    return r.fell || result.status == ModeStatus::Succeeded ? TickAction::Stop : TickAction::Continue;
  };
  bool check_falls = watch_falls;
  hooks.after_step = [&](const world::StepResult&) {
    rates.update(sim);
    if (check_falls && !r.fell)
      if (auto f = falls.check(loop.state(), sim.world().contacts())) {
        r.fell = true;
        r.fall_cause = f->cause;
      }
  };
  LoopResult end = loop.run(setup.duration, hooks);
  const ModeResult& result = mode->result();
  r.succeeded = result.status == ModeStatus::Succeeded && !r.fell;
  r.duration = loop.state().t;
  r.message = result.message;
  if (result.failed() && result.reason == FailureReason::Fell && !r.fell) {
    r.fell = true;
    r.fall_cause = result.message;
  }
  r.diverged = end.end == LoopEnd::Diverged;
  if (r.diverged)
    r.message = "the simulation diverged: " + end.message;
  else if (r.fell)
    r.message = "fell: " + r.fall_cause;
  else if (result.failed())
    r.message = std::string("the transition failed (") + toString(result.reason) + "): " + result.message;
  else if (end.end == LoopEnd::ModeFailed)
    r.message = end.message;  // it could not take over
  else if (!r.succeeded)
    r.message = "did not finish within " + std::to_string(setup.duration) + " s";
  r.final_com = loop.state().com;
  r.max_desired_rate_ratio = loop.maxDesiredRateRatio();
  r.max_torque_ratio = sim.maxEffortRatio();
  r.max_torque_joint = sim.maxEffortJoint();
  r.max_speed_ratio = rates.max_ratio;
  if (rates.max_joint >= 0) r.max_speed_joint = model.joints()[model.movableJoints()[rates.max_joint]].name;
  r.over_speed_share = rates.steps > 0 ? static_cast<double>(rates.over) / rates.steps : 0.0;

  if (r.succeeded && !setup.then_mode.empty()) {
    ModeGoal next_goal = setup.then_goal;
    next_goal.model = &model;
    next_goal.world = &world;
    auto next = registry.create(setup.then_mode, next_goal);
    next->configure(context);
    loop.switchTo(*next);
    const Eigen::Vector2d com0 = loop.state().com.head<2>();
    check_falls = true;
    const bool fell_before = r.fell;
    hooks.before_step = [&](const ModeResult& res) {
      return r.fell || res.status == ModeStatus::Succeeded ? TickAction::Stop : TickAction::Continue;
    };
    end = loop.run(loop.state().t + setup.then_duration, hooks);
    const ModeResult& nr = next->result();
    r.then_ok = !r.fell && !nr.failed() && end.end != LoopEnd::Diverged;
    r.then_message = r.fell ? "fell: " + r.fall_cause : nr.message.empty() ? end.message : nr.message;
    r.then_distance = (loop.state().com.head<2>() - com0).norm();
    r.fell = fell_before;  // the transition itself did not fall
  }
  r.episode_time = sim.time();
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace mloco::locomotion::transitions
