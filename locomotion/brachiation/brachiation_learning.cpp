#include "locomotion/brachiation/brachiation_learning.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "core/trial_runner.hpp"

namespace mloco::locomotion::brachiation {
namespace {

/// Trial result <-> numbers sent over the pipe: p (6), caught, held, gaps done, locomotion time,
/// effort ratio, diverged.
std::vector<double> encode(const TrialResult& r) {
  std::vector<double> v(r.performance.p.data(), r.performance.p.data() + r.performance.p.size());
  v.push_back(r.caught ? 1.0 : 0.0);
  v.push_back(r.held_at_end ? 1.0 : 0.0);
  v.push_back(r.gaps_done);
  v.push_back(r.locomotion_time);
  v.push_back(r.max_effort_ratio);
  v.push_back(r.diverged ? 1.0 : 0.0);
  return v;
}

TrialResult decode(const std::vector<double>& v) {
  if (v.size() != kIndexCount + 6)
    throw core::Error(core::ExitCode::Internal, "trial process returned a malformed result");
  TrialResult r;
  r.performance.p = Eigen::Map<const Eigen::VectorXd>(v.data(), kIndexCount);
  r.caught = v[kIndexCount] > 0.5;
  r.held_at_end = v[kIndexCount + 1] > 0.5;
  r.gaps_done = static_cast<int>(v[kIndexCount + 2]);
  r.locomotion_time = v[kIndexCount + 3];
  r.max_effort_ratio = v[kIndexCount + 4];
  r.diverged = v[kIndexCount + 5] > 0.5;
  return r;
}

/// A reference optimiser on the learner's trials, its result in the learner's terms.
core::LearningResult runBaseline(LearningMethod method, const Eigen::VectorXd& r0,
                                 const Eigen::VectorXd& target, const core::TrialFunction& trial,
                                 const core::TrialProgress& progress, const core::LearnerOptions& lo,
                                 int max_trials, std::uint64_t seed) {
  core::BaselineOptions bo;
  bo.tolerance = lo.tolerance;
  bo.error_scales = lo.error_scales;
  bo.max_trials = max_trials;
  bo.jobs = lo.jobs;
  bo.alpha = lo.alpha;
  bo.seed = seed;
  // The optimisers do not report trials; the learner's progress callback gets each one.
  const core::TrialFunction reported = [&](const Eigen::VectorXd& r, const core::TrialContext& ctx) {
    core::TrialRecord t;
    t.context = ctx;
    t.r = r;
    try {
      t.p = trial(r, ctx);
    } catch (const core::TrialFailed& e) {
      t.failed = true;
      t.failure = e.what();
      if (progress) progress(t);
      throw;
    }
    if (progress) progress(t);
    return t.p;
  };
  const core::BaselineResult b = method == LearningMethod::FiniteDifference
                                     ? core::finiteDifferenceDescent(r0, target, reported, bo)
                                     : core::evolutionStrategy(r0, target, reported, bo);
  core::LearningResult out;
  out.status = core::LearningStatus::MaxSteps;
  out.message = b.message;
  out.r = b.r;
  out.error_norm = b.error_norm;
  out.trials = b.trials;
  return out;
}

}  // namespace

PerformanceGoal performanceGoal(const Eigen::VectorXd& designed, const BrachiationParams& params) {
  MLOCO_DEMAND(designed.size() == kIndexCount, "six performance indices are needed");
  PerformanceGoal g;
  g.target = designed;
  g.target[kDHand] = 0.0;
  g.target[kXHand] = 0.0;
  g.scales = Eigen::Map<const Eigen::VectorXd>(params.performance_scales.data(), kIndexCount);
  return g;
}

LearningOutcome learnLocomotion(BrachiationRun& run, const LearningOptions& options,
                                const Eigen::VectorXd& r0, const core::TrialProgress& progress,
                                int gap) {
  const auto one = [&run, gap](const Eigen::VectorXd& r) { return run.trial({r}, 1, {}, nullptr, gap); };
  const TrialResult designed = one(r0);
  const PerformanceGoal goal = performanceGoal(designed.performance.p, run.setup().params);
  core::LearnerOptions lo;
  lo.alpha = options.alpha;
  lo.max_steps = options.max_steps;
  lo.tolerance = options.tolerance;
  lo.error_scales = goal.scales;
  lo.broyden = options.broyden;
  lo.model = options.model;
  lo.jobs = std::max(1, options.jobs);
  lo.lower = Eigen::VectorXd::Constant(kCoefficientCount, options.lower);
  lo.upper = Eigen::VectorXd::Constant(kCoefficientCount, options.upper);
  lo.max_step = options.max_step;
  lo.backtrack_on_increase = options.backtrack;

  LearningOutcome outcome;
  outcome.goal = goal;
  std::mutex mutex;
  struct Record {
    core::TrialContext context;
    Eigen::VectorXd r, p;
    bool caught = false;
    bool failed = false;  ///< diverged: counted, but no performance to learn from
  };
  std::vector<Record> records;
  /// Thrown by the trial at the current coefficients that catches: learning is done.
  struct Caught {};
  const bool fork = options.jobs > 1;
  const auto trial = [&](const Eigen::VectorXd& r, const core::TrialContext& ctx) {
    TrialResult res;
    if (fork)
      res = decode(core::runInChild([&] { return encode(one(r)); }));
    else
      res = one(r);
    const bool caught = res.caught && res.held_at_end;
    {
      std::lock_guard<std::mutex> lock(mutex);
      records.push_back({ctx, r, res.performance.p, caught, res.diverged});
    }
    if (caught) throw Caught{};  // a perturbed trial that catches has learned it, too
    // The learner halves a step whose trial failed, and retries a failed perturbation the other way.
    if (res.diverged) throw core::TrialFailed("the simulation diverged");
    return res.performance.p;
  };
  bool stopped = false;
  try {
    if (options.method == LearningMethod::Newton) {
      outcome.learning = core::NewtonRaphsonLearner(lo).learn(r0, goal.target, trial, progress);
    } else {
      outcome.learning = runBaseline(options.method, r0, goal.target, trial, progress, lo,
                                     options.max_trials, run.setup().seed);
    }
  } catch (const Caught&) {
    stopped = true;
  }
  std::sort(records.begin(), records.end(),
            [](const Record& a, const Record& b) { return a.context.trial < b.context.trial; });
  // Parallel trials may run past the first catch; what counts ends there, as in a serial run.
  const auto first_catch =
      std::find_if(records.begin(), records.end(), [](const Record& r) { return r.caught; });
  if (first_catch != records.end()) records.erase(first_catch + 1, records.end());
  for (const auto& rec : records) {
    if ((rec.context.kind == core::TrialKind::Perturbation && !rec.caught) || rec.failed) continue;
    StepRow row;
    row.step = rec.context.step;
    row.trials_so_far = rec.context.trial + 1;
    row.r = rec.r;
    row.p = rec.p;
    row.e = goal.target - rec.p;
    row.error_norm = row.e.cwiseQuotient(goal.scales).norm();
    row.grasped = rec.caught;
    outcome.steps.push_back(row);
  }
  const int learner_trials = static_cast<int>(records.size());
  if (stopped) {
    const StepRow& last = outcome.steps.back();
    outcome.learning.status = core::LearningStatus::Converged;
    outcome.learning.message = "a trial at the current (or a perturbed) coefficients caught the branch";
    outcome.learning.r = last.r;
    outcome.learning.p = last.p;
    outcome.learning.error_norm = last.error_norm;
    outcome.learning.steps = last.step;
    outcome.learning.trials = learner_trials;
  }
  if (outcome.learning.r.size() == 0) {  // the very first trial failed: nothing was learned
    outcome.learning.r = r0;
    outcome.learning.p = designed.performance.p;
  }
  outcome.trials = learner_trials + 1;
  outcome.final_trial = one(outcome.learning.r);
  outcome.learned = outcome.final_trial.caught && outcome.final_trial.held_at_end;
  if (outcome.learned) outcome.learned_step = outcome.learning.steps;
  return outcome;
}

bool ContinuousOutcome::learned() const {
  return !gaps.empty() && gaps.back().learned && message.empty() &&
         static_cast<int>(gaps.size()) == total_gaps;
}

int ContinuousOutcome::trials() const {
  int n = 0;
  for (const auto& g : gaps) n += g.trials;
  return n;
}

ContinuousOutcome learnContinuous(BrachiationRun& run, const LearningOptions& options,
                                  const Eigen::VectorXd& r0,
                                  const std::function<void(int, const core::TrialRecord&)>& progress) {
  ContinuousOutcome out;
  out.total_gaps = static_cast<int>(run.gaps().size());
  Eigen::VectorXd start = r0;
  for (int g = 0; g < out.total_gaps; ++g) {
    if (g > 0) {
      try {
        run.prepareGap(g, out.coefficients);
      } catch (const core::Error& e) {
        out.message = e.what();
        break;
      }
    }
    core::TrialProgress report;
    if (progress) report = [&progress, g](const core::TrialRecord& t) { progress(g, t); };
    out.gaps.push_back(learnLocomotion(run, options, start, report, g));
    out.coefficients.push_back(out.gaps.back().learning.r);
    if (!out.gaps.back().learned) break;
    start = out.coefficients.back();
  }
  return out;
}

}  // namespace mloco::locomotion::brachiation
