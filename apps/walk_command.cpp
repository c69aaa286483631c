// `mloco walk`: one walking episode of a ground mode (biped or quadruped) from a standing start to
// a goal point or along a heading, measured (speed, turn rate, cost of transport, torque and joint
// rate ratios, footsteps) and optionally pushed, recorded and drawn.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command.hpp"
#include "apps/plot.hpp"
#include "apps/progress.hpp"
#include "apps/replay_html.hpp"
#include "apps/report_table.hpp"
#include "apps/strobe_picture.hpp"
#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "locomotion/quadruped/quadruped_learning.hpp"
#include "locomotion/walking/walk_run.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::apps {
namespace {

namespace wk = locomotion::walking;

struct WalkOptions {
  std::string mode = "quadruped";
  std::string world;
  std::vector<double> start;  ///< X,Y[,HEADING]
  std::vector<double> to;     ///< X,Y
  double distance = std::nan("");  ///< NaN: not given; negative: backward
  double heading = std::nan("");
  double final_heading = std::nan("");
  double speed = 0.0;
  double duration = 60.0;
  std::uint32_t seed = 1;
  double mass_scale = 1.0;
  double friction = 1.0;
  double tracker_noise = 0.0;
  std::vector<double> push;  ///< N,DURATION,AT
  std::string record;
  std::string out;
  bool json = false;
  bool learn = false;
  double target_speed = 0.25;
  double r0 = 1.0;
};

/// The posture each ground mode starts in (a named posture of the robot's semantics).
std::string startPosture(const std::string& mode) {
  return mode == "quadruped" ? "knuckle_stance" : "";
}

wk::WalkSetup makeSetup(const WalkOptions& o) {
  if (o.to.empty() && std::isnan(o.distance))
    throw core::Error(core::ExitCode::Usage, "walk needs a goal: --to X,Y or --distance D");
  if (!o.to.empty() && (!std::isnan(o.distance) || std::isfinite(o.heading)))
    throw core::Error(core::ExitCode::Usage, "--to excludes --distance and --heading");
  if (o.distance < 0.0 && o.mode != "quadruped")
    throw core::Error(core::ExitCode::Usage,
                      "backward (--distance < 0) is implemented for --mode quadruped only");
  if (o.start.size() == 1 || o.start.size() > 3)
    throw core::Error(core::ExitCode::Usage, "--start expects X,Y or X,Y,HEADING");
  if (!o.push.empty() && (!(o.push[1] > 0.0) || !(o.push[2] >= 0.0)))
    throw core::Error(core::ExitCode::Usage,
                      "--push expects FORCE,DURATION,AT with DURATION > 0 and AT >= 0");
  wk::WalkSetup s;
  s.world = o.world.empty() ? world::defaultWorld() : world::loadWorldFile(o.world);
  s.model = std::make_shared<robots::RobotModel>(
      o.mass_scale != 1.0 ? robots::scaledDefaultRobot(o.mass_scale) : robots::defaultRobot());
  s.mode = o.mode;
  s.posture = startPosture(o.mode);
  if (s.world.start && s.world.start->mode == world::StartSpec::Mode::Stand) {
    s.start = s.world.start->position;
    s.start_yaw = s.world.start->yaw;
  }
  if (o.start.size() >= 2) s.start = Eigen::Vector2d(o.start[0], o.start[1]);
  if (o.start.size() == 3) s.start_yaw = o.start[2];
  s.goal.has_target = !o.to.empty();
  if (s.goal.has_target) s.goal.target = Eigen::Vector2d(o.to[0], o.to[1]);
  s.goal.heading = std::isfinite(o.heading) ? o.heading : s.start_yaw;
  s.goal.distance = std::isnan(o.distance) ? 0.0 : o.distance;
  s.goal.final_heading = o.final_heading;
  s.goal.speed = o.speed;
  s.duration = o.duration;
  s.seed = o.seed;
  s.friction_scale = o.friction;
  s.tracker_noise = o.tracker_noise;
  if (!o.push.empty()) s.push = wk::Push{o.push[0], o.push[1], o.push[2]};
  s.record = !o.record.empty() || !o.out.empty();
  return s;
}

nlohmann::json xy(const Eigen::Vector2d& p) {
  return {p.x(), p.y()};
}

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json makeReport(const WalkOptions& o, const wk::WalkSetup& s, const wk::WalkResult& r) {
  nlohmann::json j;
  j["mode"] = r.mode;
  j["reached"] = r.reached;
  j["fell"] = r.fell;
  j["fall_time"] = number(r.fall_time);
  j["fall_cause"] = r.fall_cause;
  j["diverged"] = r.diverged;
  j["distance"] = r.distance;
  j["path_length"] = r.path_length;
  j["duration"] = r.duration;
  j["mean_speed"] = r.mean_speed;
  j["direction"] = s.goal.distance < 0.0 ? "backward" : "forward";
  j["turn_rate"] = r.turn_rate;
  j["heading_change"] = r.heading_change;
  j["cost_of_transport"] = number(r.cost_of_transport);
  j["max_torque_ratio"] = r.max_torque_ratio;
  j["max_torque_joint"] = r.max_torque_joint;
  j["max_speed_ratio"] = r.max_speed_ratio;
  j["max_speed_joint"] = r.max_speed_joint;
  j["over_speed_share"] = r.over_speed_share;
  j["footsteps"] = r.footsteps;
  j["final_position"] = xy(r.final_position);
  j["final_heading"] = r.final_heading;
  j["goal_error"] = number(r.goal_error);
  j["max_tilt"] = r.max_tilt;
  j["wall_time"] = r.wall_time;
  j["real_time_factor"] = r.wall_time > 0.0 ? r.duration / r.wall_time : 0.0;
  j["message"] = r.message;
  j["seed"] = o.seed;
  j["mass"] = s.model->totalMass();
  j["friction_scale"] = o.friction;
  j["world"] = s.world.source.empty() ? s.world.name : s.world.source;
  j["start"] = {s.start.x(), s.start.y(), s.start_yaw};
  if (s.push) j["push_impulse"] = s.push->impulse();
  if (!o.record.empty()) j["recording"] = o.record;
  return j;
}

void printTable(const nlohmann::json& j) {
  const auto row = tableRow;
  const auto num = fixed3;
  row("mode", j["mode"].get<std::string>());
  row("reached", j["reached"].get<bool>() ? "yes" : "no");
  row("fell", j["fell"].get<bool>()
                  ? "yes at " + num(j["fall_time"].get<double>(), " s: ") + j["fall_cause"].get<std::string>()
                  : "no");
  row("distance", num(j["distance"], " m"));
  row("duration", num(j["duration"], " s"));
  row("mean speed", num(j["mean_speed"], " m/s"));
  row("direction", j["direction"].get<std::string>());
  row("turn rate", num(j["turn_rate"], " rad/s"));
  row("cost of transport", j["cost_of_transport"].is_null() ? "-" : num(j["cost_of_transport"], ""));
  row("max torque / effort",
      num(j["max_torque_ratio"], " (") + j["max_torque_joint"].get<std::string>() + ")");
  row("max rate / limit", num(j["max_speed_ratio"], " (") + j["max_speed_joint"].get<std::string>() + ")");
  row("steps over a rate limit", num(100.0 * j["over_speed_share"].get<double>(), " %"));
  row("footsteps", std::to_string(j["footsteps"].get<int>()));
  const auto& p = j["final_position"];
  row("final position", num(p[0], ", ") + num(p[1], " m"));
  row("final heading", num(j["final_heading"], " rad"));
  if (!j["goal_error"].is_null()) row("goal error", num(j["goal_error"], " m"));
  row("max trunk tilt", num(j["max_tilt"], " rad"));
  row("wall time", num(j["wall_time"], " s") + " (" + num(j["real_time_factor"], "x real time)"));
  if (!j["message"].get<std::string>().empty()) row("message", j["message"].get<std::string>());
}

void writePlots(const std::filesystem::path& dir, const std::vector<wk::WalkSample>& samples,
                const robots::RobotModel& model) {
  PlotSpec c;
  c.title = "COM and centre of pressure of the support";
  c.x_label = "time [s]";
  c.y_label = "position [m]";
  const char* axis[2] = {"x", "y"};
  for (int a = 0; a < 2; ++a) {
    Series com, cop;
    com.label = std::string("COM ") + axis[a];
    cop.label = std::string("COP ") + axis[a];
    for (const auto& s : samples) {
      com.points.emplace_back(s.t, s.com[a]);
      cop.points.emplace_back(s.t, s.cop[a]);
    }
    c.series.push_back(com);
    c.series.push_back(cop);
  }
  writePlot(c, (dir / "com_cop.png").string());
  PlotSpec t;
  t.title = "joint torques";
  t.x_label = "time [s]";
  t.y_label = "torque [N m]";
  for (int k = 0; k < model.dof(); ++k) {
    Series s;
    s.label = model.joints()[model.movableJoints()[k]].name;
    for (const auto& sample : samples)
      if (sample.tau.size() == model.dof()) s.points.emplace_back(sample.t, sample.tau[k]);
    t.series.push_back(s);
  }
  writePlot(t, (dir / "torques.png").string());
}

void writeOutputs(const WalkOptions& o, const wk::WalkSetup& s, const wk::WalkResult& r,
                  const std::vector<wk::WalkSample>& samples, const nlohmann::json& report) {
  namespace fs = std::filesystem;
  if (!o.record.empty()) r.recorder->write(o.record);
  if (o.out.empty()) return;
  core::createOutputDirectory(o.out, "--out");
  const fs::path dir(o.out);
  core::writeOutputFile((dir / "report.json").string(), report.dump(2) + "\n");
  r.recorder->write((dir / "walk.bin").string());
  StrobeOptions so;
  so.instants = 12;
  writeStrobe(r.recorder->recording(), so, (dir / "strobe.png").string());
  writeReplayHtml(r.recorder->recording(), (dir / "replay.html").string());
  writePlots(dir, samples, *s.model);
}

namespace qd = locomotion::quadruped;

/// --learn: the quadruped's lift activation learned from short straight trials (the paper's
/// Newton-Raphson learner) until the speed made good reaches --target-speed.
qd::GaitLearningResult learnGait(const WalkOptions& o, const wk::WalkSetup& setup) {
  qd::GaitLearningSetup g;
  g.walk = setup;
  g.target_speed = o.target_speed;
  Progress progress("trials", 0);
  const qd::GaitLearningResult r =
      qd::learnGait(g, Eigen::VectorXd::Constant(1, o.r0), [&](const core::TrialRecord& t) {
        char line[120];
        std::snprintf(line, sizeof line, "learning step %d trial %d (%s)", t.context.step,
                      t.context.trial + 1, core::toString(t.context.kind));
        progress.message(line);
      });
  progress.finish();
  return r;
}

nlohmann::json learningReport(const WalkOptions& o, const qd::GaitLearningResult& r) {
  nlohmann::json j;
  j["start"] = o.r0;
  j["target_speed"] = o.target_speed;
  // Learning ends at the first trial that makes the target good (a base or an exploring trial).
  j["status"] = r.search.succeeded ? "target reached" : core::toString(r.search.learning.status);
  j["succeeded"] = r.search.succeeded;
  j["steps"] = r.search.rows.empty() ? 0 : r.search.rows.back().context.step;
  j["trials"] = r.search.rows.size();
  j["coefficient"] = r.learned[0];
  j["speed"] = r.speed;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : r.search.rows)
    rows.push_back({{"step", row.context.step},
                    {"r", row.r.size() ? row.r[0] : 0.0},
                    {"speed", row.p.size() ? row.p[0] : 0.0},
                    {"success", row.success}});
  j["trials_table"] = rows;
  return j;
}

