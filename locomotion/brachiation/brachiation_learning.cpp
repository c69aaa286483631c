#include "locomotion/brachiation/brachiation_learning.hpp"

#include <algorithm>
#include <cmath>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "locomotion/learning/trial_learning.hpp"

namespace mloco::locomotion::brachiation {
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
                                const Eigen::VectorXd& r0, const core::TrialProgress& progress, int gap) {
  const auto one = [&run, gap](const Eigen::VectorXd& r) { return run.trial({r}, 1, {}, nullptr, gap); };
  const TrialResult designed = one(r0);
  if (designed.unusable)  // the goal p* comes from this trial's indices
    throw core::Error(core::ExitCode::Failure, "gap " + std::to_string(gap + 1) + ": " + designed.message);
  const PerformanceGoal goal = performanceGoal(designed.performance.p, run.setup().params);
  LearningOutcome outcome;
  outcome.goal = goal;
  const learning::Trial trial = [&](const Eigen::VectorXd& r) {
    const TrialResult res = one(r);
    return learning::TrialOutcome{res.performance.p, res.caught && res.held_at_end,
                                  res.diverged || res.unusable};
  };
  const learning::SearchResult search =
      learning::learnFromTrials(r0, goal.target, goal.scales, options, trial, progress, run.setup().seed);
  outcome.learning = search.learning;
  const bool stopped = search.succeeded;
  for (const auto& rec : search.rows) {
    if ((rec.context.kind == core::TrialKind::Perturbation && !rec.success) || rec.failed) continue;
    StepRow row;
    row.step = rec.context.step;
    row.trials_so_far = rec.context.trial + 1;
    row.r = rec.r;
    row.p = rec.p;
    row.e = goal.target - rec.p;
    row.error_norm = row.e.cwiseQuotient(goal.scales).norm();
    row.grasped = rec.success;
    outcome.steps.push_back(row);
  }
  const int learner_trials = static_cast<int>(search.rows.size());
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
