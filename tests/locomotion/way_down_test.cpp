// The changes of mode at the end of a traverse's brachiation, replayed alone from a snapshot of the
// traverse where each starts (TraverseSetup::at_change): the way down off the last branch
// (hang_to_quadruped from the one-hand hang the last catch leaves) and the get-up after a fall.
// The traverse runs once up to the change, the replay runs only the change, in a simulation built
// as the episode's. The DISABLED_ dev loop measures them over seeds (docs/transitions.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/yaml_node.hpp"
#include "locomotion/common/joint_rate_meter.hpp"
#include "locomotion/control_loop.hpp"
#include "locomotion/mode_registry.hpp"
#include "locomotion/supervisor/supervisor.hpp"
#include "locomotion/transitions/hang_to_ground.hpp"
#include "locomotion/transitions/hang_transitions_params.hpp"
#include "locomotion/transitions/transition_controller.hpp"
#include "robots/robot_variants.hpp"
#include "tests/locomotion/traverse_setups.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::supervisor {
namespace {

/// Rounded to 4 decimals, as the ten-seed commands pass it.
double fourDecimals(double x) {
  return std::round(x * 1e4) / 1e4;
}

/// The variation of `mloco traverse --seed N --mass-scale M --friction F` in the ten-seed table of
/// docs/supervisor.md (M and F from the seed, rounded to 4 decimals; seed 1 nominal).
TraverseSetup variedTraverse(const world::WorldSpec& world, int seed) {
  TraverseSetup s;
  s.world = world;
  const double mass = fourDecimals(0.9 + 0.2 * ((7919 * seed % 100) / 99.0));
  s.model = std::make_shared<robots::RobotModel>(seed > 1 ? robots::scaledDefaultRobot(mass)
                                                           : robots::defaultRobot());
  s.friction_scale = seed > 1 ? fourDecimals(0.6 + 0.6 * ((104729 * seed % 100) / 99.0)) : 1.0;
  s.seed = static_cast<std::uint32_t>(seed);
  s.from = {-7.0, 0.0};
  s.to = {7.0, 0.0};
  return s;
}

/// `world` from `from` to `to` with seed `seed`'s variation, every seed varied (the ditch's table in
/// docs/supervisor.md: `--mass-scale M --friction F` from the seed, rounded to 4 decimals).
TraverseSetup everySeedVaried(const world::WorldSpec& world, int seed, const Eigen::Vector2d& from,
                              const Eigen::Vector2d& to) {
  TraverseSetup s = variedTraverse(world, seed);
  s.model = std::make_shared<robots::RobotModel>(
      robots::scaledDefaultRobot(fourDecimals(0.9 + 0.2 * ((7919 * seed % 100) / 99.0))));
  s.friction_scale = fourDecimals(0.6 + 0.6 * ((104729 * seed % 100) / 99.0));
  s.from = from;
  s.to = to;
  return s;
}

/// The dev loop's traverse for `seed`: the default world west to east (variedTraverse), or with
/// CHANGE_WORLD (a world file) from CHANGE_FROM to CHANGE_TO ("x,y"), every seed varied as the
/// ditch's table in docs/supervisor.md; CHANGE_STYLE: the brachiation style first tried.
TraverseSetup changeSetup(int seed) {
  const char* file = std::getenv("CHANGE_WORLD");
  TraverseSetup s = variedTraverse(world::defaultWorld(), seed);
  if (file) {
    auto point = [](const char* text, Eigen::Vector2d fallback) {
      if (!text) return fallback;
      Eigen::Vector2d p;
      return std::sscanf(text, "%lf,%lf", &p.x(), &p.y()) == 2 ? p : fallback;
    };
    s = everySeedVaried(world::loadWorldFile(file), seed, point(std::getenv("CHANGE_FROM"), s.from),
                        point(std::getenv("CHANGE_TO"), s.to));
  }
  if (const char* style = std::getenv("CHANGE_STYLE")) s.brachiation_style = style;
  return s;
}

/// Runs the traverse up to the first change run by `controller` (a prefix, e.g. "hang_to_");
/// false when it does not get there.
bool changeStart(TraverseSetup s, const std::string& controller, ChangeStart& out) {
  bool got = false;
  s.at_change = [&](const ChangeStart& c) {
    if (c.controller.rfind(controller, 0) != 0) return false;
    out = c;
    got = true;
    return true;
  };
  const TraverseResult r = traverse(s);
  if (!got) std::printf("  no %s: %s (reached %d)\n", controller.c_str(), r.message.c_str(), r.reached);
  return got;
}

struct Replay {
  bool succeeded = false;
  bool fell = false;
  double duration = 0.0;
  std::string message;
  double max_speed_ratio = 0.0;  ///< largest measured joint rate against its limit
  std::string max_speed_joint;
};

/// The phase `mode` runs (the way down's, the ground transitions'), else "".
std::string phaseOf(const ModeController& mode) {
  if (const auto* h = dynamic_cast<const transitions::HangToGround*>(&mode)) return h->phase();
  if (const auto* t = dynamic_cast<const transitions::TransitionController*>(&mode)) return t->phaseName();
  return "";
}

/// The hooks in the trace: the branch each holds, where in the hook (the grasp's branch_in_grip x,
/// z [m]), the finger's angle and its desired one, the grip point; then the COM's velocity.
void traceHooks(const robots::RobotSimulation& sim, const robots::RobotModel& model, const RobotState& st) {
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const HookState& h = st.hook(side);
    const int g = sim.robot().gripper(side);
    const world::GraspState* grasp = g >= 0 ? sim.world().grasp(g) : nullptr;
    const int f = model.semantics().q(side, robots::JointRole::Gripper);
    std::printf("    %s: branch %d in grip %+.3f %+.3f mouth load %+.0f finger %+.2f rate %+.2f grip %.2f %.2f %.2f force %.0f\n",
                robots::sideName(side), h.held_branch, grasp ? grasp->branch_in_grip.x() : 0.0,
                grasp ? grasp->branch_in_grip.z() : 0.0, grasp ? grasp->mouth_load : 0.0, f >= 0 ? st.q[f] : 0.0,
                f >= 0 ? st.qd[f] : 0.0, h.grip_point_W.x(), h.grip_point_W.y(), h.grip_point_W.z(),
                h.grasp_force.norm());
  }
  double sole_force = 0.0, sole_x = 0.0;
  for (const auto& e : st.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact) {
      sole_force += e.contact.force.z();
      sole_x += e.contact.force.z() * e.contact.cop.x();
    }
  for (const auto& e : st.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole)
      std::printf("    sole %s: %s at %.2f %.2f %.2f\n", robots::sideName(e.effector->side),
                  e.contact.in_contact ? "down" : "up", e.X_WE.translation().x(), e.X_WE.translation().y(),
                  e.X_WE.translation().z());
  std::printf("    com velocity %+.2f %+.2f %+.2f slips %d soles %.0f N at x %.2f\n", st.com_velocity.x(),
              st.com_velocity.y(), st.com_velocity.z(), sim.world().slips(), sole_force,
              sole_force > 0.0 ? sole_x / sole_force : 0.0);
}

