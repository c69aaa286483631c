#pragma once
// Newton-Raphson learning of behaviour-coordinator coefficients (paper eq. 5-11, perturbations
// eq. 14-18): find r such that the performance p(r), measured by trials, reaches the target p*.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace mloco::core {

/// How the gradient matrix is estimated from the trials of a step.
enum class GradientModel {
  Paper,   ///< p = W r (eq. 5): W = P R^-1 from the base and n-1 perturbed trials (eq. 7-9)
  Affine,  ///< p ~ p0 + J (r - r0): forward differences from the base and n perturbed trials
};

/// Where the exploration trials of a step go.
enum class Exploration {
  Coordinate,  ///< r + alpha e_j, one coefficient at a time (the paper, eq. 14-18)
  /// Beyond the paper: r + alpha q_k along the columns of a random rotation Q (seeded, a new one
  /// each exploration); every trial moves every coefficient, the model is the least-squares fit
  /// through them. Affine model only.
  Rotated,
};

enum class TrialKind {
  Base,          ///< the trial at the current coefficients, followed by an exploration
  Perturbation,  ///< r + alpha e_j, exploring around the base
  Broyden,       ///< the trial at the current coefficients that feeds a rank-one model update
};
const char* toString(TrialKind kind);

/// What a trial callback learns about the trial it runs.
struct TrialContext {
  int step = 0;   ///< learning step s
  int trial = 0;  ///< 0-based index over the whole run: deterministic, usable as a seed
  TrialKind kind = TrialKind::Base;
  /// index of the perturbed coefficient (rotated exploration: of the direction), -1 for base trials
  int perturbed = -1;
};

/// Thrown by a trial callback when the trial gave no usable performance (e.g. the robot fell).
class TrialFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs one trial at coefficients r and returns the performance vector p (m entries). Called from
/// several threads at once when jobs > 1: it must not share mutable state between calls.
using TrialFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd& r, const TrialContext&)>;

struct TrialRecord {
  TrialContext context;
  Eigen::VectorXd r;
  Eigen::VectorXd p;  ///< empty when the trial failed
  bool failed = false;
  std::string failure;
};

/// Called once per finished trial, serialised, possibly from a worker thread.
using TrialProgress = std::function<void(const TrialRecord&)>;

/// One learning step s: the state at r(s) and the update taken from it.
struct StepRecord {
  int step = 0;
  Eigen::VectorXd r, p, e;       ///< r(s), p(s), e(s) = p* - p(s)
  Eigen::VectorXd scaled_error;  ///< e_i / scale_i
  double error_norm = 0.0;       ///< |scaled_error|
  bool explored = false;         ///< the full perturbation set ran at this step
  bool broyden_update = false;   ///< the model was updated from this step's base trial alone
  Eigen::MatrixXd gradient;      ///< W (Paper) or J (Affine) used for the step
  double condition = std::numeric_limits<double>::quiet_NaN();  ///< of the scaled gradient
  bool damped = false;              ///< ill-conditioned: Levenberg-Marquardt step instead of W^-1 e
  bool clipped = false;             ///< the step was shortened to the per-component trust region
  bool bounded = false;             ///< a coefficient hit its lower or upper bound
  Eigen::VectorXd delta_r;          ///< applied Delta r(s); empty on the last record
  int trials_so_far = 0;            ///< trials of the whole run up to the end of this step
  std::vector<TrialRecord> trials;  ///< trials run during this step, in index order
  std::vector<std::string> messages;
};

enum class LearningStatus {
  Converged,            ///< |scaled error| < tolerance
  MaxSteps,             ///< max_steps updates without converging
  BaseTrialFailed,      ///< the trial at the current coefficients failed and backtracking did not help
  PerturbationFailed,   ///< a perturbed trial failed in both directions
  NoSensitivity,        ///< the performance does not respond to any coefficient (W = 0)
  SingularExploration,  ///< Paper model: R is singular (last coefficient zero)
  Stalled,              ///< the bounds leave no room to move
};
const char* toString(LearningStatus status);

