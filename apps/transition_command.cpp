// `mloco transition`: one episode of a mode transition (biped <-> quadruped, lying -> quadruped,
// ground <-> hang) from its start posture, measured (duration, torque and joint-rate ratios) and
// optionally recorded and drawn (a replay page whose mode timeline marks the change, a strobe).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/progress.hpp"
#include "apps/replay_html.hpp"
#include "apps/report_table.hpp"
#include "apps/strobe_picture.hpp"
#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "locomotion/transitions/transition_run.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::apps {
namespace {

namespace tr = locomotion::transitions;

struct TransitionOptions {
  std::string from, to;
  std::string world;
  std::vector<double> at;  ///< X,Y
  double heading = 0.0;
  std::string branch;
  std::string lying = "front";
  double lying_turn = 0.0;  ///< [deg]
  std::uint32_t seed = 1;
  bool vary = false;
  double mass_scale = 1.0;
  double friction = 1.0;
  double tracker_noise = 0.0;
  double duration = 20.0;
  double then_walk = 0.0;
  std::string record;
  std::string out;
  bool json = false;
};

/// The flat open world of tests/data/flat_world.yaml (the same text).
const char* kFlatWorld = R"(name: flat
bounds: {min: [-20, -20], max: [20, 20]}
gravity: 9.81
timestep: 0.001
ground: {enabled: true, height: 0.0, friction: 1.0}
start: {mode: stand, position: [0, 0], yaw: 0}
)";

/// The world the pair runs in: --world, else the flat world for ground pairs and the default
/// world (with its branches) when a hang is involved.
world::WorldSpec worldOf(const TransitionOptions& o) {
  if (!o.world.empty()) return world::loadWorldFile(o.world);
  if (o.from == "hang" || o.to == "hang") return world::defaultWorld();
  return world::parseWorld(kFlatWorld, "<flat world>");
}

world::StartSpec::Lying lyingOf(const std::string& side) {
  if (side == "back") return world::StartSpec::Lying::Back;
  if (side == "left") return world::StartSpec::Lying::Left;
  if (side == "right") return world::StartSpec::Lying::Right;
  return world::StartSpec::Lying::Front;
}

tr::TransitionSetup makeSetup(const TransitionOptions& o) {
  if (!o.at.empty() && !o.branch.empty()) throw core::Error(core::ExitCode::Usage, "--at excludes --branch");
  if (o.from == o.to) throw core::Error(core::ExitCode::Usage, "--from and --to name the same mode");
  if (o.from == "hang" && !o.at.empty())
    throw core::Error(core::ExitCode::Usage, "--at applies to ground starts");
  tr::TransitionSetup s;
  s.from = o.from;
  s.to = o.to;
  if (tr::transitionModeName(o.from, o.to).empty())
    throw core::Error(core::ExitCode::Usage,
                      "there is no transition from " + o.from + " to " + o.to + " (not available yet)");
  s.world = worldOf(o);
  tr::Variation v;
  if (o.vary) v = tr::seededVariation(o.seed);
  const double mass = o.mass_scale * v.mass_scale;
  s.model = std::make_shared<robots::RobotModel>(mass != 1.0 ? robots::scaledDefaultRobot(mass)
                                                             : robots::defaultRobot());
  if (s.world.start && s.world.start->mode == world::StartSpec::Mode::Stand) {
    s.at = s.world.start->position;
    s.yaw = s.world.start->yaw;
  }
  if (o.at.size() == 2) s.at = Eigen::Vector2d(o.at[0], o.at[1]);
  s.at += v.offset;
  s.yaw += o.heading + v.yaw;
  s.lying = lyingOf(o.lying);
  if (o.lying_turn != 0.0 && o.from != "lying")
    throw core::Error(core::ExitCode::Usage, "--lying-turn needs --from lying");
  s.lying_turn = o.lying_turn * M_PI / 180.0;
  s.branch = o.branch;
  s.seed = o.seed;
  s.friction_scale = o.friction * v.friction_scale;
  s.tracker_noise = o.tracker_noise;
  s.duration = o.duration;
  s.record = !o.record.empty() || !o.out.empty();
  if (o.then_walk > 0.0) {
    if (o.to == "hang") throw core::Error(core::ExitCode::Usage, "--then-walk needs --to biped or quadruped");
    s.then_mode = o.to;
    s.then_goal.heading = s.yaw;
    s.then_goal.distance = o.then_walk;
    s.then_duration = 30.0;
  }
  return s;
}

