#include "locomotion/brachiation/brachiation_learning.hpp"

#include <cmath>
#include <mutex>

#include "core/errors.hpp"
#include "locomotion/trial_runner.hpp"

namespace mloco::locomotion::brachiation {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Trial result <-> numbers sent over the pipe: p (6), caught, held, gaps done, locomotion time,
/// effort ratio.
std::vector<double> encode(const TrialResult& r) {
  std::vector<double> v(r.performance.p.data(), r.performance.p.data() + r.performance.p.size());
  v.push_back(r.caught ? 1.0 : 0.0);
  v.push_back(r.held_at_end ? 1.0 : 0.0);
  v.push_back(r.gaps_done);
  v.push_back(r.locomotion_time);
  v.push_back(r.max_effort_ratio);
  return v;
}

TrialResult decode(const std::vector<double>& v) {
  if (v.size() != kIndexCount + 5)
    throw core::Error(core::ExitCode::Internal, "trial process returned a malformed result");
  TrialResult r;
  r.performance.p = Eigen::Map<const Eigen::VectorXd>(v.data(), kIndexCount);
  r.caught = v[kIndexCount] > 0.5;
  r.held_at_end = v[kIndexCount + 1] > 0.5;
  r.gaps_done = static_cast<int>(v[kIndexCount + 2]);
  r.locomotion_time = v[kIndexCount + 3];
  r.max_effort_ratio = v[kIndexCount + 4];
  return r;
}

}  // namespace

PerformanceGoal performanceGoal(const BrachiationRun& run) {
  const auto& w = run.setup().world;
  const auto& gap = run.gaps().front();
  const Eigen::Vector3d d = w.branches[gap.to_branch].center - w.branches[gap.from_branch].center;
  const double spacing = std::hypot(d.x(), d.y());
  // The catch posture: both hands on their branches, the shoulders half way between them, the
  // trunk hanging upright below; the COG lies about 0.33 m below the shoulders.
  const double half = 0.5 * spacing;
  const double shoulder_depth = std::sqrt(std::max(0.0, kArmLength * kArmLength - half * half));
  PerformanceGoal g;
  g.target = Eigen::VectorXd::Zero(kIndexCount);
  g.target[kDHand] = 0.0;
  g.target[kXHand] = 0.0;
  g.target[kGCog] = std::hypot(half, shoulder_depth + 0.33 - d.z());
  g.target[kThetaBody] = 0.0;
  g.target[kThetaShld] = run.setup().style == Style::Overhand ? 0.0 : 0.5 * kPi;
  g.target[kXNeck] = -half;
  g.scales = Eigen::VectorXd(kIndexCount);
  g.scales << 0.03, 0.03, 0.08, 0.25, 0.2, 0.08;
  return g;
}

LearningOutcome learnLocomotion(BrachiationRun& run, const LearningOptions& options,
                                const Eigen::VectorXd& r0, const core::TrialProgress& progress) {
  const PerformanceGoal goal = performanceGoal(run);
  core::LearnerOptions lo;
  lo.alpha = options.alpha;
  lo.max_steps = options.max_steps;
  lo.tolerance = options.tolerance;
  lo.error_scales = goal.scales;
  lo.broyden = options.broyden;
  lo.jobs = std::max(1, options.jobs);
  lo.lower = Eigen::VectorXd::Constant(kCoefficientCount, 0.2);
  lo.upper = Eigen::VectorXd::Constant(kCoefficientCount, 2.5);
  lo.max_step = 0.4;

  LearningOutcome outcome;
  std::mutex mutex;
  std::vector<std::pair<int, bool>> caught;
  const bool fork = options.jobs > 1;
  const auto trial = [&](const Eigen::VectorXd& r, const core::TrialContext& ctx) {
    TrialResult res;
    if (fork)
      res = decode(runInChild([&] { return encode(run.trial({r}, 1)); }));
    else
      res = run.trial({r}, 1);
    {
      std::lock_guard<std::mutex> lock(mutex);
      caught.emplace_back(ctx.trial, res.caught && res.held_at_end);
    }
    return res.performance.p;
  };
  core::NewtonRaphsonLearner learner(lo);
  outcome.learning = learner.learn(r0, goal.target, trial, progress);
  outcome.trial_caught.assign(outcome.learning.trials, false);
  for (const auto& [i, c] : caught)
    if (i >= 0 && i < static_cast<int>(outcome.trial_caught.size())) outcome.trial_caught[i] = c;
  outcome.final_trial = run.trial({outcome.learning.r}, 1);
  outcome.learned = outcome.learning.converged() && outcome.final_trial.caught &&
                    outcome.final_trial.held_at_end;
  return outcome;
}

}  // namespace mloco::locomotion::brachiation
