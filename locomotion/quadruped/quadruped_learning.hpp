#pragma once
// Learning the quadruped gait's coefficients from walking trials with the paper's Newton-Raphson
// learner (locomotion/learning/trial_learning.hpp): each trial walks straight for a few seconds
// from the knuckle stance; its performance index is the speed made good after the start, and the
// trial succeeds when that reaches the target speed without a fall.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "locomotion/learning/trial_learning.hpp"
#include "locomotion/quadruped/quadruped_controller.hpp"
#include "locomotion/walking/walk_run.hpp"

namespace mloco::locomotion::quadruped {

struct GaitLearningSetup {
  walking::WalkSetup walk;     ///< world, model, start, variations; goal and duration are the trials'
  double target_speed = 0.25;  ///< [m/s] made good
  double trial_time = 6.0;     ///< [s] simulated per trial
  double settle_time = 2.0;    ///< [s] from the start before the speed is measured
  /// Which gait coefficients learn (indices into the controller's kCoefficients; the others stay 1).
  std::vector<int> learned{0};
  learning::LearningOptions options = defaultOptions();

  static learning::LearningOptions defaultOptions();
};

struct GaitLearningResult {
  learning::SearchResult search;
  Eigen::VectorXd learned;       ///< the learned values at the result (the success, else the last trial)
  Eigen::VectorXd coefficients;  ///< the controller's full vector at the result
  double speed = 0.0;            ///< made good in the result's trial [m/s]
};

/// The controller's coefficient vector for the learned values `r` (the others 1).
Eigen::VectorXd gaitCoefficients(const GaitLearningSetup& setup, const Eigen::VectorXd& r);
/// The speed made good [m/s] along the start heading in `samples` after `settle` [s].
double speedMadeGood(const std::vector<walking::WalkSample>& samples, double heading, double settle);
/// Learns from `r0` (one value per learned coefficient); `progress` sees every trial.
GaitLearningResult learnGait(const GaitLearningSetup& setup, const Eigen::VectorXd& r0,
                             const core::TrialProgress& progress = {});

}  // namespace mloco::locomotion::quadruped
