// `mloco traverse`: the supervisor plans a route across the world's environment map and runs it in
// one physics episode, each stretch in its mode and each change of mode by its transition
// controller; a table (or JSON) of the legs, and with --out the route picture with the executed
// track over it, a replay page, a strobe and the report.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/progress.hpp"
#include "apps/replay_html.hpp"
#include "apps/route_picture.hpp"
#include "apps/strobe_picture.hpp"
#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "locomotion/supervisor/supervisor.hpp"
#include "robots/robot_variants.hpp"
#include "world/environment_map.hpp"
#include "world/world_file.hpp"

namespace mloco::apps {
namespace {

namespace sv = locomotion::supervisor;

struct TraverseOptions {
  std::string world;
  std::string plan_world;
  std::vector<double> from, to;
  std::string modes;
  std::uint32_t seed = 1;
  double time_limit = 600.0;
  double mass_scale = 1.0;
  double friction = 1.0;
  std::vector<double> push;  ///< FORCE,DURATION,AT
  std::string style = "sidehand";
  bool single_style = false;
  std::string record;
  std::string out;
  bool json = false;
};

sv::TraverseSetup makeSetup(const TraverseOptions& o) {
  sv::TraverseSetup s;
  s.world = o.world.empty() ? world::defaultWorld() : world::loadWorldFile(o.world);
  if (!o.plan_world.empty()) s.plan_world = world::loadWorldFile(o.plan_world);
  s.model = std::make_shared<robots::RobotModel>(
      o.mass_scale != 1.0 ? robots::scaledDefaultRobot(o.mass_scale) : robots::defaultRobot());
  s.from = Eigen::Vector2d(o.from[0], o.from[1]);
  s.to = Eigen::Vector2d(o.to[0], o.to[1]);
  if (!o.modes.empty()) s.modes = planner::ModeSet::loadFile(o.modes);
  s.seed = o.seed;
  s.time_limit = o.time_limit;
  s.friction_scale = o.friction;
  s.brachiation_style = o.style;
  s.other_style = !o.single_style;
  if (!o.push.empty()) {
    if (!(o.push[1] > 0.0) || !(o.push[2] >= 0.0) || !(std::abs(o.push[0]) <= 2000.0))
      throw core::Error(core::ExitCode::Usage,
                        "--push expects FORCE,DURATION,AT with |FORCE| <= 2000 N, DURATION > 0 and AT >= 0");
    s.push = locomotion::walking::Push{o.push[0], o.push[1], o.push[2]};
    if (o.push.size() == 4) s.push_angle = o.push[3] * M_PI / 180.0;
  }
  s.record = !o.record.empty() || !o.out.empty();
  return s;
}

nlohmann::json reportJson(const sv::TraverseResult& r) {
  nlohmann::json j;
  j["reached"] = r.reached;
  j["message"] = r.message;
  j["planned_time"] = r.planned_time;
  j["executed_time"] = r.executed_time;
  j["replans"] = r.replans;
  j["falls"] = r.falls;
  j["missed_grasps"] = r.missed_grasps;
  j["blocked"] = r.blocked;
  j["learning_trials"] = r.learning_trials;
  j["segments"] = nlohmann::json::array();
  j["transitions"] = nlohmann::json::array();
  j["settles"] = nlohmann::json::array();
  for (const auto& leg : r.legs) {
    if (leg.kind == "segment")
      j["segments"].push_back({{"mode", leg.controller},
                               {"label", leg.label},
                               {"planned_time", leg.planned_time},
                               {"executed_time", leg.executed_time},
                               {"succeeded", leg.succeeded},
                               {"plan", leg.plan},
                               {"max_speed_ratio", leg.max_speed_ratio},
                               {"max_speed_joint", leg.max_speed_joint},
                               {"message", leg.message}});
    else if (leg.kind == "settle")
      j["settles"].push_back(
          {{"mode", leg.from}, {"duration", leg.executed_time}, {"succeeded", leg.succeeded},
           {"max_speed_ratio", leg.max_speed_ratio}, {"max_speed_joint", leg.max_speed_joint}});
    else
      j["transitions"].push_back({{"from", leg.from},
                                  {"to", leg.to},
                                  {"controller", leg.controller},
                                  {"succeeded", leg.succeeded},
                                  {"duration", leg.executed_time},
                                  {"planned_time", leg.planned_time},
                                  {"max_speed_ratio", leg.max_speed_ratio},
                                  {"max_speed_joint", leg.max_speed_joint},
                                  {"message", leg.message}});
  }
  j["events"] = nlohmann::json::array();
  for (const auto& e : r.events)
    j["events"].push_back({{"time", e.time}, {"what", e.what}, {"text", e.text}});
  j["final_position"] = {r.final_position.x(), r.final_position.y()};
  j["max_torque_ratio"] = r.max_torque_ratio;
  j["max_speed_ratio"] = r.max_speed_ratio;
  j["max_speed_joint"] = r.max_speed_joint;
  j["over_speed_share"] = r.over_speed_share;
  j["wall_time"] = r.wall_time;
  if (!r.plans.empty()) j["route"] = planner::routeToJson(r.plans.front());
  return j;
}

void printTable(const sv::TraverseResult& r) {
  std::printf("%-3s %-11s %-40s %9s %9s  %s\n", "#", "kind", "leg", "plan [s]", "ran [s]", "result");
  int k = 0;
  for (const auto& leg : r.legs)
    std::printf("%-3d %-11s %-40s %9.2f %9.2f  %s\n", ++k, leg.kind.c_str(), leg.label.c_str(),
                leg.planned_time, leg.executed_time, leg.succeeded ? "done" : leg.message.c_str());
  std::printf(
      "%s: planned %.1f s, ran %.1f s (%.1f s wall); %d replans, %d falls, %d blocked, %d missed grasps, %d learning "
      "trials\n",
      r.reached ? "reached" : "NOT reached", r.planned_time, r.executed_time, r.wall_time, r.replans, r.falls, r.blocked,
      r.missed_grasps, r.learning_trials);
  if (!r.reached) std::printf("why: %s\n", r.message.c_str());
}

void writeOutputs(const TraverseOptions& o, const sv::TraverseSetup& s, const sv::TraverseResult& r,
                  const nlohmann::json& report) {
  namespace fs = std::filesystem;
  if (!o.record.empty() && r.recorder) r.recorder->write(o.record);
  if (o.out.empty()) return;
  core::createOutputDirectory(o.out, "--out");
  const fs::path dir(o.out);
  core::writeOutputFile((dir / "report.json").string(), report.dump(2) + "\n");
  const world::EnvironmentMap map = world::EnvironmentMap::fromWorld(s.world, 0.1);
  std::vector<std::string> names;
  for (const auto& m : s.modes.modes) names.push_back(m.name);
  RouteMarkers markers{s.from, s.to, std::nullopt, r.trace, {}};
  for (std::size_t k = 1; k < r.plans.size(); ++k) markers.replans.push_back(&r.plans[k]);
  writeRoutePicture(map, r.plans.empty() ? nullptr : &r.plans.front(), names, markers,
                    (dir / "route.png").string());
  if (!r.recorder) return;
  r.recorder->write((dir / "traverse.bin").string());
  StrobeOptions so;
  so.instants = 16;
  writeStrobe(r.recorder->recording(), so, (dir / "strobe.png").string());
  writeReplayHtml(r.recorder->recording(), (dir / "replay.html").string());
}

int runTraverse(const TraverseOptions& o) {
  if (!o.out.empty())
    core::checkOutputDirectory(o.out,
                               {"report.json", "route.png", "traverse.bin", "strobe.png", "replay.html"},
                               {o.world, o.plan_world, o.modes}, "--out");
  if (!o.record.empty()) core::checkOutputFile(o.record, {o.world, o.plan_world, o.modes}, "--record");
  sv::TraverseSetup setup = makeSetup(o);
  Progress progress("traverse", 0);
  setup.progress = [&](const std::string& leg, const std::string&, double to_go, double t) {
    char line[160];
    std::snprintf(line, sizeof line, "t %.1f s  %s  (%.2f m to go)", t, leg.c_str(), to_go);
    progress.message(line);
  };
  const sv::TraverseResult r = sv::traverse(setup);
  progress.finish();
  const nlohmann::json report = reportJson(r);
  if (o.json)
    std::cout << report.dump(2) << "\n";
  else
    printTable(r);
  writeOutputs(o, setup, r, report);
  if (r.reached) return 0;
  if (r.diverged) return static_cast<int>(core::ExitCode::Diverged);
  if (r.unreachable) return static_cast<int>(core::ExitCode::Unreachable);
  return static_cast<int>(core::ExitCode::Failure);
}

}  // namespace

void addTraverseCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<TraverseOptions>();
  CLI::App* sub = app.add_subcommand(
      "traverse", "plan a route across mixed terrain and traverse it in one physics episode");
  sub->add_option("--world", o->world, "world file (YAML); default: the embedded world");
  sub->add_option("--plan-world", o->plan_world,
                  "plan on this world's map but simulate --world (a map out of date); default: --world");
  sub->add_option("--from", o->from, "start X,Y [m]")->delimiter(',')->expected(2)->required();
  sub->add_option("--to", o->to, "goal X,Y [m]")->delimiter(',')->expected(2)->required();
  sub->add_option("--modes", o->modes, "mode models YAML (default: planner/default_modes.yaml)");
  sub->add_option("--seed", o->seed, "random seed of the plan and the episode");
  sub->add_option("--time-limit", o->time_limit, "simulated time at most [s]")
      ->check(CLI::Range(1.0, 36000.0));
  sub->add_option("--mass-scale", o->mass_scale, "scale every link mass and inertia")
      ->check(CLI::Range(0.5, 2.0));
  sub->add_option("--friction", o->friction, "scale the ground friction")->check(CLI::Range(0.05, 5.0));
  sub->add_option("--push", o->push,
                  "push the trunk (a recovery test): FORCE [N],DURATION [s],AT [s][,ANGLE [deg] from the "
                  "robot's heading, default 90 = to its left]")
      ->delimiter(',')
      ->expected(3, 4);
  sub->add_option("--style", o->style,
                  "brachiation style of the branch legs, rehearsed first (the other one when it does not learn)")
      ->check(CLI::IsMember({"overhand", "sidehand"}));
  sub->add_flag("--single-style", o->single_style, "rehearse branch legs in --style only");
  sub->add_option("--record", o->record, "write a recording of the episode");
  sub->add_option("--out", o->out, "write the report, route picture, recording, strobe and replay page here");
  sub->add_flag("--json", o->json, "print the report as JSON");
  commands.push_back({sub, [o] { return runTraverse(*o); }});
}

}  // namespace mloco::apps
