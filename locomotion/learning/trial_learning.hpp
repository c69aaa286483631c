#pragma once
// Learning a mode's coefficients from simulated trials, for any mode: the paper's Newton-Raphson
// learner (core::NewtonRaphsonLearner) or a reference optimiser (core/baseline_optimisers.hpp)
// proposes coefficients, a trial function runs the motion and reports its performance indices and
// whether it succeeded. Learning ends at the first trial (base or perturbed) that succeeds; a trial
// that fails (e.g. diverged) is counted and told to the learner. With jobs > 1 trials run in child
// processes (ODE keeps global state) and only the trials up to the first success, in trial order,
// count, so the result equals a serial run.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/baseline_optimisers.hpp"
#include "core/newton_raphson_learner.hpp"

namespace mloco::locomotion::learning {

/// Who proposes the coefficients: the paper's Newton-Raphson learner, or a reference optimiser on
/// the same trials, to compare the trials they need.
enum class LearningMethod { Newton, FiniteDifference, Evolution };

struct LearningOptions {
  LearningMethod method = LearningMethod::Newton;
  core::GradientModel model = core::GradientModel::Affine;
  bool broyden = false;    ///< learner's rank-one updates between explorations
  bool backtrack = false;  ///< reject steps that raise the error (core::LearnerOptions)
  int max_steps = 0;
  double max_step = 0.0;  ///< trust region per coefficient and step
  double alpha = 0.0;
  core::Exploration exploration = core::Exploration::Coordinate;
  bool step_from_best = false;      ///< step from the exploration's best trial (core::LearnerOptions)
  bool trust_damping = false;       ///< damp a step into the trust region (core::LearnerOptions)
  bool return_to_best = false;      ///< re-explore at the best point after a worse step (core)
  int max_trials = 0;               ///< trial budget of the reference optimisers
  double lower = 0.0, upper = 0.0;  ///< coefficient bounds
  /// The learner's own guard; learning ends at the first successful trial, so a small error
  /// without success is no success.
  double tolerance = 0.0;
  int jobs = 1;  ///< trials in parallel (processes)
};

/// What one trial gives the learner.
struct TrialOutcome {
  Eigen::VectorXd p;     ///< performance indices
  bool success = false;  ///< the motion did what it was for (e.g. caught and held the branch)
  bool failed = false;   ///< no usable indices (e.g. the simulation diverged)
};
/// Runs one trial at coefficients r (called from one thread; in a child process when jobs > 1).
using Trial = std::function<TrialOutcome(const Eigen::VectorXd& r)>;

/// One counted trial.
struct TrialRow {
  core::TrialContext context;
  Eigen::VectorXd r, p;
  bool success = false;
  bool failed = false;
};

struct SearchResult {
  core::LearningResult learning;  ///< the learner's result; r, p: the success when there was one
  std::vector<TrialRow> rows;     ///< every counted trial, in trial order
  bool succeeded = false;         ///< a trial succeeded
};

/// Learns from r0 towards `target` with error `scales`; `seed` seeds the evolution strategy.
SearchResult learnFromTrials(const Eigen::VectorXd& r0, const Eigen::VectorXd& target,
                             const Eigen::VectorXd& scales, const LearningOptions& options,
                             const Trial& trial, const core::TrialProgress& progress, std::uint64_t seed);

}  // namespace mloco::locomotion::learning
