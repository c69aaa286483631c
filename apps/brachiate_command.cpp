// `mloco brachiate`: the robot hangs from the first branch, swings up, and learns the locomotion
// coordinator (paper eq. 5-18) until its free hand catches the next branch; with --branches N it
// then brachiates along N branches without stopping.
#include <unistd.h>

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
#include "apps/strobe_picture.hpp"
#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "locomotion/brachiation/brachiation_learning.hpp"
#include "locomotion/control_loop.hpp"
#include "robots/episode_recording.hpp"
#include "robots/robot_variants.hpp"
#include "world/recording.hpp"
#include "world/world_file.hpp"

namespace mloco::apps {
namespace {

namespace br = locomotion::brachiation;

struct BrachiateOptions {
  std::string style = "overhand";
  std::string world;
  std::string robot;
  std::string params;  ///< a parameter file overriding brachiation_params.yaml
  int branches = 2;
  std::uint32_t seed = 1;
  int jobs = 1;
  // Learner settings: defaults from brachiation_params.yaml (after --params), the flags override.
  bool broyden = false;
  bool step_from_best = false;
  bool trust_damping = false;
  bool return_to_best = false;
  bool backtrack = false;
  std::string method;
  int max_trials = 0;
  std::string model;
  std::string exploration;
  int max_steps = 0;
  double max_step = 0.0;
  double alpha = 0.0;
  double secondary_amplitude = 0.0;
  std::string out;
  bool json = false;
  bool no_learn = false;
  double mass_scale = 1.0;
  double r0 = 1.0;
  std::vector<double> coefficients;  ///< explicit start (r3, r4, r5, r6, t3, t4); overrides r0
  /// The learner flags the user gave (the others take the parameter file's values).
  std::vector<std::pair<std::string, const CLI::Option*>> given;
  bool gave(const std::string& name) const {
    for (const auto& [n, opt] : given)
      if (n == name) return opt->count() > 0;
    return false;
  }
};

const char* methodName(br::LearningMethod m) {
  return m == br::LearningMethod::FiniteDifference ? "fd"
         : m == br::LearningMethod::Evolution      ? "es"
                                                   : "newton";
}

constexpr double kPaperAlpha = 0.05;  ///< the paper's perturbation (eq. 14-18)

/// The parameters: the embedded defaults, a --params file over them, then the flags over both.
br::BrachiationParams resolveParams(const BrachiateOptions& o) {
  br::BrachiationParams p =
      o.params.empty() ? br::BrachiationParams::defaults() : br::BrachiationParams::loadFile(o.params);
  br::LearningOptions& l = p.learning;
  if (o.gave("--broyden")) l.broyden = o.broyden;
  if (o.gave("--step-from-best")) l.step_from_best = o.step_from_best;
  if (o.gave("--trust-damping")) l.trust_damping = o.trust_damping;
  if (o.gave("--return-to-best")) l.return_to_best = o.return_to_best;
  if (o.gave("--backtrack")) l.backtrack = o.backtrack;
  if (o.gave("--method"))
    l.method = o.method == "fd"   ? br::LearningMethod::FiniteDifference
               : o.method == "es" ? br::LearningMethod::Evolution
                                  : br::LearningMethod::Newton;
  if (o.gave("--model"))
    l.model = o.model == "affine" ? core::GradientModel::Affine : core::GradientModel::Paper;
  if (o.gave("--exploration"))
    l.exploration = o.exploration == "rotated" ? core::Exploration::Rotated : core::Exploration::Coordinate;
  if (o.gave("--model") && l.model == core::GradientModel::Paper) {
    // The paper's learner: one coefficient per exploration trial, by the paper's alpha, from the base.
    if (!o.gave("--exploration")) l.exploration = core::Exploration::Coordinate;
    if (!o.gave("--alpha")) l.alpha = kPaperAlpha;
    if (!o.gave("--step-from-best")) l.step_from_best = false;
  }
  if (o.gave("--max-trials")) l.max_trials = o.max_trials;
  if (o.gave("--max-steps")) l.max_steps = o.max_steps;
  if (o.gave("--max-step")) l.max_step = o.max_step;
  if (o.gave("--alpha")) l.alpha = o.alpha;
  if (o.gave("--secondary-amplitude")) p.swing.secondary_required = o.secondary_amplitude;
  l.jobs = o.jobs;
  return p;
}

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

br::RunSetup makeSetup(const BrachiateOptions& o) {
  br::RunSetup setup;
  setup.world = o.world.empty() ? world::defaultWorld() : world::loadWorldFile(o.world);
  if (o.mass_scale != 1.0)
    setup.model = std::make_shared<robots::RobotModel>(o.robot.empty()
                                                           ? robots::scaledDefaultRobot(o.mass_scale)
                                                           : robots::scaledRobotFile(o.robot, o.mass_scale));
  else
    setup.model = std::make_shared<robots::RobotModel>(
        o.robot.empty() ? robots::defaultRobot() : robots::RobotModel::loadFile(o.robot));
  setup.style = o.style == "sidehand" ? br::Style::Sidehand : br::Style::Overhand;
  setup.branches = o.branches;
  setup.seed = o.seed;
  setup.params = resolveParams(o);
  return setup;
}

/// What learning (or the single --no-learn trial) produced, per gap.
struct Learned {
  br::LearningOutcome outcome;                ///< gap 1
  std::vector<Eigen::VectorXd> coefficients;  ///< per gap learned so far
  std::vector<br::LearningOutcome> gaps;      ///< per gap learned so far
  std::string later_message;
  Eigen::VectorXd start;  ///< the start coefficients
};

/// One trial at the start coefficients, reported as step 0 of a learning run.
br::LearningOutcome singleTrial(br::BrachiationRun& run, const Eigen::VectorXd& r) {
  br::LearningOutcome outcome;
  outcome.final_trial = run.trial({r}, 1);
  outcome.goal = br::performanceGoal(outcome.final_trial.performance.p, run.setup().params);
  outcome.trials = 1;
  outcome.learning.r = r;
  outcome.learning.p = outcome.final_trial.performance.p;
  outcome.learning.trials = 1;
  const Eigen::VectorXd e = (outcome.goal.target - outcome.learning.p).cwiseQuotient(outcome.goal.scales);
  outcome.learning.error_norm = e.norm();
  outcome.learned = outcome.final_trial.caught && outcome.final_trial.held_at_end;
  br::StepRow row;
  row.trials_so_far = 1;
  row.r = r;
  row.p = outcome.learning.p;
  row.e = outcome.goal.target - row.p;
  row.error_norm = outcome.learning.error_norm;
  row.grasped = outcome.learned;
  outcome.steps.push_back(row);
  return outcome;
}

Learned learn(const BrachiateOptions& o, br::BrachiationRun& run) {
  Learned l;
  l.start = Eigen::VectorXd::Constant(br::kCoefficientCount, o.r0);
  if (!o.coefficients.empty())
    l.start = Eigen::Map<const Eigen::VectorXd>(o.coefficients.data(), br::kCoefficientCount);
  Progress progress("trials", 0);
  if (o.no_learn) {
    l.outcome = singleTrial(run, l.start);
  } else {
    const br::ContinuousOutcome all = br::learnContinuous(
        run, run.setup().params.learning, l.start, [&](int gap, const core::TrialRecord& t) {
          char line[160];
          std::snprintf(line, sizeof line, "gap %d step %d trial %d (%s)%s", gap + 1, t.context.step,
                        t.context.trial + 1, core::toString(t.context.kind), t.failed ? " failed" : "");
          progress.message(line);
        });
    l.gaps = all.gaps;
    l.coefficients = all.coefficients;
    l.later_message = all.message;
    l.outcome = l.gaps.front();
  }
  progress.finish();
  if (l.coefficients.empty()) l.coefficients.push_back(l.outcome.learning.r);
  return l;
}

/// All gaps from the first snapshot, each with its learned coefficients (gaps not learned use the
/// last learned ones), recorded.
struct Continuous {
  br::TrialResult result;
  std::unique_ptr<world::Recorder> recorder;
  std::vector<br::HandSample> hand;
};

Continuous runContinuous(br::BrachiationRun& run, const std::vector<Eigen::VectorXd>& r) {
  Continuous c;
  c.recorder = std::make_unique<world::Recorder>(robots::recordingHeader(run.simulation()));
  c.result = run.trial(
      r, static_cast<int>(run.gaps().size()),
      [&](locomotion::ControlLoop& loop) { loop.record(*c.recorder); }, &c.hand);
  return c;
}

nlohmann::json stepRows(const std::vector<br::StepRow>& steps) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& st : steps)
    rows.push_back({{"step", st.step},
                    {"trials_so_far", st.trials_so_far},
                    {"r", vec(st.r)},
                    {"p", vec(st.p)},
                    {"e", vec(st.e)},
                    {"error_norm", st.error_norm},
                    {"grasped", st.grasped}});
  return rows;
}