nlohmann::json makeReport(const TransitionOptions& o, const tr::TransitionSetup& s,
                          const tr::TransitionResult& r) {
  nlohmann::json j;
  j["from"] = r.from;
  j["to"] = r.to;
  j["mode"] = r.mode;
  j["succeeded"] = r.succeeded;
  j["duration"] = r.duration;
  j["fell"] = r.fell;
  j["fall_cause"] = r.fall_cause;
  j["diverged"] = r.diverged;
  j["max_torque_ratio"] = r.max_torque_ratio;
  j["max_torque_joint"] = r.max_torque_joint;
  j["max_speed_ratio"] = r.max_speed_ratio;
  j["max_speed_joint"] = r.max_speed_joint;
  j["over_speed_share"] = r.over_speed_share;
  j["max_desired_rate_ratio"] = r.max_desired_rate_ratio;
  j["final_com"] = {r.final_com.x(), r.final_com.y(), r.final_com.z()};
  j["message"] = r.message;
  if (!s.then_mode.empty()) {
    j["then_mode"] = s.then_mode;
    j["then_ok"] = r.then_ok;
    j["then_distance"] = r.then_distance;
    j["then_message"] = r.then_message;
  }
  j["seed"] = o.seed;
  j["mass"] = s.model->totalMass();
  j["friction_scale"] = s.friction_scale;
  j["start"] = {s.at.x(), s.at.y(), s.yaw};
  j["world"] = s.world.source.empty() ? s.world.name : s.world.source;
  j["episode_time"] = r.episode_time;
  j["wall_time"] = r.wall_time;
  j["real_time_factor"] = r.wall_time > 0.0 ? r.episode_time / r.wall_time : 0.0;
  if (!o.record.empty()) j["recording"] = o.record;
  return j;
}

void printTable(const nlohmann::json& j) {
  const auto row = tableRow;
  const auto num = fixed3;
  row("transition", j["from"].get<std::string>() + " -> " + j["to"].get<std::string>() + " (" +
                        j["mode"].get<std::string>() + ")");
  row("succeeded", j["succeeded"].get<bool>() ? "yes" : "no");
  row("duration", num(j["duration"], " s"));
  row("fell", j["fell"].get<bool>() ? "yes: " + j["fall_cause"].get<std::string>() : "no");
  row("max torque / effort",
      num(j["max_torque_ratio"], " (") + j["max_torque_joint"].get<std::string>() + ")");
  row("max rate / limit", num(j["max_speed_ratio"], " (") + j["max_speed_joint"].get<std::string>() + ")");
  row("steps over a rate limit", num(100.0 * j["over_speed_share"].get<double>(), " %"));
  if (j.contains("then_mode"))
    row("then", j["then_mode"].get<std::string>() + (j["then_ok"].get<bool>() ? " ok, " : " FAILED, ") +
                    num(j["then_distance"], " m: ") + j["then_message"].get<std::string>());
  row("wall time", num(j["wall_time"], " s") + " (" + num(j["real_time_factor"], "x real time)"));
  row("message", j["message"].get<std::string>());
}

void writeOutputs(const TransitionOptions& o, const tr::TransitionResult& r, const nlohmann::json& report) {
  namespace fs = std::filesystem;
  if (!o.record.empty()) r.recorder->write(o.record);
  if (o.out.empty()) return;
  core::createOutputDirectory(o.out, "--out");
  const fs::path dir(o.out);
  core::writeOutputFile((dir / "report.json").string(), report.dump(2) + "\n");
  r.recorder->write((dir / "transition.bin").string());
  StrobeOptions so;
  so.instants = 10;
  writeStrobe(r.recorder->recording(), so, (dir / "strobe.png").string());
  so.view = StrobeView::Front;
  writeStrobe(r.recorder->recording(), so, (dir / "strobe_front.png").string());
  writeReplayHtml(r.recorder->recording(), (dir / "replay.html").string());
}