/// The change alone from `c` (its controller from the built-in registry); `trace` prints the
/// phase and the trunk every 0.1 s.
Replay replayChange(const ChangeStart& c, const std::shared_ptr<const robots::RobotModel>& model, bool trace,
                    const std::string& params = "") {
  robots::RobotSimulation sim(c.world, *model, c.built_at, c.options);
  sim.restore(c.snapshot);
  ControlLoop loop(sim);
  ModeGoal goal = c.goal;
  goal.model = model.get();
  goal.world = &c.world;
  std::unique_ptr<ModeController> mode;
  if (c.controller.rfind("hang_to_", 0) == 0 && !params.empty()) {
    auto p = transitions::HangTransitionsParams::read(
        core::YamlNode::parse("hang_to_ground: {" + params + "}\n", "CHANGE_PARAMS"),
        transitions::HangTransitionsParams::defaults());
    auto h = std::make_unique<transitions::HangToGround>(c.controller == "hang_to_quadruped", p.hang_to_ground);
    if (!goal.branches.empty()) h->setBranch(goal.branches.back());
    if (goal.has_target) h->setLandingTarget(goal.target);
    mode = std::move(h);
  } else {
    mode = ModeRegistry::builtIn().create(c.controller, goal);
  }
  ModeContext context;
  context.model = model.get();
  context.world = &c.world;
  context.dt = c.world.timestep;
  mode->configure(context);
  loop.switchTo(*mode, c.handover);
  double next = 0.0;
  TickHooks hooks;
  int held[2] = {-2, -2};
  const char* dt_text = std::getenv("CHANGE_TRACE_DT");
  const double period = dt_text ? std::atof(dt_text) : 0.1;
  hooks.before_step = [&](const ModeResult& r) {
    const RobotState& st = loop.state();
    for (int k = 0; trace && k < 2; ++k)
      if (st.hooks[k].held_branch != held[k]) {
        held[k] = st.hooks[k].held_branch;
        std::printf("  t %.3f %s hook: branch %d (%s, slips %d)\n", st.t - c.handover.t, k == 0 ? "left" : "right",
                    held[k], phaseOf(*mode).c_str(), sim.world().slips());
      }
    if (trace && st.t >= next) {
      next = st.t + period;
      const Eigen::Matrix3d R = st.X_WBase.linear();
      int soles = 0, knuckles = 0;
      for (const auto& e : st.end_effectors) {
        soles += e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact;
        knuckles += e.effector->kind == robots::EndEffectorKind::Knuckle && e.contact.in_contact;
      }
      std::printf("  t %.2f %-14s x %+.2f %+.2f %+.2f | z %+.2f %+.2f %+.2f soles %d knuckles %d com %.2f %.2f %.2f\n",
                  st.t - c.handover.t, phaseOf(*mode).c_str(), R(0, 0), R(1, 0), R(2, 0), R(0, 2),
                  R(1, 2), R(2, 2), soles, knuckles, st.com.x(), st.com.y(), st.com.z());
      traceHooks(sim, *model, st);
    }
    return r.status == ModeStatus::Succeeded ? TickAction::Stop : TickAction::Continue;
  };
  JointRateMeter rates;
  rates.qd = Eigen::VectorXd::Zero(model->dof());  // the meter reads into it every step
  hooks.after_step = [&](const world::StepResult&) { rates.update(sim); };
  loop.run(c.handover.t + 16.0, hooks);
  Replay out;
  const ModeResult& r = mode->result();
  out.succeeded = r.status == ModeStatus::Succeeded;
  out.fell = r.failed() && r.reason == FailureReason::Fell;
  out.duration = sim.time() - c.handover.t;
  out.message = r.message;
  out.max_speed_ratio = rates.max_ratio;
  if (rates.max_joint >= 0) out.max_speed_joint = model->joints()[model->movableJoints()[rates.max_joint]].name;
  return out;
}

