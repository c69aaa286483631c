#pragma once
// The learning run (paper eq. 5-18): Newton-Raphson learning of the locomotion coordinator's six
// coefficients from trials restored from the swing snapshot, each trial in its own process.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/newton_raphson_learner.hpp"
#include "locomotion/brachiation/brachiation_run.hpp"

namespace mloco::locomotion::brachiation {

/// Desired performance p* and the error scales for `style` at the geometry of `run`'s first gap
/// (see docs/brachiation.md: meeting them means the hand is on the branch with the body hanging
/// between the two branches).
struct PerformanceGoal {
  Eigen::VectorXd target;  ///< p*
  Eigen::VectorXd scales;  ///< per index, in its unit
};
PerformanceGoal performanceGoal(const BrachiationRun& run);

struct LearningOptions {
  int jobs = 1;          ///< trials in parallel (processes)
  bool broyden = false;  ///< learner's rank-one updates between explorations
  int max_steps = 8;
  double alpha = 0.05;
  double tolerance = 1.0;
};

struct LearningOutcome {
  core::LearningResult learning;
  TrialResult final_trial;  ///< at the learned coefficients
  bool learned = false;     ///< error below tolerance and the branch physically held
  /// Trials whose catch was confirmed and held, by trial index.
  std::vector<bool> trial_caught;
};

/// Learns gap 0 of `run` (prepare() must have run). Trials run in child processes when
/// options.jobs > 1, in this process otherwise; the results are the same.
LearningOutcome learnLocomotion(BrachiationRun& run, const LearningOptions& options,
                                const Eigen::VectorXd& r0,
                                const core::TrialProgress& progress = {});

}  // namespace mloco::locomotion::brachiation
