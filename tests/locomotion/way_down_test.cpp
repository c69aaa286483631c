// The change off the last branch of a traverse's brachiation (hang_to_quadruped from the one-hand
// hang the last catch leaves), replayed alone from a snapshot of the traverse where it starts
// (TraverseSetup::at_way_down): the traverse runs up to the way down once, the replay runs only the
// way down, in a simulation built as the episode's. The DISABLED_ dev loop measures it over seeds
// and parameter variants (docs/transitions.md, "From a one-hand hang").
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
#include "locomotion/supervisor/supervisor.hpp"
#include "locomotion/transitions/hang_to_ground.hpp"
#include "locomotion/transitions/hang_transitions_params.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::supervisor {
namespace {

using transitions::HangToGround;
using transitions::HangToGroundParams;

/// The gate-course variation of `mloco traverse --seed N` (docs/supervisor.md).
TraverseSetup variedTraverse(const world::WorldSpec& world, int seed, const std::string& style) {
  TraverseSetup s;
  s.world = world;
  const double mass = seed > 1 ? 0.9 + 0.2 * ((7919 * seed % 100) / 99.0) : 1.0;
  s.model = std::make_shared<robots::RobotModel>(seed > 1 ? robots::scaledDefaultRobot(mass)
                                                           : robots::defaultRobot());
  s.friction_scale = seed > 1 ? 0.6 + 0.6 * ((104729 * seed % 100) / 99.0) : 1.0;
  s.seed = static_cast<std::uint32_t>(seed);
  s.brachiation_style = style;
  s.time_limit = 200.0;
  return s;
}

/// Runs the traverse up to its change off the last branch; false when it does not get there.
bool wayDownStart(TraverseSetup s, WayDownStart& out) {
  bool got = false;
  s.at_way_down = [&](const WayDownStart& w) {
    out = w;
    got = true;
    return true;
  };
  const TraverseResult r = traverse(s);
  if (!got) std::printf("  no way down: %s (%d trials)\n", r.message.c_str(), r.learning_trials);
  return got;
}

struct Replay {
  bool succeeded = false;
  bool fell = false;
  double duration = 0.0;
  std::string message;
  int hooks_at_start = -1;  ///< hooks holding the branch to come down from at the first tick
  double max_speed_ratio = 0.0;     ///< largest measured joint rate against its limit
  std::string max_speed_joint;
};

double rollOf(const RobotState& st) {
  const Eigen::Vector3d z = st.X_WBase.linear().col(2), y = st.X_WBase.linear().col(1);
  return std::atan2(z.dot(y) - z.z() * y.z(), z.z());
}

/// The way down alone from `w`, with `params`; `trace` prints the state every 0.1 s.
Replay replayWayDown(const WayDownStart& w, const std::shared_ptr<const robots::RobotModel>& model,
                     const HangToGroundParams& params, bool trace) {
  robots::RobotSimulation sim(w.world, *model, w.built_at, w.options);
  sim.restore(w.snapshot);
  ControlLoop loop(sim);
  HangToGround mode(w.controller == "hang_to_quadruped", params);
  if (!w.goal.branches.empty()) mode.setBranch(w.goal.branches.back());
  if (w.goal.has_target) mode.setLandingTarget(w.goal.target);
  ModeContext context;
  context.model = model.get();
  context.world = &w.world;
  context.dt = w.world.timestep;
  mode.configure(context);
  loop.switchTo(mode, w.handover);
  double next = 0.0;
  int hooks_at_start = -1;
  const int mode_branch = w.goal.branches.empty() ? -1 : w.goal.branches.back();
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult& r) {
    const RobotState& st = loop.state();
    if (hooks_at_start < 0) {
      hooks_at_start = 0;
      for (const auto& h : st.hooks) hooks_at_start += h.holding() && h.held_branch == mode_branch;
    }
    if (trace && st.t >= next) {
      next = st.t + 0.1;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      int soles = 0;
      for (const auto& e : st.end_effectors)
        if (e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact)
          c += e.X_WE.translation(), ++soles;
      if (soles) c /= soles;
      const Eigen::Matrix3d R = st.X_WBase.linear();
      const Eigen::Vector3d d = R.transpose() * (st.com - c), v = R.transpose() * st.com_velocity;
      std::printf("  t %.2f %-8s roll %+.2f pitch %+.2f yaw %+.2f soles %d hold %d%d com-soles x %+.3f y %+.3f"
                  " v x %+.2f y %+.2f com %.2f %.2f %.2f\n",
                  st.t - w.handover.t, mode.phase().c_str(), rollOf(st),
                  std::atan2(R(0, 2), R(2, 2)), std::atan2(R(1, 0), R(0, 0)), soles,
                  st.hook(robots::Side::Left).holding(), st.hook(robots::Side::Right).holding(),
                  soles ? d.x() : 0.0, soles ? d.y() : 0.0, v.x(), v.y(), st.com.x(), st.com.y(),
                  st.com.z());
    }
    return r.status == ModeStatus::Succeeded ? TickAction::Stop : TickAction::Continue;
  };
  JointRateMeter rates;
  rates.qd = Eigen::VectorXd::Zero(model->dof());  // the meter reads into it every step
  hooks.after_step = [&](const world::StepResult&) { rates.update(sim); };
  loop.run(w.handover.t + 16.0, hooks);
  Replay out;
  const ModeResult& r = mode.result();
  out.succeeded = r.status == ModeStatus::Succeeded;
  out.fell = r.failed() && r.reason == FailureReason::Fell;
  out.duration = sim.time() - w.handover.t;
  out.message = r.message;
  out.hooks_at_start = hooks_at_start;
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

TEST(WayDown, SideHandComesDownFromTheLastCatchOverTheDitch) {
  // Side-hand over worlds/ditch.yaml (seeds 1 and 2 of the gate-course variation): the last catch
  // leaves the robot swinging sideways on one hand from the far bank's branch, its soles reaching
  // the ground at the swing's bottom. The way down (legs tucked in the wait, the widened stance,
  // the balance across the trunk) lands and places the knuckles; before, it tipped over in both.
  const world::WorldSpec ditch = world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/worlds/ditch.yaml");
  int ok = 0;
  for (int seed : {1, 2}) {
    TraverseSetup s = variedTraverse(ditch, seed, "sidehand");
    s.from = {-1.0, 0.0};
    s.to = {2.5, 0.0};
    WayDownStart w;
    ASSERT_TRUE(wayDownStart(s, w)) << "seed " << seed;
    EXPECT_EQ(w.controller, "hang_to_quadruped");
    const Replay r = replayWayDown(w, s.model, transitions::HangTransitionsParams::defaults().hang_to_ground, false);
    EXPECT_EQ(r.hooks_at_start, 1) << "seed " << seed;  // one hand on the last branch: the catch
    EXPECT_TRUE(r.succeeded) << "seed " << seed << ": " << r.message;
    EXPECT_FALSE(r.fell) << "seed " << seed << ": " << r.message;
    std::printf("seed %d: %s %.2f s, joint rates at most %.2f of their limits (%s)\n", seed,
                r.succeeded ? "landed" : "failed", r.duration, r.max_speed_ratio, r.max_speed_joint.c_str());
    ok += r.succeeded;
  }
  EXPECT_EQ(ok, 2);
}

/// WAYDOWN_WORLD (default | ditch), WAYDOWN_STYLE, WAYDOWN_SEEDS (1,2,..), WAYDOWN_PARAMS (YAML
/// hang_to_ground overrides, variants separated by '|'), WAYDOWN_TRACE.
TEST(WayDownDev, DISABLED_ReplayOverSeeds) {
  const char* which = std::getenv("WAYDOWN_WORLD");
  const bool ditch = which && std::string(which) == "ditch";
  const world::WorldSpec world =
      ditch ? world::loadWorldFile(std::string(MLOCO_SOURCE_DIR) + "/worlds/ditch.yaml") : world::defaultWorld();
  const char* style = std::getenv("WAYDOWN_STYLE");
  std::vector<std::string> variants{""};
  if (const char* p = std::getenv("WAYDOWN_PARAMS")) {
    variants.clear();
    std::stringstream in(p);
    for (std::string v; std::getline(in, v, '|');) variants.push_back(v);
  }
  const bool trace = std::getenv("WAYDOWN_TRACE") != nullptr;
  std::vector<int> ok(variants.size(), 0);
  int n = 0;
  for (int seed : seedList(std::getenv("WAYDOWN_SEEDS"), {1, 2, 3, 4})) {
    TraverseSetup s = variedTraverse(world, seed, style ? style : "sidehand");
    s.from = ditch ? Eigen::Vector2d(-1.0, 0.0) : Eigen::Vector2d(-7.0, 0.0);
    s.to = ditch ? Eigen::Vector2d(2.5, 0.0) : Eigen::Vector2d(7.0, 0.0);
    WayDownStart w;
    if (!wayDownStart(s, w)) continue;
    ++n;
    for (std::size_t k = 0; k < variants.size(); ++k) {
      auto params = transitions::HangTransitionsParams::defaults();
      if (!variants[k].empty())
        params = transitions::HangTransitionsParams::read(
            core::YamlNode::parse("hang_to_ground: {" + variants[k] + "}\n", "WAYDOWN_PARAMS"), params);
      const Replay r = replayWayDown(w, s.model, params.hang_to_ground, trace);
      ok[k] += r.succeeded;
      std::printf("seed %d variant %zu {%s}: %s %.2f s speed %.2f (%s) %s\n", seed, k, variants[k].c_str(),
                  r.succeeded ? "OK" : r.fell ? "FELL" : "FAIL", r.duration, r.max_speed_ratio,
                  r.max_speed_joint.c_str(), r.message.c_str());
      std::fflush(stdout);
    }
  }
  for (std::size_t k = 0; k < variants.size(); ++k)
    std::printf("variant %zu {%s}: %d of %d\n", k, variants[k].c_str(), ok[k], n);
}

}  // namespace
}  // namespace mloco::locomotion::supervisor
