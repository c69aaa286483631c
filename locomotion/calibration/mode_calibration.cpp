#include "locomotion/calibration/mode_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include "core/errors.hpp"
#include "locomotion/brachiation/brachiation_learning.hpp"
#include "locomotion/transitions/hang_episode.hpp"
#include "locomotion/transitions/transition_run.hpp"
#include "locomotion/walking/walk_run.hpp"
#include "robots/robot_variants.hpp"
#include "world/world_file.hpp"

namespace mloco::locomotion::calibration {
namespace {

namespace wk = locomotion::walking;
namespace br = locomotion::brachiation;

/// A figure counts when at least this share of its runs reached their goal.
constexpr double kPassShare = 0.8;

/// One seeded variation: robot mass, ground friction, tracker noise and the start's offset.
struct Variation {
  std::uint32_t seed = 1;
  double mass_scale = 1.0;
  double friction = 1.0;
  double tracker_noise = 0.0;        ///< [m]
  Eigen::Vector2d offset{0.0, 0.0};  ///< [m] of the start
  double yaw = 0.0;                  ///< [rad] of the start
};

/// A number in [0, 1] from a seed and a salt (a fixed integer hash: the same on every machine).
double unit(std::uint32_t seed, std::uint32_t salt) {
  std::uint32_t h = seed * 2654435761u + salt * 40503u;
  h ^= h >> 15;
  h *= 2246822519u;
  h ^= h >> 13;
  return (h % 10000u) / 9999.0;
}

/// Mass x0.9-1.1, friction 0.6-1.2, tracker noise 0-2 mm, start offset +-5 cm, heading +-10 deg.
Variation variation(std::uint32_t seed) {
  Variation v;
  v.seed = seed;
  v.mass_scale = 0.9 + 0.2 * unit(seed, 1);
  v.friction = 0.6 + 0.6 * unit(seed, 2);
  v.tracker_noise = 0.002 * unit(seed, 3);
  v.offset = Eigen::Vector2d(0.1 * unit(seed, 4) - 0.05, 0.1 * unit(seed, 5) - 0.05);
  v.yaw = (20.0 * unit(seed, 6) - 10.0) * M_PI / 180.0;
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool passes(int succeeded, int runs) {
  return runs > 0 && succeeded >= kPassShare * runs - 1e-9;
}

std::string fmt(double x, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

// ---- the standard patches (world files as text, read by the world parser) ----

std::string worldHead(const std::string& name) {
  return "name: " + name +
         "\nbounds: {min: [-4, -4], max: [12, 4]}\ngravity: 9.81\ntimestep: 0.001\n"
         "ground: {enabled: true, height: 0.0, friction: 1.0}\n";
}

world::WorldSpec flatPatch() {
  return world::parseWorld(worldHead("flat"), "<calibration: flat>");
}

/// Rough ground from x = 1.5 for `length` m, 4 m wide, amplitude 6 cm in 10 cm cells.
world::WorldSpec roughPatch(double length, std::uint32_t seed) {
  std::ostringstream s;
  s << worldHead("rough") << "rough:\n  - {name: rocks, area: {min: [1.5, -2], max: [" << 1.5 + length
    << ", 2]}, amplitude: 0.06, cell: 0.1, seed: " << seed << "}\n";
  return world::parseWorld(s.str(), "<calibration: rough>");
}

/// A ramp of `grade` up from x = 1 over a 1.2 m run, a 0.8 m landing, and a ramp down the same.
world::WorldSpec slopePatch(double grade) {
  const double run = 1.2, landing = 0.8, rise = run * std::tan(grade);
  const double a = 1.0, b = a + run, c = b + landing, d = c + run;
  std::ostringstream s;
  s.precision(10);
  s << worldHead("slope") << "ramps:\n"
    << "  - {name: up, from: [" << a << ", 0, 0], to: [" << b << ", 0, " << rise << "], width: 1.4}\n"
    << "  - {name: down, from: [" << c << ", 0, " << rise << "], to: [" << d << ", 0, 0], width: 1.4}\n"
    << "patches:\n  - {name: landing, area: {min: [" << b << ", -0.7], max: [" << c
    << ", 0.7]}, top: " << rise << "}\n";
  return world::parseWorld(s.str(), "<calibration: slope>");
}

/// A step of `height` up at x = 1.2 and down at x = 2.4 (a raised patch 2 m wide).
world::WorldSpec stepPatch(double height) {
  std::ostringstream s;
  s << worldHead("step")
    << "patches:\n  - {name: step, area: {min: [1.2, -1], max: [2.4, 1]}, top: " << height << "}\n";
  return world::parseWorld(s.str(), "<calibration: step>");
}

/// Two walls from x = 1 to 3 whose inner faces are `width` apart.
world::WorldSpec passagePatch(double width) {
  const double t = 0.1, y = 0.5 * width + 0.5 * t;
  std::ostringstream s;
  s << worldHead("passage") << "walls:\n"
    << "  - {name: left, from: [1, " << y << "], to: [3, " << y << "], thickness: " << t << ", height: 1.5}\n"
    << "  - {name: right, from: [1, " << -y << "], to: [3, " << -y << "], thickness: " << t
    << ", height: 1.5}\n";
  return world::parseWorld(s.str(), "<calibration: passage>");
}

// ---- ground episodes ----

struct Probe {
  const CalibrationOptions* options = nullptr;
  std::string mode;
  Calibration* calibration = nullptr;
};

std::shared_ptr<const robots::RobotModel> modelFor(const CalibrationOptions& o, double mass_scale) {
  if (o.robot.empty()) return std::make_shared<robots::RobotModel>(robots::scaledDefaultRobot(mass_scale));
  return std::make_shared<robots::RobotModel>(robots::scaledRobotFile(o.robot, mass_scale));
}

/// Walks `mode` along +x for `distance` m in `world` in the variation of `seed`.
wk::WalkResult walk(const Probe& p, const world::WorldSpec& world, std::uint32_t seed, double distance,
                    std::vector<wk::WalkSample>* samples, const std::string& what) {
  const Variation v = variation(seed);
  if (p.options->progress) p.options->progress(p.mode + ": " + what + " (seed " + std::to_string(seed) + ")");
  wk::WalkSetup s;
  s.world = world;
  s.model = modelFor(*p.options, v.mass_scale);
  s.mode = p.mode;
  s.posture = p.mode == "quadruped" ? "knuckle_stance" : "";
  s.start = v.offset;
  s.start_yaw = v.yaw;
  s.goal.heading = 0.0;
  s.goal.distance = distance;
  s.duration = 20.0 + distance / 0.05;
  s.seed = seed;
  s.friction_scale = v.friction;
  s.tracker_noise = v.tracker_noise;
  ++p.calibration->episodes;
  return wk::runWalk(s, samples);
}

/// The COM's speed along +x between crossing x = a and x = b [m/s]; NaN when it did not cross both.
double windowSpeed(const std::vector<wk::WalkSample>& samples, double a, double b) {
  double ta = std::nan(""), tb = std::nan("");
  for (const auto& s : samples) {
    if (std::isnan(ta) && s.com.x() >= a) ta = s.t;
    if (std::isnan(tb) && s.com.x() >= b) tb = s.t;
  }
  return tb > ta ? (b - a) / (tb - ta) : std::nan("");
}

/// Speed between x = a and b over the runs on `make(seed)`; 0 unless most runs reach the end.
Measure speedOver(const Probe& p, const std::function<world::WorldSpec(std::uint32_t)>& make, double distance,
                  double a, double b, const std::string& what) {
  Measure m;
  std::vector<double> speeds;
  for (int k = 0; k < p.options->runs; ++k) {
    const std::uint32_t seed = p.options->seed + k;
    std::vector<wk::WalkSample> samples;
    const wk::WalkResult r = walk(p, make(seed), seed, distance, &samples, what);
    ++m.runs;
    const double v = windowSpeed(samples, a, b);
    if (r.reached && std::isfinite(v)) {
      ++m.succeeded;
      speeds.push_back(v);
    }
  }
  m.value = passes(m.succeeded, m.runs) ? median(speeds) : 0.0;
  m.note = what + ": median between x = " + fmt(a) + " and " + fmt(b) + " m, " + std::to_string(m.succeeded) +
           "/" + std::to_string(m.runs) + " reached";
  return m;
}

/// Runs `runs` episodes of `level` on `make(level)`; adds them to `m`'s counts and note.
bool tryLevel(const Probe& p, double level, const std::function<world::WorldSpec(double)>& make,
              double distance, const std::function<std::string(double)>& label, Measure& m) {
  int ok = 0;
  const world::WorldSpec w = make(level);
  for (int k = 0; k < p.options->runs; ++k) {
    const std::uint32_t seed = p.options->seed + k;
    ok += walk(p, w, seed, distance, nullptr, label(level)).reached ? 1 : 0;
  }
  m.runs += p.options->runs;
  m.succeeded += ok;
  m.note += (m.note.empty() ? "" : ", ") + label(level) + " " + std::to_string(ok) + "/" +
            std::to_string(p.options->runs);
  return passes(ok, p.options->runs);
}

/// The largest of `levels` (increasing) that most runs pass, stopping at the first that fails.
Measure largestPassing(const Probe& p, const std::vector<double>& levels,
                       const std::function<world::WorldSpec(double)>& make, double distance,
                       const std::function<std::string(double)>& label) {
  Measure m;
  for (double level : levels) {
    if (!tryLevel(p, level, make, distance, label, m)) break;
    m.value = level;
  }
  return m;
}

/// Half a turn on the spot: |heading change| / time; 0 when the mode does not turn.
Measure turnRate(const Probe& p) {
  Measure m;
  std::vector<double> rates;
  const world::WorldSpec w = flatPatch();
  for (int k = 0; k < p.options->runs; ++k) {
    const std::uint32_t seed = p.options->seed + k;
    const Variation v = variation(seed);
    if (p.options->progress) p.options->progress(p.mode + ": turn (seed " + std::to_string(seed) + ")");
    wk::WalkSetup s;
    s.world = w;
    s.model = modelFor(*p.options, v.mass_scale);
    s.mode = p.mode;
    s.posture = p.mode == "quadruped" ? "knuckle_stance" : "";
    s.start = v.offset;
    s.start_yaw = v.yaw;
    s.goal.has_target = true;
    s.goal.target = v.offset + Eigen::Vector2d(-0.05, 0.001);
    s.goal.final_heading = v.yaw + 3.1;
    s.duration = 40.0;
    s.seed = seed;
    s.friction_scale = v.friction;
    ++p.calibration->episodes;
    const wk::WalkResult r = wk::runWalk(s);
    ++m.runs;
    if (r.reached && std::abs(r.heading_change) > 3.0) {
      ++m.succeeded;
      rates.push_back(std::abs(r.heading_change) / r.duration);
    }
  }
  m.value = passes(m.succeeded, m.runs) ? median(rates) : 0.0;
  m.note = "half a turn on the spot, " + std::to_string(m.succeeded) + "/" + std::to_string(m.runs) +
           " turned" + (m.value == 0.0 ? " (the mode does not turn in place)" : "");
  return m;
}

/// The passage search's step below the designed width and how far below it goes [m].
constexpr double kPassageStep = 0.02;
constexpr int kPassageStepsDown = 10;

/// The narrowest passage walked through: from the designed footprint's width (with its margins)
/// down in kPassageStep steps while most runs pass (the stance and the arms decide where it
/// stops), or, when the designed width fails, up from it in 0.1 m steps.
Measure narrowestPassage(const Probe& p, double designed) {
  const auto label = [](double w) { return fmt(w) + " m"; };
  Measure m;
  if (tryLevel(p, designed, passagePatch, 4.0, label, m)) {
    m.value = designed;
    for (int k = 1; k <= kPassageStepsDown; ++k) {
      const double w = designed - k * kPassageStep;
      if (!tryLevel(p, w, passagePatch, 4.0, label, m)) break;
      m.value = w;
    }
  } else {
    for (int k = 1; k <= 4; ++k)
      if (tryLevel(p, designed + 0.1 * k, passagePatch, 4.0, label, m)) {
        m.value = designed + 0.1 * k;
        break;
      }
  }
  m.note = "narrowest passage walked through: " + m.note;
  return m;
}

GroundCalibration calibrateGround(const Probe& p, const planner::ModeModel& designed) {
  const bool quick = p.options->quick;
  GroundCalibration g;
  g.mode = p.mode;
  const double width = 2.0 * (designed.footprint.halfWidth() + designed.margin);
  if (p.options->passage_only) {
    g.passage = narrowestPassage(p, width);
    return g;
  }
  const double flat = quick ? 2.5 : 6.0;
  g.flat_speed = speedOver(
      p, [](std::uint32_t) { return flatPatch(); }, flat, 1.0, flat - 0.2, "flat");
  const double rough = quick ? 1.5 : 3.0;
  g.rough_speed = speedOver(
      p, [&](std::uint32_t seed) { return roughPatch(rough, seed); }, rough + 2.2, 1.6, 1.4 + rough, "rough");
  if (quick) return g;
  g.turn_rate = turnRate(p);
  const auto deg = [](double r) { return fmt(r * 180.0 / M_PI, 3) + " deg"; };
  std::vector<double> grades;
  for (int d = 5; d <= 30; d += 5) grades.push_back(d * M_PI / 180.0);
  g.max_slope = largestPassing(p, grades, slopePatch, 6.0, deg);
  const auto cm = [](double h) { return fmt(h * 100.0, 3) + " cm"; };
  g.max_step = largestPassing(p, {0.02, 0.04, 0.06, 0.08, 0.1, 0.12}, stepPatch, 3.4, cm);
  g.passage = narrowestPassage(p, width);
  return g;
}

// ---- the branch mode ----

/// Two branches at 2 m, `spacing` apart along +x, the robot hanging from the first with both hands.
world::WorldSpec gapPatch(double spacing) {
  std::ostringstream s;
  s << worldHead("gap")
    << "ladders:\n  - {name: bar, start: [0, 0, 2.0], step: [1, 0, 0], count: 2, spacing: " << spacing
    << ", direction: [0, 1, 0], length: 1.0, radius: 0.02}\n"
    << "start: {mode: hang, branch: bar1, hands: [left, right]}\n";
  return world::parseWorld(s.str(), "<calibration: gap>");
}

struct GapRun {
  bool learned = false;
  double time = 0.0;  ///< swing-up + locomotion [s]
  int trials = 0;
};

GapRun learnGap(const CalibrationOptions& o, Calibration& c, br::Style style, double spacing,
                std::uint32_t seed) {
  br::RunSetup setup;
  setup.world = gapPatch(spacing);
  setup.model = modelFor(o, variation(seed).mass_scale);
  setup.style = style;
  setup.branches = 2;
  setup.seed = seed;
  GapRun g;
  try {
    br::BrachiationRun run(setup);
    run.prepare();
    const br::LearningOutcome out =
        br::learnLocomotion(run, setup.params.learning, Eigen::VectorXd::Ones(br::kCoefficientCount));
    g.trials = out.trials;
    g.learned = out.learned && out.final_trial.caught;
    g.time = run.readyTime() + out.final_trial.locomotion_time;
  } catch (const core::Error&) {
    g.learned = false;  // out of reach, or the swing did not build up
  }
  c.episodes += 1 + g.trials;
  return g;
}

BranchCalibration calibrateBranch(const CalibrationOptions& o, Calibration& c, br::Style style) {
  BranchCalibration b;
  b.style = style == br::Style::Sidehand ? "sidehand" : "overhand";
  std::vector<double> times, trials, speeds;
  const int runs = std::max(1, std::min(o.runs, 3));
  for (double spacing : {0.5, 0.6, 0.7, 0.8, 0.9, 1.0}) {
    int ok = 0;
    for (int k = 0; k < runs; ++k) {
      const std::uint32_t seed = o.seed + k;
      if (o.progress)
        o.progress("brachiation " + b.style + ": gap " + fmt(spacing) + " m (seed " + std::to_string(seed) +
                   ")");
      const GapRun g = learnGap(o, c, style, spacing, seed);
      trials.push_back(g.trials);
      if (g.learned) {
        ++ok;
        times.push_back(g.time);
        speeds.push_back(spacing / g.time);
      }
    }
    b.reach.runs += runs;
    b.reach.succeeded += ok;
    b.reach.note += (b.reach.note.empty() ? "" : ", ") + fmt(spacing) + " m " + std::to_string(ok) + "/" +
                    std::to_string(runs);
    if (!passes(ok, runs)) break;
    b.reach.value = spacing;
  }
  b.gap_time = {median(times), b.reach.runs, int(times.size()),
                "swing-up from hanging still + release to catch, median of the caught gaps"};
  b.speed = {median(speeds), b.reach.runs, int(times.size()), "spacing / gap time, median"};
  b.trials = {median(trials), b.reach.runs, int(times.size()), "learning trials per gap, median"};
  return b;
}

// ---- changes of mode ----

/// The transition runner's name of a planner mode.
std::string runnerMode(const std::string& mode) {
  return mode == "brachiation" ? "hang" : mode;
}

/// Flat ground with, when `height` > 0, one branch `height` above it at the origin, along y.
world::WorldSpec branchPatch(double height) {
  std::ostringstream s;
  s << worldHead("branch");
  if (height > 0.0)
    s << "branches:\n  - {name: low, center: [0, 0, " << height
      << "], direction: [0, 1, 0], length: 1.0, radius: 0.02}\n";
  return world::parseWorld(s.str(), "<calibration: branch>");
}

/// One seeded change of mode: its duration [s] when it succeeded, nullopt when not.
using ChangeRun = std::function<std::optional<double>(std::uint32_t seed, const transitions::Variation&)>;

/// `runs` seeded runs of `run` (labelled `what` on the progress line); the median duration of those
/// that succeeded.
Measure medianChange(const CalibrationOptions& o, Calibration& c, const std::string& what,
                     const ChangeRun& run) {
  Measure m;
  std::vector<double> times;
  for (int k = 0; k < o.runs; ++k) {
    const std::uint32_t seed = o.seed + k;
    if (o.progress) o.progress("transition " + what + " (seed " + std::to_string(seed) + ")");
    ++c.episodes;
    ++m.runs;
    try {
      if (const auto t = run(seed, transitions::seededVariation(seed))) {
        ++m.succeeded;
        times.push_back(*t);
      }
    } catch (const core::Error&) {  // no controller for the pair, or the branch out of reach
    }
  }
  m.value = passes(m.succeeded, m.runs) ? median(times) : 0.0;
  m.note = std::to_string(m.succeeded) + "/" + std::to_string(m.runs) + " succeeded";
  return m;
}

/// `runs` seeded episodes of the transition from -> to (planner modes) below a branch at `height`
/// (0: none); the median duration of those that succeeded.
Measure runTransitions(const CalibrationOptions& o, Calibration& c, const std::string& from,
                       const std::string& to, double height) {
  const world::WorldSpec w = branchPatch(height);
  const std::string what = from + " -> " + to + (height > 0.0 ? " at " + fmt(height) + " m" : "");
  return medianChange(o, c, what,
                      [&](std::uint32_t seed, const transitions::Variation& v) -> std::optional<double> {
                        transitions::TransitionSetup t;
                        t.world = w;
                        t.model = modelFor(o, v.mass_scale);
                        t.from = runnerMode(from);
                        t.to = runnerMode(to);
                        t.at = v.offset;
                        t.yaw = v.yaw;
                        t.seed = seed;
                        t.friction_scale = v.friction_scale;
                        const transitions::TransitionResult r = transitions::runTransition(t);
                        if (!r.succeeded) return std::nullopt;
                        return r.duration;
                      });
}

/// `runs` seeded changes from the branch mode to ground mode `to` below a branch at `height`, each
/// from the hang ground -> hang leaves there (the robot stands below the branch in biped stance,
/// hooks it, lifts its feet; then hang_to_<to>): the median duration of the second change among
/// the runs where both succeeded.
Measure runFromHang(const CalibrationOptions& o, Calibration& c, const std::string& to, double height) {
  const world::WorldSpec w = branchPatch(height);
  const std::string what = "brachiation -> " + to + " at " + fmt(height) + " m";
  Measure m = medianChange(o, c, what,
                           [&](std::uint32_t seed, const transitions::Variation& v) -> std::optional<double> {
                             transitions::HangEpisodeSetup e;
                             e.world = w;
                             e.model = modelFor(o, v.mass_scale);
                             e.start = world::StartSpec::stand(v.offset, v.yaw);
                             e.modes = {"ground_to_hang", "hang_to_" + to};
                             e.goal.branches = {0};
                             e.goal.posture = "biped";
                             e.seed = seed;
                             e.friction_scale = v.friction_scale;
                             e.limit = 20.0;
                             const transitions::HangEpisodeResult r = transitions::runHangEpisode(e);
                             if (!r.succeeded || r.durations.size() != 2) return std::nullopt;
                             return r.durations[1];
                           });
  m.note += " from the hang ground -> hang leaves";
  return m;
}

/// The branch heights the robot gets onto from standing (biped stance) below them, in 2 cm steps.
void calibrateGraspHeights(const CalibrationOptions& o, Calibration& c) {
  std::string note;
  for (int k = 0; k <= 10; ++k) {
    const double h = 1.30 + 0.02 * k;
    const Measure m = runTransitions(o, c, "biped", "brachiation", h);
    c.grasp_min.runs += m.runs;
    c.grasp_min.succeeded += m.succeeded;
    note += (note.empty() ? "" : ", ") + fmt(h) + " m " + std::to_string(m.succeeded) + "/" +
            std::to_string(m.runs);
    if (m.value <= 0.0) continue;
    if (c.grasp_min.value <= 0.0) c.grasp_min.value = h;
    c.grasp_max.value = h;
  }
  c.grasp_min.note = c.grasp_max.note = "got onto a branch from standing below it: " + note;
  c.grasp_max.runs = c.grasp_min.runs;
  c.grasp_max.succeeded = c.grasp_min.succeeded;
}

void calibrateTransition(const CalibrationOptions& o, Calibration& c, const std::string& from,
                         const std::string& to, double height);

void calibrateTransitions(const CalibrationOptions& o, Calibration& c, const planner::ModeSet& base) {
  calibrateGraspHeights(o, c);
  const double height = c.grasp_min.value > 0.0 ? 0.5 * (c.grasp_min.value + c.grasp_max.value) : 0.0;
  // Every ordered pair of modes, not only the changes the base file lists: a change left out
  // there (not made last time) is tried again.
  for (const planner::ModeModel& from : base.modes)
    for (const planner::ModeModel& to : base.modes) {
      if (from.name == to.name) continue;
      calibrateTransition(o, c, from.name, to.name, height);
    }
}

void calibrateTransition(const CalibrationOptions& o, Calibration& c, const std::string& from,
                         const std::string& to, double height) {
  TransitionCalibration tc;
  tc.from = from;
  tc.to = to;
  const bool branch = tc.from == "brachiation" || tc.to == "brachiation";
  if (branch && height <= 0.0) {
    tc.time.runs = 1;  // measured: there is no height to run it at
    tc.time.note = "not run: no branch height was got onto";
  } else {
    // Off a branch: from the hang a change onto it leaves (not from the straight-legged hang start,
    // whose feet would stand in the ground below a branch low enough to hook from the ground).
    tc.time = tc.from == "brachiation" ? runFromHang(o, c, tc.to, height)
                                       : runTransitions(o, c, tc.from, tc.to, branch ? height : 0.0);
    if (branch) tc.time.note += " below a branch " + fmt(height) + " m high";
  }
  c.transitions.push_back(tc);
}

// ---- the modes file ----

const BranchCalibration* bestBranch(const Calibration& c) {
  const BranchCalibration* best = nullptr;
  for (const auto& b : c.branch)
    if (b.reach.value > 0.0 && (!best || b.reach.value > best->reach.value ||
                                (b.reach.value == best->reach.value && b.speed.value > best->speed.value)))
      best = &b;
  return best;
}

/// The footprint's width across the heading widened to what the narrowest passage walked through
/// needs (with the mode's margin on each side); unchanged when no passage tried was walked through,
/// and never narrowed: the passage is walked straight down a corridor, while the planner places the
/// footprint at every heading and in turns (the quadruped planned at its straight 0.54 m touched
/// wall ends in turns on the seeded courses, docs/calibration.md).
void applyPassage(const Measure& passage, planner::ModeModel& m) {
  if (!(passage.value > 0.0)) return;
  const double half = std::max(0.5 * passage.value - m.margin, 0.05);
  if (half <= m.footprint.halfWidth()) return;
  if (m.footprint.shape == planner::Footprint::Shape::Box)
    m.footprint.width = 2.0 * half;
  else
    m.footprint.radius = half;
}

void applyGround(const GroundCalibration& g, planner::ModeModel& m) {
  applyPassage(g.passage, m);
  if (g.flat_speed.measured()) m.speed[int(world::TerrainClass::Ground)] = g.flat_speed.value;
  if (g.rough_speed.measured()) m.speed[int(world::TerrainClass::Rough)] = g.rough_speed.value;
  if (g.max_slope.measured()) m.max_slope = g.max_slope.value;
  if (g.max_step.measured()) m.max_step = g.max_step.value;
}

std::string runs(const Measure& m) {
  return m.measured() ? m.note : "designed, not measured";
}

void writeFootprint(std::ostringstream& s, const planner::Footprint& f) {
  if (f.shape == planner::Footprint::Shape::Box)
    s << "    footprint: {shape: box, length: " << f.length << ", width: " << f.width
      << ", height: " << f.height << "}";
  else
    s << "    footprint: {shape: cylinder, radius: " << f.radius << ", height: " << f.height << "}";
}

void writeGround(std::ostringstream& s, const planner::ModeModel& m, const GroundCalibration* g) {
  writeFootprint(s, m.footprint);
  s << (g && g->passage.measured() ? "  # " + g->passage.note : std::string()) << "\n";
  s << "    margin: " << m.margin << "\n    speed: {";
  const char* sep = "";
  for (auto c : {world::TerrainClass::Ground, world::TerrainClass::Rough})
    if (m.speedOn(c) > 0.0) {
      s << sep << world::terrainClassName(c) << ": " << fmt(m.speedOn(c));
      sep = ", ";
    }
  s << "}";
  if (g) s << "  # " << runs(g->flat_speed) << "; " << runs(g->rough_speed);
  s << "\n    max_slope: " << fmt(m.max_slope) << (g ? "  # " + runs(g->max_slope) : std::string()) << "\n";
  s << "    max_step: " << fmt(m.max_step) << (g ? "  # " + runs(g->max_step) : std::string()) << "\n";
  if (g && g->turn_rate.measured())
    s << "    # turn rate " << fmt(g->turn_rate.value) << " rad/s (" << g->turn_rate.note
      << "; the planner does not charge turns)\n";
}

void writeBranch(std::ostringstream& s, const planner::ModeModel& m, const BranchCalibration* b,
                 bool measured, const Measure& grasp) {
  writeFootprint(s, m.footprint);
  s << "\n    margin: " << m.margin << "\n";
  s << "    branch_speed: " << fmt(m.branch_speed)
    << (b ? "  # " + b->style + ": " + b->speed.note + " (" + std::to_string(b->speed.succeeded) +
                " caught gaps; gap time " + fmt(b->gap_time.value) + " s, " + fmt(b->trials.value) +
                " learning trials)"
          : std::string(measured ? "  # designed: no gap was learned" : "  # designed, not measured"))
    << "\n";
  s << "    reach: " << fmt(m.reach) << (b ? "  # " + b->style + ": " + b->reach.note : std::string())
    << "\n";
  s << "    grasp_height: [" << fmt(m.grasp_min) << ", " << fmt(m.grasp_max) << "]  # "
    << (grasp.measured() ? grasp.note : std::string("designed, not measured")) << "\n";
  s << "    grasp_spacing: " << fmt(m.grasp_spacing) << "\n";
  s << "    max_branch_radius: " << fmt(m.max_branch_radius, 5) << "  # the hook's geometry (mloco info)\n";
}

const TransitionCalibration* measuredTransition(const Calibration& c, const std::string& from,
                                                const std::string& to) {
  for (const auto& t : c.transitions)
    if (t.from == from && t.to == to) return &t;
  return nullptr;
}

void writeTransitions(std::ostringstream& s, const planner::ModeSet& set, const Calibration& c) {
  s << "\n# Per ordered pair of modes: the time a change takes and the terrain classes it may happen on. A\n"
       "# change to or from the branch mode happens below a grasp point that can be reached from the "
       "ground.\n"
       "# A measured time is the median of the runs that succeeded; a change most runs do not make is left\n"
       "# out, so that the planner does not plan it.\n";
  for (const auto& t : c.transitions)
    if (t.time.value <= 0.0)
      s << "#   left out: " << t.from << " -> " << t.to << " (" << t.time.note << ")\n";
  s << "transitions:\n";
  for (const auto& t : set.transitions) {
    const TransitionCalibration* tc = measuredTransition(c, set.modes[t.from].name, set.modes[t.to].name);
    s << "  - {from: " << set.modes[t.from].name << ", to: " << set.modes[t.to].name
      << ", time: " << fmt(t.time) << ", on: [";
    const char* sep = "";
    for (int k = 0; k < world::kTerrainClassCount; ++k)
      if (t.on[k]) {
        s << sep << world::terrainClassName(static_cast<world::TerrainClass>(k));
        sep = ", ";
      }
    s << "]}  # " << (tc ? tc->time.note : std::string("designed, not measured")) << "\n";
  }
}

/// The measured transitions: those most runs complete get their median time; the others are
/// dropped, so the planner plans no change of mode the robot does not make.
void applyTransitions(const Calibration& c, planner::ModeSet& set) {
  std::vector<planner::TransitionModel> kept;
  for (const planner::TransitionModel& t : set.transitions) {
    const TransitionCalibration* tc = measuredTransition(c, set.modes[t.from].name, set.modes[t.to].name);
    if (!tc) {
      kept.push_back(t);
    } else if (tc->time.value > 0.0) {
      kept.push_back(t);
      kept.back().time = tc->time.value;
    }
  }
  // A change the base set left out and the robot now makes joins it, on ground.
  for (const TransitionCalibration& tc : c.transitions) {
    const int from = set.index(tc.from), to = set.index(tc.to);
    const bool listed =
        std::any_of(set.transitions.begin(), set.transitions.end(),
                    [&](const planner::TransitionModel& t) { return t.from == from && t.to == to; });
    if (listed || tc.time.value <= 0.0 || from < 0 || to < 0) continue;
    planner::TransitionModel t;
    t.from = from;
    t.to = to;
    t.time = tc.time.value;
    t.on[static_cast<int>(world::TerrainClass::Ground)] = true;
    kept.push_back(t);
  }
  set.transitions = kept;
}

}  // namespace

planner::ModeSet apply(const Calibration& calibration, const planner::ModeSet& base) {
  planner::ModeSet set = base;
  for (const auto& g : calibration.ground) {
    const int i = set.index(g.mode);
    if (i >= 0) applyGround(g, set.modes[i]);
  }
  applyTransitions(calibration, set);
  for (auto& m : set.modes)
    if (m.kind == planner::ModeModel::Kind::Branch && calibration.grasp_min.value > 0.0) {
      m.grasp_min = calibration.grasp_min.value;
      m.grasp_max = calibration.grasp_max.value;
    }
  const BranchCalibration* b = bestBranch(calibration);
  for (auto& m : set.modes)
    if (m.kind == planner::ModeModel::Kind::Branch && b) {
      m.branch_speed = b->speed.value;
      m.reach = b->reach.value;
      m.max_branch_radius = b->max_branch_radius;
    }
  return set;
}

std::string toModesYaml(const Calibration& calibration, const planner::ModeSet& base,
                        const std::string& command) {
  const planner::ModeSet set = apply(calibration, base);
  std::ostringstream s;
  s << "# Locomotion modes as the planner sees them (docs/planner.md). Lengths [m], speeds [m/s], angles "
       "[rad],\n"
       "# times [s]. Ground modes list a speed per terrain class (missing = 0 = cannot go there); obstacle "
       "and\n"
       "# out_of_bounds are never traversable. The branch mode moves along the branch network only.\n"
       "# Measured by `"
    << command << "` (docs/calibration.md): " << calibration.episodes
    << " episodes and trials.\n# Each measured figure's comment says how and over how many runs.\nmodes:\n";
  for (const auto& m : set.modes) {
    s << "  - name: " << m.name
      << "\n    kind: " << (m.kind == planner::ModeModel::Kind::Ground ? "ground" : "branch") << "\n";
    const GroundCalibration* g = nullptr;
    for (const auto& c : calibration.ground)
      if (c.mode == m.name) g = &c;
    if (m.kind == planner::ModeModel::Kind::Ground)
      writeGround(s, m, g);
    else
      writeBranch(s, m, bestBranch(calibration), !calibration.branch.empty(), calibration.grasp_min);
  }
  writeTransitions(s, set, calibration);
  return s.str();
}

Calibration calibrate(const CalibrationOptions& options) {
  if (options.runs < 1) throw core::InputError("--runs", "", "must be at least 1");
  const planner::ModeSet base = planner::ModeSet::defaults();
  Calibration c;
  for (const std::string& mode : options.modes) {
    const int i = base.index(mode);
    if (i < 0 || base.modes[i].kind != planner::ModeModel::Kind::Ground)
      throw core::InputError("--modes", "", "'" + mode + "' is no ground mode of the planner");
    c.ground.push_back(calibrateGround(Probe{&options, mode, &c}, base.modes[i]));
  }
  if (options.transitions) calibrateTransitions(options, c, base);
  if (!options.brachiation) return c;
  const auto model = modelFor(options, 1.0);
  const auto& sem = model->semantics();
  const double radius = std::min(sem.graspableRadius(*model, robots::Side::Left),
                                 sem.graspableRadius(*model, robots::Side::Right));
  for (br::Style style : {br::Style::Sidehand, br::Style::Overhand}) {
    BranchCalibration b = calibrateBranch(options, c, style);
    b.max_branch_radius = radius;
    c.branch.push_back(b);
  }
  return c;
}

}  // namespace mloco::locomotion::calibration
