// `mloco calibrate`: measures the planner's mode models from the controllers in physics (each
// ground mode on standard patches, the branch mode on gaps of growing spacing) and writes them as a
// modes file (planner/default_modes.yaml is produced this way), with a table and optional JSON.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/progress.hpp"
#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "locomotion/calibration/mode_calibration.hpp"

namespace mloco::apps {
namespace {

namespace cal = locomotion::calibration;

struct CalibrateOptions {
  std::string out;
  std::string robot;
  int runs = 5;
  std::uint32_t seed = 1;
  bool quick = false;
  bool no_brachiation = false;
  bool no_ground = false;
  bool no_transitions = false;
  bool passage_only = false;
  std::vector<std::string> modes{"biped", "quadruped"};
  bool json = false;
};

nlohmann::json toJson(const cal::Measure& m) {
  return {{"value", m.value}, {"runs", m.runs}, {"succeeded", m.succeeded}, {"how", m.note}};
}

nlohmann::json toJson(const cal::Calibration& c) {
  nlohmann::json j;
  j["episodes"] = c.episodes;
  for (const auto& g : c.ground)
    j["ground"].push_back({{"mode", g.mode},
                           {"flat_speed", toJson(g.flat_speed)},
                           {"rough_speed", toJson(g.rough_speed)},
                           {"turn_rate", toJson(g.turn_rate)},
                           {"max_slope", toJson(g.max_slope)},
                           {"max_step", toJson(g.max_step)},
                           {"passage", toJson(g.passage)}});
  for (const auto& b : c.branch)
    j["branch"].push_back({{"style", b.style},
                           {"reach", toJson(b.reach)},
                           {"gap_time", toJson(b.gap_time)},
                           {"speed", toJson(b.speed)},
                           {"trials", toJson(b.trials)},
                           {"max_branch_radius", b.max_branch_radius}});
  for (const auto& t : c.transitions)
    j["transitions"].push_back({{"from", t.from}, {"to", t.to}, {"time", toJson(t.time)}});
  if (c.grasp_min.measured()) j["grasp_height"] = {toJson(c.grasp_min), toJson(c.grasp_max)};
  return j;
}

void row(const std::string& what, const cal::Measure& m, const char* unit) {
  if (!m.measured()) return;
  std::printf("  %-22s %9.3f %-6s %3d/%-3d  %s\n", what.c_str(), m.value, unit, m.succeeded, m.runs,
              m.note.c_str());
}

void printTable(const cal::Calibration& c) {
  std::printf("%-24s %9s %-6s %7s  %s\n", "figure", "value", "unit", "reached", "how");
  for (const auto& g : c.ground) {
    std::printf("%s\n", g.mode.c_str());
    row("speed, flat", g.flat_speed, "m/s");
    row("speed, rough", g.rough_speed, "m/s");
    row("turn rate", g.turn_rate, "rad/s");
    row("largest slope", g.max_slope, "rad");
    row("largest step", g.max_step, "m");
    row("passage", g.passage, "m");
  }
  for (const auto& b : c.branch) {
    std::printf("brachiation, %s\n", b.style.c_str());
    row("reach", b.reach, "m");
    row("time per gap", b.gap_time, "s");
    row("speed", b.speed, "m/s");
    row("trials per gap", b.trials, "");
  }
  if (c.grasp_min.measured()) {
    std::printf("getting onto a branch\n");
    row("lowest branch", c.grasp_min, "m");
    row("highest branch", c.grasp_max, "m");
  }
  if (!c.transitions.empty()) std::printf("changes of mode\n");
  for (const auto& t : c.transitions) row(t.from + " -> " + t.to, t.time, "s");
  std::printf("%d episodes and trials\n", c.episodes);
}

std::string commandLine(const CalibrateOptions& o) {
  std::string s = "mloco calibrate --runs " + std::to_string(o.runs) + " --seed " + std::to_string(o.seed);
  if (o.quick) s += " --quick";
  if (o.no_brachiation) s += " --no-brachiation";
  if (o.no_ground) s += " --no-ground";
  if (o.no_transitions) s += " --no-transitions";
  if (o.passage_only) s += " --passage-only";
  return s;
}

int runCalibrate(const CalibrateOptions& o) {
  if (!o.out.empty()) core::checkOutputFile(o.out, {o.robot}, "--out");
  cal::CalibrationOptions co;
  co.robot = o.robot;
  co.runs = o.runs;
  co.seed = o.seed;
  co.quick = o.quick;
  co.brachiation = !o.no_brachiation;
  co.transitions = !o.no_transitions;
  co.passage_only = o.passage_only;
  co.modes = o.no_ground ? std::vector<std::string>{} : o.modes;
  Progress progress("calibrating", 0);
  int done = 0;
  co.progress = [&](const std::string& what) {
    progress.message("episode " + std::to_string(++done) + ": " + what);
  };
  const cal::Calibration c = cal::calibrate(co);
  progress.finish();
  const std::string yaml = cal::toModesYaml(c, planner::ModeSet::defaults(), commandLine(o));
  if (o.json)
    std::cout << toJson(c).dump(2) << "\n";
  else
    printTable(c);
  try {
    planner::ModeSet::parse(yaml, "<calibrated modes>");  // what it writes, the planner must read
  } catch (const core::InputError& e) {
    throw core::Error(core::ExitCode::Internal,
                      std::string("the calibrated modes do not parse: ") + e.what());
  }
  if (!o.out.empty()) core::writeOutputFile(o.out, yaml);
  return 0;
}

}  // namespace

void addCalibrateCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* sub = app.add_subcommand(
      "calibrate", "measure the planner's mode models from the controllers and write a modes file");
  sub->add_option("--out", o->out, "write the modes file (YAML) here");
  sub->add_option("--robot", o->robot, "robot URDF; default: the embedded gorilla2");
  sub->add_option("--runs", o->runs, "seeded variations per patch")->check(CLI::Range(1, 100));
  sub->add_option("--seed", o->seed, "first seed of the variations");
  sub->add_option("--modes", o->modes, "ground modes to measure")
      ->delimiter(',')
      ->check(CLI::IsMember({"biped", "quadruped"}));
  sub->add_flag("--quick", o->quick, "flat and rough speeds only, on short patches");
  sub->add_flag("--no-brachiation", o->no_brachiation, "do not measure the branch mode");
  sub->add_flag("--no-ground", o->no_ground, "do not measure the ground modes");
  sub->add_flag("--no-transitions", o->no_transitions,
                "do not measure the grasp heights and the changes of mode");
  sub->add_flag("--passage-only", o->passage_only, "ground modes: measure the narrowest passage only");
  sub->add_flag("--json", o->json, "print the figures as JSON");
  commands.push_back({sub, [o] { return runCalibrate(*o); }});
}

}  // namespace mloco::apps