nlohmann::json learnerSteps(const core::LearningResult& L) {
  nlohmann::json learner = nlohmann::json::array();
  for (const auto& s : L.history) {
    nlohmann::json j;
    j["step"] = s.step;
    j["damped"] = s.damped;
    j["clipped"] = s.clipped;
    j["condition"] = std::isfinite(s.condition) ? nlohmann::json(s.condition) : nlohmann::json();
    j["messages"] = s.messages;
    learner.push_back(j);
  }
  return learner;
}

nlohmann::json gapReports(const Learned& l) {
  nlohmann::json per_gap = nlohmann::json::array();
  for (std::size_t g = 0; g < l.gaps.size(); ++g) {
    const auto& go = l.gaps[g];
    nlohmann::json j;
    j["gap"] = g + 1;
    j["status"] = core::toString(go.learning.status);
    j["learned"] = go.learned;
    j["steps"] = go.learning.steps;
    j["trials"] = go.trials;
    j["start_coefficients"] = g == 0 ? vec(l.start) : vec(l.coefficients[g - 1]);
    j["coefficients"] = vec(go.learning.r);
    j["error_norm"] = go.learning.error_norm;
    j["locomotion_time"] = go.final_trial.locomotion_time;
    j["max_torque_ratio"] = go.final_trial.max_effort_ratio;
    j["message"] = go.final_trial.message;
    j["history"] = stepRows(go.steps);
    per_gap.push_back(j);
  }
  return per_gap;
}

