#include "locomotion/walking/walk_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "locomotion/common/joint_rate_meter.hpp"
#include "locomotion/control_loop.hpp"
#include "robots/episode_recording.hpp"
#include "robots/robot_simulation.hpp"

namespace mloco::locomotion::walking {

void pushTrunk(robots::RobotSimulation& sim, const Eigen::Vector3d& force) {
  dBodyAddForce(sim.world().body(sim.robot().worldBody(0)), force.x(), force.y(), force.z());
}
namespace {

double headingOf(const Eigen::Isometry3d& X) {
  return std::atan2(X.linear()(1, 0), X.linear()(0, 0));
}

/// Counts touch-downs: an end effector (sole or knuckle; a hand's hook counts with its knuckle)
/// coming into contact after at least `min_air` [s] off the ground.
class FootstepCounter {
 public:
  explicit FootstepCounter(const RobotState& state) {
    for (std::size_t i = 0; i < state.end_effectors.size(); ++i) {
      const auto kind = state.end_effectors[i].effector->kind;
      if (kind == robots::EndEffectorKind::Hook) continue;
      Foot f;
      f.effector = static_cast<int>(i);
      if (kind == robots::EndEffectorKind::Knuckle)
        for (std::size_t j = 0; j < state.end_effectors.size(); ++j)
          if (state.end_effectors[j].effector->kind == robots::EndEffectorKind::Hook &&
              state.end_effectors[j].effector->side == state.end_effectors[i].effector->side)
            f.hook = static_cast<int>(j);
      feet_.push_back(f);
    }
  }
  void update(const RobotState& state) {
    for (Foot& f : feet_) {
      const bool down = state.end_effectors[f.effector].contact.in_contact ||
                        (f.hook >= 0 && state.end_effectors[f.hook].contact.in_contact);
      if (down && !f.down && f.seen && state.t - f.lifted >= kMinAir) ++count_;
      if (!down && f.down) f.lifted = state.t;
      f.seen = true;
      f.down = down;
    }
  }
  int count() const { return count_; }

 private:
  static constexpr double kMinAir = 0.04;
  struct Foot {
    int effector = -1, hook = -1;
    bool down = false, seen = false;
    double lifted = -1e9;
  };
  std::vector<Foot> feet_;
  int count_ = 0;
};

Eigen::Vector3d supportCop(const RobotState& state) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (const auto& e : state.end_effectors)
    if (e.contact.normal_force > 0.0) {
      sum += e.contact.normal_force * e.contact.cop;
      weight += e.contact.normal_force;
    }
  return weight > 0.0 ? Eigen::Vector3d(sum / weight) : Eigen::Vector3d(state.com.x(), state.com.y(), 0.0);
}

world::WorldSpec variedWorld(const WalkSetup& setup) {
  world::WorldSpec w = setup.world;
  w.ground.friction *= setup.friction_scale;
  return w;
}

}  // namespace