std::vector<int> seedList(const char* text, std::vector<int> fallback) {
  if (!text) return fallback;
  std::vector<int> seeds;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) seeds.push_back(std::atoi(item.c_str()));
  return seeds;
}

// The replay's faithfulness (what the dev loop below relies on): a forced fall on flat ground (the
// supervisor test's push), the get-up after it replayed alone from the traverse's snapshot where
// it starts, runs as in the episode: it succeeds, as long within a few ticks.
TEST(WayDown, TheGetUpReplayedFromTheTraversesSnapshotRunsAsInTheEpisode) {
  const TraverseSetup s = testing::pushedOnFlatGround();
  const TraverseResult whole = traverse(s);
  double in_episode = -1.0;
  for (const LegReport& leg : whole.legs)
    if (leg.controller == "get_up" && leg.succeeded) in_episode = leg.executed_time;
  ASSERT_GT(in_episode, 0.0) << whole.message;
  ChangeStart c;
  ASSERT_TRUE(changeStart(s, "get_up", c));
  EXPECT_EQ(c.controller, "get_up");
  const Replay r = replayChange(c, s.model, false);
  EXPECT_TRUE(r.succeeded) << r.message;
  EXPECT_NEAR(r.duration, in_episode, 5.0 * s.world.timestep);
  std::printf("get-up: %.4f s in the episode, %.4f s replayed\n", in_episode, r.duration);
}

// The way down off the ditch's far bank after the side-hand crossing (the one-hand hang its last
// catch leaves, still swinging), replayed from each seed's traverse snapshot, seeds 1-8 of
// `mloco traverse --world worlds/ditch.yaml ... --seed N --mass-scale M --friction F`. At the
// touchdown the stiff legs stopped the body and pushed the holding hand up out of its hook's mouth
// (the slip) in 8 of 8, and the robot then stood on one sole until the brace's time ran out: the
// way down landed in 0 of 8. With the legs giving at the touchdown and the brace ending once the
// hook has lost the branch, 5 of 8 (docs/supervisor.md, "The way down after the honest crossing");
// with the trunk turned to face the landing direction in the wait and the balance across the trunk,
// 7 of 8.
TEST(WayDown, TheSideHandDitchCrossingsOneHandHangComesDownInMostSeeds) {
  const world::WorldSpec ditch = world::loadWorldFile(MLOCO_SOURCE_DIR "/worlds/ditch.yaml");
  int landed = 0, runs = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    const TraverseSetup s = everySeedVaried(ditch, seed, {-1.0, 0.0}, {2.5, 0.0});
    ChangeStart c;
    if (!changeStart(s, "hang_to_", c)) continue;
    ++runs;
    const Replay r = replayChange(c, s.model, false);
    landed += r.succeeded;
    std::printf("seed %d: %s (%.2f s) %s\n", seed, r.succeeded ? "landed" : "not", r.duration, r.message.c_str());
  }
  EXPECT_EQ(runs, 8) << "every seed's crossing reaches the way down";
  EXPECT_GE(landed, 6) << landed << " of " << runs;
}