/// Why the run did not reach its goal ("" when it did): the first gap not learned, else the
/// continuous run's failure.
std::string runMessage(const Learned& l, const br::TrialResult& continuous) {
  for (std::size_t g = 0; g < l.gaps.size(); ++g)
    if (!l.gaps[g].learned)
      return "gap " + std::to_string(g + 1) + " not learned: " + l.gaps[g].final_trial.message;
  if (!l.later_message.empty()) return l.later_message;
  if (l.gaps.empty() && !l.outcome.learned) return "gap 1: " + l.outcome.final_trial.message;
  if (!(continuous.caught && continuous.held_at_end))
    return "continuous run, gap " + std::to_string(continuous.gaps_done + 1) + ": " + continuous.message;
  return "";
}

nlohmann::json makeReport(const BrachiateOptions& o, br::BrachiationRun& run, const Learned& l,
                          const br::TrialResult& continuous, double wall) {
  const br::RunSetup& setup = run.setup();
  const auto& outcome = l.outcome;
  const auto& L = outcome.learning;
  const br::LearningOptions& lo = setup.params.learning;
  nlohmann::json report;
  report["style"] = o.style;
  report["world"] = setup.world.source.empty() ? setup.world.name : setup.world.source;
  report["robot"] = setup.model->source();
  report["mass"] = setup.model->totalMass();
  report["branches"] = o.branches;
  report["seed"] = o.seed;
  report["jobs"] = o.jobs;
  report["broyden"] = lo.broyden;
  report["backtrack"] = lo.backtrack;
  report["method"] = methodName(lo.method);
  report["swing_ready_time"] = run.readyTime();
  report["swing_amplitudes"] = run.swingAmplitudes();
  report["target"] = vec(outcome.goal.target);
  report["scales"] = vec(outcome.goal.scales);
  report["learning_status"] = o.no_learn ? "not learned (--no-learn)" : core::toString(L.status);
  report["learning_message"] = L.message;
  report["steps"] = L.steps;
  report["trials"] = outcome.trials;
  report["coefficients"] = vec(L.r);
  report["performance"] = vec(L.p);
  report["error_norm"] = L.error_norm;
  // The whole run: every gap learned (or tried once with --no-learn) and crossed without stopping.
  const bool all_learned = o.no_learn ? outcome.learned
                                      : !l.gaps.empty() && l.later_message.empty() &&
                                            l.gaps.size() == run.gaps().size() && l.gaps.back().learned;
  const bool crossed = continuous.caught && continuous.held_at_end;
  report["caught"] = crossed && outcome.learned;
  report["learned"] = all_learned;
  report["gaps_total"] = run.gaps().size();
  report["first_gap_caught"] = outcome.final_trial.caught && outcome.final_trial.held_at_end;
  report["first_gap_learned"] = outcome.learned;
  report["locomotion_time"] = outcome.final_trial.locomotion_time;
  report["continuous_gaps_crossed"] = continuous.gaps_done;
  report["continuous_locomotion_times"] = continuous.locomotion_times;
  report["continuous_catch_to_catch"] = continuous.catch_to_catch;
  report["continuous_ok"] = continuous.caught && continuous.held_at_end;
  report["max_torque_ratio"] = std::max(outcome.final_trial.max_effort_ratio, continuous.max_effort_ratio);
  report["max_speed_ratio"] = std::max(outcome.final_trial.max_speed_ratio, continuous.max_speed_ratio);
  report["max_speed_joint"] = outcome.final_trial.max_speed_ratio > continuous.max_speed_ratio
                                  ? outcome.final_trial.max_speed_joint
                                  : continuous.max_speed_joint;
  const bool final_faster = outcome.final_trial.max_desired_rate_ratio > continuous.max_desired_rate_ratio;
  report["max_desired_rate_ratio"] =
      final_faster ? outcome.final_trial.max_desired_rate_ratio : continuous.max_desired_rate_ratio;
  report["max_desired_rate_joint"] =
      final_faster ? outcome.final_trial.max_desired_rate_joint : continuous.max_desired_rate_joint;
  const bool final_deeper = outcome.final_trial.max_self_penetration > continuous.max_self_penetration;
  report["max_self_penetration"] =
      final_deeper ? outcome.final_trial.max_self_penetration : continuous.max_self_penetration;
  report["max_self_penetration_links"] =
      final_deeper ? outcome.final_trial.max_self_penetration_pair : continuous.max_self_penetration_pair;
  // Where the target branch passed the free hook (grip frame) at its closest approach, gap 1.
  const Eigen::Vector3d& c_G = outcome.final_trial.closest_in_grip;
  if (c_G.allFinite()) {
    report["closest_in_grip"] = {c_G.x(), c_G.y(), c_G.z()};
    report["closest_axis_cos"] = outcome.final_trial.closest_axis_cos;
  }
  report["wall_time"] = wall;
  report["message"] = runMessage(l, continuous);
  report["first_gap_message"] = outcome.final_trial.message;
  report["continuous_message"] = continuous.message;
  report["learner_steps"] = learnerSteps(L);
  report["history"] = stepRows(outcome.steps);
  report["gaps"] = gapReports(l);
  int total_trials = 0;
  for (const auto& go : l.gaps) total_trials += go.trials;
  report["total_trials"] = l.gaps.empty() ? outcome.trials : total_trials;
  report["model"] = lo.model == core::GradientModel::Affine ? "affine" : "paper";
  report["exploration"] = lo.exploration == core::Exploration::Rotated ? "rotated" : "coordinate";
  report["step_from_best"] = lo.step_from_best;
  report["trust_damping"] = lo.trust_damping;
  report["return_to_best"] = lo.return_to_best;
  if (!l.later_message.empty()) report["later_gap_message"] = l.later_message;
  return report;
}

