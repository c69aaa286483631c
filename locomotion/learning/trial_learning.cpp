#include "locomotion/learning/trial_learning.hpp"

#include <algorithm>
#include <memory>
#include <mutex>

#include "core/check.hpp"
#include "core/trial_runner.hpp"

namespace mloco::locomotion::learning {
namespace {

/// A trial outcome <-> numbers over the pipe: p, success, failed.
std::vector<double> encode(const TrialOutcome& t) {
  std::vector<double> v(t.p.data(), t.p.data() + t.p.size());
  v.push_back(t.success ? 1.0 : 0.0);
  v.push_back(t.failed ? 1.0 : 0.0);
  return v;
}

TrialOutcome decode(const std::vector<double>& v) {
  MLOCO_DEMAND(v.size() >= 2, "a trial process returned a malformed result");
  TrialOutcome t;
  t.p = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size() - 2));
  t.success = v[v.size() - 2] > 0.5;
  t.failed = v[v.size() - 1] > 0.5;
  return t;
}

core::LearnerOptions learnerOptions(const LearningOptions& o, const Eigen::VectorXd& scales, int n,
                                    std::uint64_t seed) {
  core::LearnerOptions lo;
  lo.alpha = o.alpha;
  lo.exploration = o.exploration;
  lo.exploration_seed = seed;
  lo.step_from_best = o.step_from_best;
  lo.trust_damping = o.trust_damping;
  lo.return_to_best = o.return_to_best;
  lo.max_steps = o.max_steps;
  lo.tolerance = o.tolerance;
  lo.error_scales = scales;
  lo.broyden = o.broyden;
  lo.model = o.model;
  lo.jobs = std::max(1, o.jobs);
  lo.lower = Eigen::VectorXd::Constant(n, o.lower);
  lo.upper = Eigen::VectorXd::Constant(n, o.upper);
  lo.max_step = o.max_step;
  lo.backtrack_on_increase = o.backtrack;
  lo.fallback = Eigen::VectorXd::Ones(n);  // the designed motion: a failed first trial retries toward it
  return lo;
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

SearchResult learnFromTrials(const Eigen::VectorXd& r0, const Eigen::VectorXd& target,
                             const Eigen::VectorXd& scales, const LearningOptions& options, const Trial& run,
                             const core::TrialProgress& progress, std::uint64_t seed) {
  const core::LearnerOptions lo = learnerOptions(options, scales, static_cast<int>(r0.size()), seed);
  SearchResult out;
  std::mutex mutex;
  /// Thrown by the trial that succeeds: learning is done.
  struct Succeeded {};
  // Parallel trials run in children of a server forked now, before the learner starts its threads.
  std::unique_ptr<core::TrialServer> server;
  if (options.jobs > 1)
    server = std::make_unique<core::TrialServer>([&run](const std::vector<double>& r) {
      return encode(run(Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()))));
    });
  const auto trial = [&](const Eigen::VectorXd& r, const core::TrialContext& ctx) {
    const TrialOutcome res =
        server ? decode(server->call(std::vector<double>(r.data(), r.data() + r.size()))) : run(r);
    {
      std::lock_guard<std::mutex> lock(mutex);
      out.rows.push_back({ctx, r, res.p, res.success, res.failed});
    }
    if (res.success) throw Succeeded{};  // a perturbed trial that succeeds has learned it, too
    // The learner halves a step whose trial failed, and retries a failed perturbation the other way.
    if (res.failed) throw core::TrialFailed("the simulation diverged");
    return res.p;
  };
  try {
    if (options.method == LearningMethod::Newton)
      out.learning = core::NewtonRaphsonLearner(lo).learn(r0, target, trial, progress);
    else
      out.learning = runBaseline(options.method, r0, target, trial, progress, lo, options.max_trials, seed);
  } catch (const Succeeded&) {
    out.succeeded = true;
  }
  std::sort(out.rows.begin(), out.rows.end(),
            [](const TrialRow& a, const TrialRow& b) { return a.context.trial < b.context.trial; });
  // Parallel trials may run past the first success; what counts ends there, as in a serial run.
  const auto first =
      std::find_if(out.rows.begin(), out.rows.end(), [](const TrialRow& r) { return r.success; });
  if (first != out.rows.end()) out.rows.erase(first + 1, out.rows.end());
  return out;
}

}  // namespace mloco::locomotion::learning
