#pragma once
// The learning run (paper eq. 5-18): Newton-Raphson learning of the locomotion coordinator's six
// coefficients from trials restored from the swing snapshot, each trial in its own process.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "core/baseline_optimisers.hpp"
#include "core/newton_raphson_learner.hpp"
#include "locomotion/brachiation/brachiation_run.hpp"

namespace mloco::locomotion::brachiation {

/// Desired performance p* and the error scales (see docs/brachiation.md): the free hand on the
/// target branch (d_hand* = x_hand* = 0) with the body's posture at the grasp (g_cog, theta_body,
/// theta_shld, x_neck) as the designed motion gives it, i.e. p*_3..6 = p_3..6 of the trial at
/// the designed coefficients `designed`. Meeting p* means: catch, with the designed posture.
struct PerformanceGoal {
  Eigen::VectorXd target;  ///< p*
  Eigen::VectorXd scales;  ///< per index, in its unit
};
PerformanceGoal performanceGoal(const Eigen::VectorXd& designed,
                                const BrachiationParams& params = BrachiationParams::defaults());

/// One learning step as the table shows it: the trial at the current coefficients r(s).
struct StepRow {
  int step = 0;
  int trials_so_far = 0;    ///< trials of the learner up to and including this one
  Eigen::VectorXd r, p, e;  ///< r(s), p(s), e(s) = p* - p(s)
  double error_norm = 0.0;  ///< |e_i / scale_i|
  bool grasped = false;     ///< the catch was confirmed by the force sensor and held
};

struct LearningOutcome {
  core::LearningResult learning;  ///< the learner's result (r, p: the last base trial)
  std::vector<StepRow> steps;     ///< one row per learning step
  TrialResult final_trial;        ///< at the learned coefficients
  bool learned = false;           ///< the branch physically caught and held at the learned r
  int learned_step = -1;          ///< step whose trial caught (0 = the designed coefficients)
  PerformanceGoal goal;
  int trials = 0;  ///< all trials: the designed-motion trial that fixes p*, then the learner's
};

/// Learns gap `gap` of `run` from its snapshot (prepare(), and prepareGap(gap) for gap > 0, must
/// have run). Trials run in child processes when options.jobs > 1, in this process otherwise; the
/// results are the same. The defaults are run.setup().params.learning.
LearningOutcome learnLocomotion(BrachiationRun& run, const LearningOptions& options,
                                const Eigen::VectorXd& r0, const core::TrialProgress& progress = {},
                                int gap = 0);

/// Learns gap 0, then each later gap from the snapshot at the start of its own locomotion (after
/// its secondary swing), starting from the previous gap's learned coefficients. Stops at the
/// first gap not learned; `message` tells why when a secondary swing or an earlier gap failed.
struct ContinuousOutcome {
  std::vector<LearningOutcome> gaps;          ///< per gap learned (or tried)
  std::vector<Eigen::VectorXd> coefficients;  ///< learned r per gap in `gaps`
  std::string message;
  int total_gaps = 0;
  bool learned() const;  ///< every gap of the run learned
  int trials() const;    ///< over all gaps
};
ContinuousOutcome learnContinuous(
    BrachiationRun& run, const LearningOptions& options, const Eigen::VectorXd& r0,
    const std::function<void(int gap, const core::TrialRecord&)>& progress = {});

}  // namespace mloco::locomotion::brachiation