void printTable(const BrachiateOptions& o, const Learned& l, const br::TrialResult& continuous,
                const nlohmann::json& report, int gaps, bool ok) {
  const auto& outcome = l.outcome;
  const auto& L = outcome.learning;
  const auto names = br::performanceNames();
  std::printf("%-4s %-6s %9s %9s %9s %9s %9s %9s %8s %s\n", "step", "trials", "e_dhand", "e_xhand", "e_gcog",
              "e_thbody", "e_thshld", "e_xneck", "|e/s|", "grasped");
  for (const auto& s : outcome.steps) {
    std::printf("%-4d %-6d", s.step, s.trials_so_far);
    for (int i = 0; i < s.e.size(); ++i) std::printf(" %9.4f", s.e[i]);
    std::printf(" %8.3f %s\n", s.error_norm, s.grasped ? "yes" : "no");
  }
  std::printf("\n%-28s %s\n", "style", o.style.c_str());
  std::printf("%-28s %s\n", "learning", report["learning_status"].get<std::string>().c_str());
  std::printf("%-28s %d\n", "steps", L.steps);
  std::printf("%-28s %d (1 designed-motion trial fixing p*, %d learner trials)\n", "trials", outcome.trials,
              L.trials);
  std::printf("%-28s", "coefficients");
  for (int i = 0; i < L.r.size(); ++i) std::printf(" %.4f", L.r[i]);
  std::printf("\n%-28s", "performance");
  for (int i = 0; i < L.p.size(); ++i) std::printf(" %s=%.4f", names[i].c_str(), L.p[i]);
  std::printf("\n%-28s %s\n", "caught bar (learned r)",
              outcome.final_trial.caught && outcome.final_trial.held_at_end ? "yes" : "no");
  std::printf("%-28s %.3f s\n", "locomotion time", outcome.final_trial.locomotion_time);
  for (std::size_t g = 1; g < l.gaps.size(); ++g) {
    const auto& go = l.gaps[g];
    std::printf("%-28s %s, %d steps, %d trials, locomotion %.3f s, |e/s| %.3f\n",
                ("gap " + std::to_string(g + 1) + " (own snapshot)").c_str(),
                go.learned ? "learned" : "not learned", go.learning.steps, go.trials,
                go.final_trial.locomotion_time, go.learning.error_norm);
  }
  if (!l.later_message.empty()) std::printf("%-28s %s\n", "later gaps", l.later_message.c_str());
  std::printf("%-28s %d\n", "trials (all gaps)", report["total_trials"].get<int>());
  std::printf("%-28s %d of %d\n", "gaps crossed (continuous)", continuous.gaps_done, gaps);
  std::printf("%-28s", "continuous locomotion times");
  for (double t : continuous.locomotion_times) std::printf(" %.3f", t);
  std::printf(" s\n");
  std::printf("%-28s", "catch to catch (continuous)");
  for (double t : continuous.catch_to_catch) std::printf(" %.3f", t);
  std::printf(" s\n");
  std::printf("%-28s %.3f\n", "max torque / effort limit", report["max_torque_ratio"].get<double>());
  std::printf("%-28s %.3f (%s)\n", "max joint rate / limit", report["max_speed_ratio"].get<double>(),
              report["max_speed_joint"].get<std::string>().c_str());
  std::printf("%-28s %.3f (%s)\n", "max desired rate / limit", report["max_desired_rate_ratio"].get<double>(),
              report["max_desired_rate_joint"].get<std::string>().c_str());
  std::printf("%-28s %.1f mm (%s)\n", "deepest self-contact",
              1000.0 * report["max_self_penetration"].get<double>(),
              report["max_self_penetration_links"].get<std::string>().c_str());
  std::printf("%-28s %.1f s\n", "wall time", report["wall_time"].get<double>());
  if (!ok && !outcome.final_trial.message.empty())
    std::printf("%-28s %s\n", "message", outcome.final_trial.message.c_str());
  if (!continuous.message.empty() && !(continuous.caught && continuous.held_at_end))
    std::printf("%-28s %s\n", "continuous", continuous.message.c_str());
}