WalkResult runWalk(const WalkSetup& setup, std::vector<WalkSample>* samples,
                   const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const robots::RobotModel& model = *setup.model;
  const world::WorldSpec world = variedWorld(setup);
  world::StartSpec start = world::StartSpec::stand(setup.start, setup.start_yaw);
  start.posture = setup.posture;
  const robots::StartPose pose = robots::resolveStart(model, world, start);
  robots::SimulationOptions options;
  options.seed = setup.seed;
  options.mocap_noise = setup.tracker_noise;
  robots::RobotSimulation sim(world, model, pose, options);

  ModeGoal goal = setup.goal;
  goal.model = &model;
  goal.world = &world;
  auto mode = setup.factory ? setup.factory(goal) : ModeRegistry::builtIn().create(setup.mode, goal);
  MLOCO_DEMAND(mode, "the walk's mode factory made no mode");
  ModeContext context;
  context.model = &model;
  context.world = &world;
  context.dt = world.timestep;
  mode->configure(context);

  ControlLoop loop(sim);
  WalkResult r;
  r.mode = setup.mode;
  if (setup.record) {
    r.recorder = std::make_shared<world::Recorder>(robots::recordingHeader(sim));
    loop.record(*r.recorder);
  }
  loop.switchTo(*mode);
  FallDetector falls(model, setup.fall);
  FootstepCounter steps(loop.state());
  JointRateMeter joints;
  joints.qd = Eigen::VectorXd::Zero(model.dof());
  const Eigen::Vector2d com0 = loop.state().com.head<2>();
  Eigen::Vector2d last = com0;
  double heading = headingOf(loop.state().X_WBase), turned = 0.0;
  const Eigen::Vector3d push_dir(-std::sin(setup.start_yaw), std::cos(setup.start_yaw), 0.0);
  double next_sample = 0.0, next_progress = 0.0;

  TickHooks hooks;
  hooks.before_step = [&](const ModeResult& result) {
    const RobotState& s = loop.state();
    if (setup.push && setup.push->activeAt(s.t)) pushTrunk(sim, setup.push->force * push_dir);
    if (samples && s.t >= next_sample) {
      samples->push_back({s.t, s.com, supportCop(s), sim.lastTorques()});
      next_sample += 0.01;
    }
    if (progress && s.t >= next_progress) {
      progress(s.t);
      next_progress += 0.1;
    }
    return result.status == ModeStatus::Succeeded ? TickAction::Stop : TickAction::Continue;
  };
  hooks.after_step = [&](const world::StepResult&) {
    const RobotState& s = loop.state();
    joints.update(sim);
    steps.update(s);
    const Eigen::Vector2d p = s.com.head<2>();
    r.path_length += (p - last).norm();
    last = p;
    const double h = headingOf(s.X_WBase);
    turned += std::remainder(h - heading, 2.0 * M_PI);
    heading = h;
    r.max_tilt = std::max(r.max_tilt, FallDetector::tilt(s));
    if (!r.fell)
      if (auto f = falls.check(s, sim.world().contacts())) {
        r.fell = true;
        r.fall_time = f->time;
        r.fall_cause = f->cause;
      }
  };
  // Stop at a fall: one more tick lets the after-step hook see it before the loop ends.
  auto before = hooks.before_step;
  hooks.before_step = [&](const ModeResult& result) {
    if (r.fell) return TickAction::Stop;
    return before(result);
  };
  const LoopResult end = loop.run(setup.duration, hooks);

  const ModeResult& result = mode->result();
  r.reached = result.status == ModeStatus::Succeeded && !r.fell;
  r.diverged = end.end == LoopEnd::Diverged;
  if (result.failed() && result.reason == FailureReason::Fell && !r.fell) {
    r.fell = true;
    r.fall_time = loop.state().t;
    r.fall_cause = result.message;
  }
  if (r.diverged)
    r.message = "the simulation diverged: " + end.message;
  else if (r.fell)
    r.message = "fell at " + std::to_string(r.fall_time) + " s: " + r.fall_cause;
  else if (result.failed())
    r.message = std::string("the mode failed (") + toString(result.reason) + "): " + result.message;
  else if (!r.reached)
    r.message = "did not reach the goal within " + std::to_string(setup.duration) + " s";
  const RobotState& s = loop.state();
  r.duration = sim.time();
  r.final_position = s.com.head<2>();
  r.final_heading = headingOf(s.X_WBase);
  r.heading_change = turned;
  r.distance = (r.final_position - com0).norm();
  r.mean_speed = r.duration > 0.0 ? r.distance / r.duration : 0.0;
  r.turn_rate = r.duration > 0.0 ? std::abs(turned) / r.duration : 0.0;
  const double weight = model.totalMass() * world.gravity;
  r.cost_of_transport = r.distance > 1e-6 ? joints.work / (weight * r.distance) : std::nan("");
  r.max_torque_ratio = sim.maxEffortRatio();
  r.max_torque_joint = sim.maxEffortJoint();
  r.max_speed_ratio = joints.max_ratio;
  r.over_speed_share = joints.steps > 0 ? static_cast<double>(joints.over) / joints.steps : 0.0;
  if (joints.max_joint >= 0) r.max_speed_joint = model.joints()[model.movableJoints()[joints.max_joint]].name;
  r.footsteps = steps.count();
  if (setup.goal.has_target) r.goal_error = (setup.goal.target - r.final_position).norm();
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace mloco::locomotion::walking