int runWalkCommand(const WalkOptions& o) {
  if (!o.record.empty()) core::checkOutputFile(o.record, {o.world}, "--record");
  if (!o.out.empty())
    core::checkOutputDirectory(
        o.out, {"report.json", "walk.bin", "strobe.png", "replay.html", "com_cop.png", "torques.png"},
        {o.world, o.record}, "--out");
  wk::WalkSetup setup = makeSetup(o);
  nlohmann::json learned;
  if (o.learn) {
    if (o.mode != "quadruped")
      throw core::Error(core::ExitCode::Usage, "--learn is implemented for --mode quadruped only");
    const qd::GaitLearningResult r = learnGait(o, setup);
    learned = learningReport(o, r);
    const Eigen::VectorXd c = r.coefficients;
    setup.factory = [c](const locomotion::ModeGoal& goal) {
      return std::make_unique<qd::QuadrupedController>(goal, qd::QuadrupedParams::defaults(), c);
    };
  }
  Progress progress("simulated s", static_cast<long>(std::ceil(setup.duration)));
  std::vector<wk::WalkSample> samples;
  const wk::WalkResult r = wk::runWalk(setup, o.out.empty() ? nullptr : &samples,
                                       [&](double t) { progress.update(static_cast<long>(t)); });
  progress.finish();
  nlohmann::json report = makeReport(o, setup, r);
  if (o.learn) report["learning"] = learned;
  if (o.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    if (o.learn)
      for (const auto& row : learned["trials_table"])
        std::printf("learning step %d: lift r %.3f -> speed made good %.3f m/s%s\n", row["step"].get<int>(),
                    row["r"].get<double>(), row["speed"].get<double>(),
                    row["success"].get<bool>() ? " (target)" : "");
    printTable(report);
  }
  writeOutputs(o, setup, r, samples, report);
  if (r.diverged) return static_cast<int>(core::ExitCode::Diverged);
  if (!r.reached) {
    std::fflush(stdout);
    std::cerr << "mloco walk: " << r.message << "\n";
    return static_cast<int>(core::ExitCode::Failure);
  }
  return 0;
}

}  // namespace

void addWalkCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<WalkOptions>();
  CLI::App* sub =
      app.add_subcommand("walk", "walk on the ground (biped or quadruped) to a point or along a heading");
  sub->add_option("--mode", o->mode, "biped or quadruped")->check(CLI::IsMember({"biped", "quadruped"}));
  sub->add_option("--world", o->world, "world file (YAML); default: the embedded world");
  sub->add_option("--start", o->start, "X,Y[,HEADING] [m, m, rad]; default: the world's stand start or 0,0")
      ->delimiter(',')
      ->expected(2, 3);
  sub->add_option("--to", o->to, "goal point X,Y [m]")->delimiter(',')->expected(2);
  sub->add_option("--distance", o->distance,
                  "walk this far along --heading [m] (0 = until --duration; negative: backward, "
                  "facing --heading)")
      ->check(CLI::Range(-1000.0, 1000.0));
  sub->add_option("--heading", o->heading, "direction faced and walked [rad]; default: the start heading")
      ->check(CLI::Range(-7.0, 7.0));
  sub->add_option("--final-heading", o->final_heading, "turn to this heading at the goal [rad]")
      ->check(CLI::Range(-7.0, 7.0));
  sub->add_option("--speed", o->speed, "desired speed [m/s] (default: the mode's)")
      ->check(CLI::Range(0.01, 2.0));
  sub->add_option("--duration", o->duration, "simulated time at most [s]")->check(CLI::Range(0.01, 3600.0));
  sub->add_option("--seed", o->seed, "random seed of the episode");
  sub->add_option("--mass-scale", o->mass_scale, "scale every link mass and inertia")
      ->check(CLI::Range(0.5, 2.0));
  sub->add_option("--friction", o->friction, "scale the ground friction")->check(CLI::Range(0.05, 5.0));
  sub->add_option("--tracker-noise", o->tracker_noise, "tracker noise per axis [m]")
      ->check(CLI::Range(0.0, 0.1));
  sub->add_option("--push", o->push, "lateral push at the trunk: FORCE,DURATION,AT [N, s, s]")
      ->delimiter(',')
      ->expected(3);
  sub->add_option("--record", o->record, "write a recording of the episode");
  sub->add_option("--out", o->out,
                  "write the recording, a strobe, a replay page and plots into this directory");
  sub->add_flag("--json", o->json, "print the report as JSON");
  sub->add_flag(
      "--learn", o->learn,
      "quadruped: first learn the gait's lift activation from 6 s trials until --target-speed is made good");
  sub->add_option("--target-speed", o->target_speed, "speed the learning aims for [m/s]")
      ->check(CLI::Range(0.05, 1.0));
  sub->add_option("--r0", o->r0, "the lift activation learning starts from (1 = as designed)")
      ->check(CLI::Range(0.1, 3.0));
  commands.push_back({sub, [o] { return runWalkCommand(*o); }});
}

}  // namespace mloco::apps