void writeCsvs(const std::filesystem::path& dir, const Learned& l, const std::vector<br::HandSample>& hand) {
  const auto names = br::performanceNames();
  {
    std::ostringstream csv;
    csv << "step,trials_so_far";
    for (const auto& n : names) csv << ",e_" << n;
    csv << ",error_norm,grasped\n";
    for (const auto& s : l.outcome.steps) {
      csv << s.step << "," << s.trials_so_far;
      for (int i = 0; i < s.e.size(); ++i) csv << "," << s.e[i];
      csv << "," << s.error_norm << "," << (s.grasped ? 1 : 0) << "\n";
    }
    core::writeOutputFile((dir / "errors.csv").string(), csv.str());
  }
  std::ostringstream csv;
  csv << "time,x,y,z\n";
  for (const auto& h : hand)
    csv << h.time << "," << h.position.x() << "," << h.position.y() << "," << h.position.z() << "\n";
  core::writeOutputFile((dir / "free_hand.csv").string(), csv.str());
}

void writeErrorPlot(const std::filesystem::path& dir, const std::string& style,
                    const br::LearningOutcome& outcome) {
  if (outcome.steps.empty()) return;
  const auto names = br::performanceNames();
  PlotSpec p;
  const auto& last = outcome.steps.back();
  p.title = std::string("errors per learning step (") + style + ", gap 1): " +
            (last.grasped ? "caught at step " + std::to_string(last.step) +
                                (last.step == 0 ? " (the start motion, nothing to learn)" : "")
                          : std::string("not caught"));
  p.x_label = "learning step";
  p.y_label = "scaled error e_i / s_i";
  for (int i = 0; i < br::kIndexCount; ++i) {
    Series s;
    s.label = names[i];
    s.markers = true;
    for (const auto& st : outcome.steps) s.points.emplace_back(st.step, st.e[i] / outcome.goal.scales[i]);
    p.series.push_back(s);
  }
  writePlot(p, (dir / "errors.png").string());
}