// The way down off the default world's last branch `low6` after the side-hand crossing, replayed
// from each seed's traverse snapshot, seeds 1-6 of the ten-seed table (`mloco traverse --from -7,0
// --to 7,0 --seed N --mass-scale M --friction F`, seed 1 plain). The side-hand hang faces along
// the branch and swings across the trunk: on main (ead53e6) it landed in none of the six (five
// tipped over sideways, towards the river behind the swing, one did not settle). With the trunk
// turned to face the landing direction in the wait and the standing balance across the trunk as
// well, 3 of 6 land (2, 3, 6; docs/supervisor.md).
TEST(WayDown, TheDefaultWorldsWayDownOffLow6LandsInHalfTheSeeds) {
  int landed = 0, fell = 0, runs = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    const TraverseSetup s = variedTraverse(world::defaultWorld(), seed);
    ChangeStart c;
    if (!changeStart(s, "hang_to_", c)) continue;
    ++runs;
    const Replay r = replayChange(c, s.model, false);
    landed += r.succeeded;
    fell += r.fell;
    std::printf("seed %d: %s (%.2f s) %s\n", seed, r.succeeded ? "landed" : "not", r.duration, r.message.c_str());
  }
  EXPECT_EQ(runs, 6) << "every seed's crossing reaches the way down";
  EXPECT_GE(landed, 3) << landed << " of " << runs;
  EXPECT_LE(fell, 3) << fell << " of " << runs << " tipped over";
}

/// CHANGE_CONTROLLER (a prefix: hang_to_ default, get_up), CHANGE_SEEDS (1,2,..), CHANGE_TRACE
/// (every CHANGE_TRACE_DT s, 0.1 default: the trunk, the hooks with the branch's place in the grip
/// and the pull out through the mouth, the fingers, the soles; and each grasp change),
/// CHANGE_PARAMS (the way down: hang_to_ground overrides in YAML, variants separated by '|'),
/// CHANGE_WORLD (a world file; then CHANGE_FROM, CHANGE_TO as "x,y" and every seed varied),
/// CHANGE_STYLE (the brachiation style tried first).
TEST(WayDownDev, DISABLED_ReplayOverSeeds) {
  const char* which = std::getenv("CHANGE_CONTROLLER");
  const std::string controller = which ? which : "hang_to_";
  const bool trace = std::getenv("CHANGE_TRACE") != nullptr;
  std::vector<std::string> variants{""};
  if (const char* p = std::getenv("CHANGE_PARAMS")) {
    variants.clear();
    std::stringstream in(p);
    for (std::string v; std::getline(in, v, '|');) variants.push_back(v);
  }
  std::vector<int> ok(variants.size(), 0);
  int n = 0;
  for (int seed : seedList(std::getenv("CHANGE_SEEDS"), {1, 2, 3, 4})) {
    TraverseSetup s = changeSetup(seed);
    ChangeStart c;
    if (!changeStart(s, controller, c)) continue;
    ++n;
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const Replay r = replayChange(c, s.model, trace, variants[k]);
      ok[k] += r.succeeded;
      std::printf("seed %d %s {%s} at t %.1f: %s %.2f s speed %.2f (%s) %s\n", seed, c.controller.c_str(),
                  variants[k].c_str(), c.handover.t, r.succeeded ? "OK" : r.fell ? "FELL" : "FAIL", r.duration,
                  r.max_speed_ratio, r.max_speed_joint.c_str(), r.message.c_str());
      std::fflush(stdout);
    }
  }
  for (std::size_t k = 0; k < variants.size(); ++k)
    std::printf("%s {%s}: %d of %d\n", controller.c_str(), variants[k].c_str(), ok[k], n);
}

}  // namespace
}  // namespace mloco::locomotion::supervisor
