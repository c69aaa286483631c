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
  hooks.before_step = [&](const ModeResult& r) {
    const RobotState& st = loop.state();
    if (trace && st.t >= next) {
      next = st.t + 0.1;
      const Eigen::Matrix3d R = st.X_WBase.linear();
      int soles = 0, knuckles = 0;
      for (const auto& e : st.end_effectors) {
        soles += e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact;
        knuckles += e.effector->kind == robots::EndEffectorKind::Knuckle && e.contact.in_contact;
      }
      std::printf("  t %.2f %-14s x %+.2f %+.2f %+.2f | z %+.2f %+.2f %+.2f soles %d knuckles %d com %.2f %.2f %.2f\n",
                  st.t - c.handover.t, phaseOf(*mode).c_str(), R(0, 0), R(1, 0), R(2, 0), R(0, 2),
                  R(1, 2), R(2, 2), soles, knuckles, st.com.x(), st.com.y(), st.com.z());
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

/// CHANGE_CONTROLLER (a prefix: hang_to_ default, get_up), CHANGE_SEEDS (1,2,..), CHANGE_TRACE,
/// CHANGE_PARAMS (the way down: hang_to_ground overrides in YAML, variants separated by '|').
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
    TraverseSetup s = variedTraverse(world::defaultWorld(), seed);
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