/// The free hand in a vertical plane (paper Fig. 17/19); axis 0 = x (branches shown), 1 = y.
void writeHandPlot(const std::filesystem::path& dir, int axis, const std::vector<br::HandSample>& hand,
                   const world::WorldSpec& world) {
  const char* name = axis == 0 ? "x" : "y";
  PlotSpec p;
  p.title = std::string("free hand trajectory (") + name + "-z)";
  p.x_label = std::string(name) + " [m]";
  p.y_label = "z [m]";
  p.equal_aspect = true;
  Series s;
  s.label = "free hand";
  for (const auto& h : hand) s.points.emplace_back(h.position[axis], h.position.z());
  p.series.push_back(s);
  if (axis == 0)
    for (const auto& b : world.branches) {
      Series m;
      m.markers = true;
      m.colour = Rgb{0.4, 0.25, 0.1};
      m.points.emplace_back(b.center.x(), b.center.z());
      p.series.push_back(m);
    }
  writePlot(p, (dir / (std::string("free_hand_") + name + "z.png")).string());
}

void writeOutputs(const BrachiateOptions& o, const br::RunSetup& setup, const Learned& l, const Continuous& c,
                  const nlohmann::json& report) {
  namespace fs = std::filesystem;
  core::createOutputDirectory(o.out, "--out");
  const fs::path dir(o.out);
  writeCsvs(dir, l, c.hand);
  core::writeOutputFile((dir / "report.json").string(), report.dump(2) + "\n");
  c.recorder->write((dir / "learned_motion.bin").string());
  writeErrorPlot(dir, o.style, l.outcome);
  if (c.hand.size() > 1) {
    writeHandPlot(dir, 0, c.hand, setup.world);
    writeHandPlot(dir, 1, c.hand, setup.world);
  }
  StrobeOptions so;
  so.instants = 12;
  writeStrobe(c.recorder->recording(), so, (dir / "strobe.png").string());
  so.view = StrobeView::Front;  // shows the side-hand body turn and the drift along the branch
  writeStrobe(c.recorder->recording(), so, (dir / "strobe_front.png").string());
}

