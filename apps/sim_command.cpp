// `mloco sim`: places the robot at its start (hanging from a branch or standing), holds the start
// pose with the PD layer for a while and reports what the physics did.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/progress.hpp"
#include "core/errors.hpp"
#include "core/limits.hpp"
#include "core/output_file.hpp"
#include "locomotion/control_loop.hpp"
#include "locomotion/hold/hold_posture.hpp"
#include "robots/episode_recording.hpp"
#include "robots/robot_simulation.hpp"
#include "world/world_file.hpp"

namespace mloco::apps {
namespace {

struct SimOptions {
  std::string world;
  std::string robot;
  std::string start;  ///< "", "hang" or "stand"
  std::string hands;  ///< "", "left", "right", "both"
  std::string branch;
  double duration = 10.0;
  double release_at = -1.0;
  std::uint32_t seed = 1;
  std::string record;
  bool json = false;
  bool joints = false;
};

world::StartSpec chooseStart(const world::WorldSpec& spec, const SimOptions& o) {
  world::StartSpec start = spec.start.value_or(world::StartSpec{});
  if (o.start == "hang") {
    start.mode = world::StartSpec::Mode::Hang;
    if (start.branch.empty() && !spec.branches.empty()) start.branch = spec.branches.front().name;
    if (start.hands.empty()) start.hands = {world::Hand::Right};
  } else if (o.start == "stand") {
    start.mode = world::StartSpec::Mode::Stand;
  }
  if (!o.branch.empty()) start.branch = o.branch;
  if (o.hands == "left") start.hands = {world::Hand::Left};
  if (o.hands == "right") start.hands = {world::Hand::Right};
  if (o.hands == "both") start.hands = {world::Hand::Left, world::Hand::Right};
  if (start.mode == world::StartSpec::Mode::Hang && start.branch.empty())
    throw core::Error(core::ExitCode::Usage, "--start hang needs a world with a branch");
  return start;
}

int runSim(const SimOptions& o) {
  if (!o.record.empty()) core::checkOutputFile(o.record, {o.world, o.robot}, "--record");
  const world::WorldSpec spec = o.world.empty() ? world::defaultWorld() : world::loadWorldFile(o.world);
  core::requireStepBudget(o.duration, spec.timestep, spec.source);
  const robots::RobotModel model =
      o.robot.empty() ? robots::defaultRobot() : robots::RobotModel::loadFile(o.robot);
  const world::StartSpec start = chooseStart(spec, o);
  const robots::StartPose pose = robots::resolveStart(model, spec, start);
  robots::RobotSimulation sim(spec, model, pose, robots::SimulationOptions{o.seed});
  // Hold the start posture; --release-at opens every hook at that time.
  locomotion::hold::HoldPosture hold(
      pose.q, pose.holding, o.release_at >= 0.0 ? o.release_at : std::numeric_limits<double>::infinity());
  locomotion::ModeContext context{&model, &spec, sim.timestep()};
  hold.configure(context);
  locomotion::ControlLoop loop(sim);
  std::unique_ptr<world::Recorder> recorder;
  if (!o.record.empty()) {
    recorder = std::make_unique<world::Recorder>(robots::recordingHeader(sim));
    loop.record(*recorder);
  }
  loop.switchTo(hold);

  const double z0 = sim.robot().linkPose(0).translation().z();
  const long steps = std::lround(o.duration / sim.timestep());
  Progress progress("sim", steps);
  double max_error = 0.0;
  world::StepResult result;
  long done = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  locomotion::TickHooks hooks;
  hooks.after_step = [&](const world::StepResult& r) {
    result = r;
    if (r.diverged) return;
    if (sim.time() > 1.0)
      max_error = std::max(max_error, (sim.robot().positions() - pose.q).cwiseAbs().maxCoeff());
    progress.update(++done);
  };
  const locomotion::LoopResult ended = loop.run(0.0, hooks, steps);
  if (ended.end == locomotion::LoopEnd::ModeFailed)
    throw core::Error(core::ExitCode::Failure, "the start posture cannot be held: " + ended.message);
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  const double z = sim.robot().linkPose(0).translation().z();
  int holding = 0;
  for (int g = 0; g < sim.world().gripperCount(); ++g) holding += sim.world().holding(g) ? 1 : 0;
  double foot_load = 0.0;
  for (const auto& e : loop.state().end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole)
      foot_load += sim.robot().contactForce(*e.effector).z();
  const bool hang = start.mode == world::StartSpec::Mode::Hang;
  const bool held =
      !result.diverged && (hang ? holding == static_cast<int>(pose.holding.size()) && std::abs(z - z0) < 0.1
                                : z > z0 - 0.1 && foot_load > 0.5 * model.totalMass() * 9.81);
  const std::string outcome = result.diverged ? "diverged"
                              : held          ? (hang ? "still hanging" : "still standing")
                                              : (hang ? "fell from the branch" : "fell over");
  if (recorder) {
    if (result.diverged)
      recorder->addEvent(sim.time(), world::EventKind::Diverged, result.message);
    else if (!held)
      recorder->addEvent(sim.time(), world::EventKind::Fall, outcome);
    recorder->write(o.record);
  }

  nlohmann::json report = {{"world", spec.source.empty() ? spec.name : spec.source},
                           {"robot", model.source()},
                           {"start", hang ? "hang" : "stand"},
                           {"seed", o.seed},
                           {"simulated_time", sim.time()},
                           {"outcome", outcome},
                           {"held", held},
                           {"grippers_holding", holding},
                           {"base_height_change", z - z0},
                           {"max_joint_error_after_1s", max_error},
                           {"max_torque_ratio", sim.maxEffortRatio()},
                           {"max_torque_joint", sim.maxEffortJoint()},
                           {"foot_load", foot_load},
                           {"real_time_factor", wall > 0 ? sim.time() / wall : 0.0},
                           {"diverged", result.diverged},
                           {"message", result.message}};
  if (!o.record.empty()) report["recording"] = o.record;
  if (o.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::printf("%-26s %s\n", "world", report["world"].get<std::string>().c_str());
    std::printf("%-26s %s (%s)\n", "start", report["start"].get<std::string>().c_str(),
                hang ? (std::to_string(pose.holding.size()) + " hand(s) on " + start.branch).c_str()
                     : "both feet on the ground");
    std::printf("%-26s %.3f s\n", "simulated", sim.time());
    std::printf("%-26s %s\n", "outcome", outcome.c_str());
    std::printf("%-26s %d\n", "grippers holding", holding);
    std::printf("%-26s %+.4f m\n", "base height change", z - z0);
    std::printf("%-26s %.4f rad\n", "max joint error (t > 1 s)", max_error);
    std::printf("%-26s %.3f (%s)\n", "max torque / effort limit", sim.maxEffortRatio(),
                sim.maxEffortJoint().c_str());
    std::printf("%-26s %.1f N\n", "foot load", foot_load);
    std::printf("%-26s %.1fx\n", "real-time factor", wall > 0 ? sim.time() / wall : 0.0);
    if (result.diverged) std::printf("%-26s %s\n", "diverged", result.message.c_str());
    if (!o.record.empty()) std::printf("%-26s %s\n", "recording", o.record.c_str());
    if (o.joints) {
      std::printf("\n%-24s %9s %9s %9s %9s %7s\n", "joint", "q_des", "q", "qd", "tau", "|tau|/max");
      const Eigen::VectorXd& q = sim.robot().positions();
      const Eigen::VectorXd qd = sim.robot().velocities();
      for (int k = 0; k < model.dof(); ++k) {
        const auto& j = model.joints()[model.movableJoints()[k]];
        std::printf("%-24s %9.4f %9.4f %9.4f %9.3f %7.3f\n", j.name.c_str(), pose.q[k], q[k], qd[k],
                    sim.lastTorques()[k], std::abs(sim.lastTorques()[k]) / j.effort);
      }
    }
  }
  if (result.diverged) return static_cast<int>(core::ExitCode::Diverged);
  if (!held && o.release_at < 0.0) return static_cast<int>(core::ExitCode::Failure);
  return 0;
}

}  // namespace

void addSimCommand(CLI::App& app, CommandList& commands) {
  auto options = std::make_shared<SimOptions>();
  CLI::App* sub = app.add_subcommand("sim", "hold the robot's start pose with the PD layer and report");
  sub->add_option("--world", options->world, "world file (YAML); default: the embedded world");
  sub->add_option("--robot", options->robot, "robot URDF; default: the embedded gorilla2");
  sub->add_option("--start", options->start, "hang or stand (default: the world's start)")
      ->check(CLI::IsMember({"hang", "stand"}));
  sub->add_option("--hands", options->hands, "hands on the branch when hanging")
      ->check(CLI::IsMember({"left", "right", "both"}));
  sub->add_option("--branch", options->branch, "branch to hang from");
  sub->add_option("--duration", options->duration, "simulated time [s]")->check(CLI::Range(0.0, 3600.0));
  sub->add_option("--release-at", options->release_at, "open every gripper at this time [s]");
  sub->add_option("--seed", options->seed, "random seed of the episode");
  sub->add_option("--record", options->record, "write a recording of the episode");
  sub->add_flag("--json", options->json, "print the report as JSON");
  sub->add_flag("--joints", options->joints, "also print each joint's final state and torque");
  commands.push_back({sub, [options] { return runSim(*options); }});
}

}  // namespace mloco::apps