int runTransitionCommand(const TransitionOptions& o) {
  if (!o.record.empty()) core::checkOutputFile(o.record, {o.world}, "--record");
  if (!o.out.empty())
    core::checkOutputDirectory(
        o.out, {"report.json", "transition.bin", "strobe.png", "strobe_front.png", "replay.html"},
        {o.world, o.record}, "--out");
  const tr::TransitionSetup setup = makeSetup(o);
  Progress progress("simulated s", static_cast<long>(std::ceil(setup.duration)));
  const tr::TransitionResult r =
      tr::runTransition(setup, [&](double t) { progress.update(static_cast<long>(t)); });
  progress.finish();
  const nlohmann::json report = makeReport(o, setup, r);
  if (o.json)
    std::cout << report.dump(2) << "\n";
  else
    printTable(report);
  writeOutputs(o, r, report);
  if (r.diverged) return static_cast<int>(core::ExitCode::Diverged);
  if (!r.succeeded || (!setup.then_mode.empty() && !r.then_ok)) {
    std::fflush(stdout);
    std::cerr << "mloco transition: " << (r.succeeded ? r.then_message : r.message) << "\n";
    return static_cast<int>(core::ExitCode::Failure);
  }
  return 0;
}

}  // namespace

void addTransitionCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<TransitionOptions>();
  CLI::App* sub =
      app.add_subcommand("transition", "change mode: biped, quadruped, hang, or get up from lying");
  const std::vector<std::string> from{"biped", "quadruped", "hang", "lying"},
      to{"biped", "quadruped", "hang"};
  sub->add_option("--from", o->from, "biped, quadruped, hang or lying")
      ->required()
      ->check(CLI::IsMember(from));
  sub->add_option("--to", o->to, "biped, quadruped or hang")->required()->check(CLI::IsMember(to));
  sub->add_option("--world", o->world,
                  "world file (YAML); default: a flat world (tests/data/flat_world.yaml), or the embedded "
                  "world for hang");
  sub->add_option("--at", o->at, "ground start X,Y [m]; default: the world's stand start or 0,0")
      ->delimiter(',')
      ->expected(2);
  sub->add_option("--heading", o->heading, "ground start heading [rad]")->check(CLI::Range(-7.0, 7.0));
  sub->add_option("--branch", o->branch, "the branch to hang from or reach (default: the world's first)");
  sub->add_option("--lying", o->lying, "from lying: back, front, left or right (that side down)")
      ->check(CLI::IsMember({"back", "front", "left", "right"}));
  sub->add_option("--lying-turn", o->lying_turn,
                  "from lying: the body turned further about its long axis [deg], towards its left side "
                  "(negative: its right)")
      ->check(CLI::Range(-90.0, 90.0));
  sub->add_option("--seed", o->seed, "random seed of the episode");
  sub->add_flag("--vary", o->vary,
                "vary mass (x0.9-1.1), friction (x0.6-1.2), start (+-5 cm, +-10 deg) by the seed");
  sub->add_option("--mass-scale", o->mass_scale, "scale every link mass and inertia")
      ->check(CLI::Range(0.5, 2.0));
  sub->add_option("--friction-scale", o->friction, "scale the ground friction")->check(CLI::Range(0.05, 5.0));
  sub->add_option("--tracker-noise", o->tracker_noise, "tracker noise per axis [m]")
      ->check(CLI::Range(0.0, 0.1));
  sub->add_option("--duration", o->duration, "simulated time at most [s]")->check(CLI::Range(0.01, 600.0));
  sub->add_option("--then-walk", o->then_walk, "after the transition, walk this far in the new mode [m]")
      ->check(CLI::Range(0.0, 20.0));
  sub->add_option("--record", o->record, "write a recording of the episode");
  sub->add_option("--out", o->out,
                  "write the recording, side and front strobes and a replay page into this directory");
  sub->add_flag("--json", o->json, "print the report as JSON");
  commands.push_back({sub, [o] { return runTransitionCommand(*o); }});
}

}  // namespace mloco::apps