int runBrachiate(const BrachiateOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (!o.out.empty())  // a bad --out fails now, not after the run
    core::checkOutputDirectory(
        o.out,
        {"errors.csv", "free_hand.csv", "report.json", "learned_motion.bin", "errors.png", "free_hand_xz.png",
         "free_hand_yz.png", "strobe.png", "strobe_front.png"},
        {o.world, o.robot, o.params}, "--out");
  br::BrachiationRun run(makeSetup(o));  // checks reach before any trial
  run.prepare();
  const Learned l = learn(o, run);
  const Continuous c = runContinuous(run, l.coefficients);
  const bool ok = l.outcome.learned && c.result.caught && c.result.held_at_end;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const nlohmann::json report = makeReport(o, run, l, c.result, wall);
  if (o.json)
    std::cout << report.dump(2) << "\n";
  else
    printTable(o, l, c.result, report, static_cast<int>(run.gaps().size()), ok);
  if (!o.out.empty()) writeOutputs(o, run.setup(), l, c, report);
  if (ok) return 0;
  return static_cast<int>(c.result.diverged ? core::ExitCode::Diverged : core::ExitCode::Failure);
}

}  // namespace

void addBrachiateCommand(CLI::App& app, CommandList& commands) {
  auto o = std::make_shared<BrachiateOptions>();
  CLI::App* sub = app.add_subcommand(
      "brachiate", "learn brachiation (swing, reach, catch) and brachiate along the branches");
  sub->add_option("--style", o->style, "overhand or sidehand")
      ->check(CLI::IsMember({"overhand", "sidehand"}));
  sub->add_option("--world", o->world, "world file (YAML); default: the embedded world");
  sub->add_option("--robot", o->robot, "robot URDF; default: the embedded gorilla2");
  sub->add_option("--branches", o->branches, "branches to visit (gaps = N - 1)")->check(CLI::Range(2, 100));
  sub->add_option("--seed", o->seed, "random seed of the episodes");
  sub->add_option("--jobs", o->jobs, "trials in parallel (processes)")->check(CLI::Range(1, 64));
  const br::LearningOptions& d = br::BrachiationParams::defaults().learning;
  const auto given = [o](const std::string& name, const CLI::Option* opt) {
    o->given.emplace_back(name, opt);
  };
  sub->add_option("--params", o->params,
                  "parameter file (YAML) overriding any key of the embedded brachiation_params.yaml");
  given("--broyden",
        sub->add_flag("--broyden,!--no-broyden", o->broyden,
                      std::string("reuse trials: rank-one updates of the gradient matrix (default ") +
                          (d.broyden ? "on)" : "off)")));
  given("--step-from-best",
        sub->add_flag("--step-from-best,!--no-step-from-best", o->step_from_best,
                      std::string("step from the exploration trial with the smallest error when it beats "
                                  "the base trial (default ") +
                          (d.step_from_best ? "on)" : "off)")));
  given("--trust-damping",
        sub->add_flag("--trust-damping,!--no-trust-damping", o->trust_damping,
                      std::string("fit a step longer than the trust region into it by Levenberg-Marquardt "
                                  "damping instead of scaling it (default ") +
                          (d.trust_damping ? "on)" : "off)")));
  given("--return-to-best",
        sub->add_flag("--return-to-best,!--no-return-to-best", o->return_to_best,
                      std::string("after a step that did not lower the error, explore afresh at the point "
                                  "it left (default ") +
                          (d.return_to_best ? "on)" : "off)")));
  given("--method",
        sub->add_option("--method", o->method,
                        "who proposes the coefficients: newton (the paper's learner, default), or the "
                        "reference optimisers fd (finite-difference descent) and es (evolution strategy)")
            ->check(CLI::IsMember({"newton", "fd", "es"})));
  given("--max-trials",
        sub->add_option("--max-trials", o->max_trials,
                        "trial budget of fd and es per gap (default " + std::to_string(d.max_trials) + ")")
            ->check(CLI::Range(1, 10000)));
  given("--backtrack", sub->add_flag("--backtrack,!--no-backtrack", o->backtrack,
                                     "reject a step that raises the error and retry it shorter"));
  given("--model",
        sub->add_option("--model", o->model,
                        "gradient model: affine (finite differences, default) or paper (W = P R^-1, "
                        "eq. 7-9; the paper's learner is --model paper --no-broyden, which also explores one "
                        "coefficient at a time by alpha 0.05 from the base unless told otherwise)")
            ->check(CLI::IsMember({"paper", "affine"})));
  given("--exploration",
        sub->add_option("--exploration", o->exploration,
                        "where a learning step's exploration trials go: coordinate (one coefficient "
                        "each, the paper's) or rotated (along a random rotation; affine model only)")
            ->check(CLI::IsMember({"coordinate", "rotated"})));
  sub->add_option("--out", o->out, "write CSVs, a JSON report, plots, a strobe picture and a recording");
  sub->add_flag("--json", o->json, "print the report as JSON");
  sub->add_flag("--no-learn", o->no_learn, "one trial with the start coefficients (default all 1)");
  sub->add_option("--mass-scale", o->mass_scale, "scale every link mass and inertia")
      ->check(CLI::Range(0.5, 2.0));
  given("--max-steps", sub->add_option("--max-steps", o->max_steps,
                                       "most learning steps (default " + std::to_string(d.max_steps) + ")")
                           ->check(CLI::Range(1, 50)));
  sub->add_option("--r0", o->r0, "start every coefficient here (1 = the designed motion)")
      ->check(CLI::Range(0.2, 2.5));
  sub->add_option("--coefficients", o->coefficients, "start coefficients r3,r4,r5,r6,t3,t4 (overrides --r0)")
      ->expected(br::kCoefficientCount)
      ->delimiter(',')
      ->check(CLI::Range(0.2, 2.5))
      ->excludes("--r0");
  given("--alpha",
        sub->add_option(
               "--alpha", o->alpha,
               "exploration step per trial (default 0.2 along a rotation; paper: 0.05 per coefficient)")
            ->check(CLI::Range(0.005, 0.5)));
  given("--max-step",
        sub->add_option("--max-step", o->max_step, "trust region per coefficient and learning step")
            ->check(CLI::Range(0.01, 2.0)));
  given("--secondary-amplitude",
        sub->add_option("--secondary-amplitude", o->secondary_amplitude,
                        "back-extreme swing angle that starts a later gap's locomotion [rad]")
            ->check(CLI::Range(0.3, 1.2)));
  commands.push_back({sub, [o] { return runBrachiate(*o); }});
}

}  // namespace mloco::apps