struct LearningResult {
  LearningStatus status = LearningStatus::MaxSteps;
  std::string message;
  Eigen::VectorXd r;  ///< the last evaluated coefficients
  Eigen::VectorXd p;  ///< and their performance
  double error_norm = std::numeric_limits<double>::infinity();
  int steps = 0;   ///< Newton updates applied
  int trials = 0;  ///< trials run, failed ones included
  std::vector<StepRecord> history;
  bool converged() const { return status == LearningStatus::Converged; }
};

struct LearnerOptions {
  GradientModel model = GradientModel::Paper;
  /// Reuse trials: after the first step, update the model by a rank-one Broyden update from each
  /// new base trial (1 trial per step) and re-explore only when the error did not decrease.
  bool broyden = false;
  double alpha = 0.05;  ///< perturbation added to a coefficient (eq. 14-18)
  Exploration exploration = Exploration::Coordinate;
  std::uint64_t exploration_seed = 1;  ///< seeds the rotations of Exploration::Rotated
  /// Beyond the paper: after an exploration, step from its trial with the smallest error when that
  /// beats the base trial (the affine model is re-anchored there), not from the base.
  bool step_from_best = false;
  /// Beyond the paper: a step longer than the trust region is fitted into it by Levenberg-Marquardt
  /// damping (the damping that makes its largest component the radius), not by scaling the
  /// Gauss-Newton step down: near-flat directions of the model (small singular values, often
  /// noise) no longer set the direction of a shortened step.
  bool trust_damping = false;
  /// Beyond the paper (with broyden): a step whose base trial did not lower the error is not
  /// explored from; the learner goes back to the point it left (the best so far, its trial not run
  /// again), explores afresh there (along a new rotation) and steps within half the rejected step.
  bool return_to_best = false;
  int max_steps = 10;            ///< most Newton updates
  double tolerance = 1.0;        ///< converged when |e_i / scale_i| has norm below this
  Eigen::VectorXd error_scales;  ///< per performance index, in its unit; empty = all 1
  double max_condition = 1e6;    ///< above it (scaled W) the step is damped
  double max_step = 0.5;         ///< per-component trust region |Delta r_j|; <= 0: none
  Eigen::VectorXd lower, upper;  ///< bounds on r; empty = unbounded
  int max_backtracks = 3;        ///< halvings of a step whose base trial failed (or rose)
  /// Beyond the paper: a step whose base trial has a larger error than the point it left is
  /// halved (up to max_backtracks times) instead of accepted, so the error never rises while a
  /// shorter step may still help.
  bool backtrack_on_increase = false;
  int jobs = 1;  ///< worker threads for the trials of a step
  /// Coefficients known to give a usable trial (e.g. a designed motion); empty = none. A failed
  /// first trial is retried halfway toward them (up to max_backtracks times) instead of ending.
  Eigen::VectorXd fallback;
  /// A step whose base trial failed is halved up to max_backtracks times; if it still fails the
  /// learner goes back to the last point that ran, explores afresh there and takes a step within
  /// this fraction of the trust region (up to max_retreats times before it gives up).
  double retreat_radius = 0.25;
  int max_retreats = 2;
  /// Beyond the paper: indices that jump (the scaled error grows by more than this factor in one
  /// step) are treated like a failed base trial: the step is halved. <= 1: off.
  double jump_ratio = 0.0;
};

class NewtonRaphsonLearner {
 public:
  /// Throws InputError for invalid options.
  explicit NewtonRaphsonLearner(LearnerOptions options);
  const LearnerOptions& options() const { return options_; }

  /// Learns from r0 toward the target p*; throws InputError for inconsistent sizes or a trial
  /// returning the wrong number of indices. Exceptions other than TrialFailed from the callback
  /// propagate once the running trials have finished.
  LearningResult learn(const Eigen::VectorXd& r0, const Eigen::VectorXd& target, const TrialFunction& trial,
                       const TrialProgress& progress = {}) const;

 private:
  LearnerOptions options_;
};

}  // namespace mloco::core
