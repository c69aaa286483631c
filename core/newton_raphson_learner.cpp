#include "core/newton_raphson_learner.hpp"

#include "core/check.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>

#include "core/errors.hpp"
#include "core/thread_pool.hpp"

namespace mloco::core {

const char* toString(TrialKind kind) {
  switch (kind) {
    case TrialKind::Base:
      return "base";
    case TrialKind::Perturbation:
      return "perturbation";
    case TrialKind::Broyden:
      return "broyden";
  }
  return "unknown";
}

const char* toString(LearningStatus status) {
  switch (status) {
    case LearningStatus::Converged:
      return "converged";
    case LearningStatus::MaxSteps:
      return "max-steps";
    case LearningStatus::BaseTrialFailed:
      return "base-trial-failed";
    case LearningStatus::PerturbationFailed:
      return "perturbation-failed";
    case LearningStatus::NoSensitivity:
      return "no-sensitivity";
    case LearningStatus::SingularExploration:
      return "singular-exploration";
    case LearningStatus::Stalled:
      return "stalled";
  }
  return "unknown";
}

namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

constexpr const char* kField = "learner";

/// One learn() call: the trial runner, the model and the history.
class Run {
 public:
  Run(const LearnerOptions& o, const Eigen::VectorXd& target, const TrialFunction& trial,
      const TrialProgress& progress)
      : o_(o), target_(target), trial_(trial), progress_(progress), pool_(o.jobs), rng_(o.exploration_seed) {
    scales_ = o.error_scales.size() ? o.error_scales : Eigen::VectorXd::Ones(target.size());
  }

  LearningResult learn(const Eigen::VectorXd& r0);

 private:
  /// Runs the given trials (r and context filled in) and stores p / failure by index.
  void runTrials(std::vector<TrialRecord>& trials);
  TrialRecord makeTrial(int step, TrialKind kind, int perturbed, const Eigen::VectorXd& r) {
    TrialRecord t;
    t.context = {step, next_trial_++, kind, perturbed};
    t.r = r;
    return t;
  }
  /// Perturbed coefficient vectors around r: +alpha, or -alpha where +alpha leaves the bounds.
  std::vector<TrialRecord> perturbations(int step, const Eigen::VectorXd& r);
  double perturbationSign(const Eigen::VectorXd& r, int j) const;
  /// A random rotation (Haar-distributed, from the seeded stream) for Exploration::Rotated.
  Eigen::MatrixXd randomRotation(int n);
  /// r moved by offset, or by -offset where +offset leaves the bounds, clamped into them.
  Eigen::VectorXd explorationPoint(const Eigen::VectorXd& r, const Eigen::VectorXd& offset) const;
  Eigen::VectorXd clampToBounds(Eigen::VectorXd r) const;
  /// Runs the exploration around base (r, p) and builds the gradient; false with a status on
  /// failure.
  bool explore(StepRecord& rec, std::vector<TrialRecord> trials, LearningResult& result);
  bool buildModel(StepRecord& rec, const std::vector<TrialRecord>& pert, LearningResult& result);
  void broydenUpdate(const Eigen::VectorXd& r, const Eigen::VectorXd& p);
  /// LearnerOptions::step_from_best: the record (and the model's anchor) moves to the exploration
  /// trial with the smallest error when it beats the base; returns the coefficients to step from.
  Eigen::VectorXd moveToBestTrial(StepRecord& rec, LearningResult& result);
  /// LearnerOptions::return_to_best: the record moves back to the point (r, p) measured before.
  void returnTo(StepRecord& rec, LearningResult& result, const Eigen::VectorXd& r, const Eigen::VectorXd& p);
  /// Delta r from the (scaled) gradient; false with a status if there is no usable direction.
  bool solveStep(StepRecord& rec, LearningResult& result, double radius);
  void finish(LearningResult& result, LearningStatus status, std::string message);
  /// finish() for the step helpers, which report "no step" by returning false.
  bool fail(LearningResult& result, LearningStatus status, std::string message) {
    finish(result, status, std::move(message));
    return false;
  }

  const LearnerOptions& o_;
  const Eigen::VectorXd& target_;
  const TrialFunction& trial_;
  const TrialProgress& progress_;
  ThreadPool pool_;
  std::mutex progress_mutex_;
  Eigen::VectorXd scales_;
  int next_trial_ = 0;
  Eigen::MatrixXd model_;  ///< W or J
  bool have_model_ = false;
  Eigen::VectorXd model_r_, model_p_;  ///< the point the Affine model is anchored at
  std::vector<StepRecord> history_;
  std::mt19937_64 rng_;
};

void Run::runTrials(std::vector<TrialRecord>& trials) {
  const auto m = target_.size();
  pool_.run(trials.size(), [&](std::size_t i) {
    TrialRecord& t = trials[i];
    try {
      Eigen::VectorXd p = trial_(t.r, t.context);
      if (p.size() != m)
        throw internalError("performance", "trial returned " + std::to_string(p.size()) +
                                               " indices, the target has " + std::to_string(m));
      if (!p.allFinite()) {
        t.failed = true;
        t.failure = "non-finite performance";
      } else {
        t.p = std::move(p);
      }
    } catch (const TrialFailed& e) {
      t.failed = true;
      t.failure = e.what();
    }
    if (progress_) {
      std::lock_guard<std::mutex> lock(progress_mutex_);
      progress_(t);
    }
  });
}

double Run::perturbationSign(const Eigen::VectorXd& r, int j) const {
  if (o_.upper.size() && r[j] + o_.alpha > o_.upper[j]) return -1.0;
  return 1.0;
}

Eigen::MatrixXd Run::randomRotation(int n) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd g(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g(i, j) = normal(rng_);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  // Signs from R's diagonal make the distribution uniform over rotations.
  for (int j = 0; j < n; ++j)
    if (qr.matrixQR()(j, j) < 0.0) q.col(j) = -q.col(j);
  return q;
}

Eigen::VectorXd Run::clampToBounds(Eigen::VectorXd r) const {
  for (int j = 0; j < r.size(); ++j) {
    if (o_.lower.size()) r[j] = std::max(r[j], o_.lower[j]);
    if (o_.upper.size()) r[j] = std::min(r[j], o_.upper[j]);
  }
  return r;
}

Eigen::VectorXd Run::explorationPoint(const Eigen::VectorXd& r, const Eigen::VectorXd& offset) const {
  const Eigen::VectorXd plus = r + offset;
  return clampToBounds(clampToBounds(plus) == plus ? plus : Eigen::VectorXd(r - offset));
}

std::vector<TrialRecord> Run::perturbations(int step, const Eigen::VectorXd& r) {
  const int n = static_cast<int>(r.size());
  if (o_.exploration == Exploration::Rotated) {
    const Eigen::MatrixXd q = randomRotation(n);
    std::vector<TrialRecord> out;
    for (int k = 0; k < n; ++k)
      out.push_back(makeTrial(step, TrialKind::Perturbation, k, explorationPoint(r, o_.alpha * q.col(k))));
    return out;
  }
  const int count = o_.model == GradientModel::Paper ? n - 1 : n;  // eq. 14-18 skip the last
  std::vector<TrialRecord> out;
  for (int j = 0; j < count; ++j) {
    Eigen::VectorXd rj = r;
    rj[j] += perturbationSign(r, j) * o_.alpha;
    out.push_back(makeTrial(step, TrialKind::Perturbation, j, rj));
  }
  return out;
}

bool Run::explore(StepRecord& rec, std::vector<TrialRecord> pert, LearningResult& result) {
  // A failed perturbation is retried once in the opposite direction, if the bounds allow it.
  std::vector<TrialRecord> retries;
  for (const auto& t : pert) {
    if (!t.failed) continue;
    const int j = t.context.perturbed;
    Eigen::VectorXd rj = rec.r;  // the mirrored offset
    if (o_.exploration == Exploration::Rotated)
      rj -= t.r - rec.r;
    else
      rj[j] -= t.r[j] - rec.r[j];
    const bool inside = clampToBounds(rj) == rj;
    rec.messages.push_back("perturbation of coefficient " + std::to_string(j) + " failed (" + t.failure +
                           ")" + (inside ? ": retrying the other direction" : ""));
    if (!inside) return fail(result, LearningStatus::PerturbationFailed, rec.messages.back());
    retries.push_back(makeTrial(rec.step, TrialKind::Perturbation, j, rj));
  }
  if (!retries.empty()) {
    runTrials(retries);
    rec.trials.insert(rec.trials.end(), retries.begin(), retries.end());
    for (const auto& t : retries) {
      if (!t.failed) {
        for (auto& orig : pert)
          if (orig.context.perturbed == t.context.perturbed) orig = t;
        continue;
      }
      return fail(result, LearningStatus::PerturbationFailed,
                  "perturbation of coefficient " + std::to_string(t.context.perturbed) +
                      " failed in both directions (" + t.failure + ")");
    }
  }
  rec.explored = true;
  return buildModel(rec, pert, result);
}

bool Run::buildModel(StepRecord& rec, const std::vector<TrialRecord>& pert, LearningResult& result) {
  const auto n = rec.r.size(), m = rec.p.size();
  if (o_.model == GradientModel::Paper) {
    // Eq. (7)-(9): columns are the trials; W = P R^-1.
    Eigen::MatrixXd R(n, n), P(m, n);
    R.col(0) = rec.r;
    P.col(0) = rec.p;
    for (std::size_t k = 0; k < pert.size(); ++k) {
      R.col(k + 1) = pert[k].r;
      P.col(k + 1) = pert[k].p;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(R);
    if (!lu.isInvertible())
      return fail(result, LearningStatus::SingularExploration,
                  "R(s) is singular: the paper model needs the last coefficient non-zero; use "
                  "the affine model");
    model_ = P * lu.inverse();
  } else if (o_.exploration == Exploration::Rotated) {
    // Least squares through the trials: P - p0 = J (R - r0), R - r0 square and full rank.
    Eigen::MatrixXd dR(n, n), dP(m, n);
    for (std::size_t k = 0; k < pert.size(); ++k) {
      dR.col(k) = pert[k].r - rec.r;
      dP.col(k) = pert[k].p - rec.p;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(dR.transpose());
    if (!lu.isInvertible())
      return fail(result, LearningStatus::SingularExploration,
                  "the exploration trials do not span the coefficients (clamped at the bounds)");
    model_ = lu.solve(dP.transpose()).transpose();
  } else {
    model_.resize(m, n);
    for (const auto& t : pert) {
      const int j = t.context.perturbed;
      model_.col(j) = (t.p - rec.p) / (t.r[j] - rec.r[j]);
    }
  }
  have_model_ = true;
  model_r_ = rec.r;
  model_p_ = rec.p;
  return true;
}

void Run::broydenUpdate(const Eigen::VectorXd& r, const Eigen::VectorXd& p) {
  // Smallest change of the model that reproduces the new trial (the secant condition).
  // A zero direction carries no secant information: keep the model.
  if (o_.model == GradientModel::Paper) {
    if (r.squaredNorm() > 0.0) model_ += (p - model_ * r) * r.transpose() / r.squaredNorm();
  } else {
    const Eigen::VectorXd dr = r - model_r_;
    if (dr.squaredNorm() > 0.0) model_ += ((p - model_p_) - model_ * dr) * dr.transpose() / dr.squaredNorm();
  }
  model_r_ = r;
  model_p_ = p;
}

Eigen::VectorXd Run::moveToBestTrial(StepRecord& rec, LearningResult& result) {
  const TrialRecord* best = nullptr;
  double best_norm = rec.error_norm;
  for (const auto& t : rec.trials) {
    if (t.failed || t.context.kind != TrialKind::Perturbation) continue;
    const double norm = (target_ - t.p).cwiseQuotient(scales_).norm();
    if (norm < best_norm) {
      best_norm = norm;
      best = &t;
    }
  }
  if (!best) return rec.r;
  rec.messages.push_back(format("stepping from exploration trial %.0f (error %.3g < %.3g)",
                                best->context.trial, best_norm, rec.error_norm));
  rec.r = best->r;
  rec.p = best->p;
  rec.e = target_ - best->p;
  rec.scaled_error = rec.e.cwiseQuotient(scales_);
  rec.error_norm = best_norm;
  model_r_ = rec.r;
  model_p_ = rec.p;
  result.r = rec.r;
  result.p = rec.p;
  result.error_norm = best_norm;
  return rec.r;
}

/// The Levenberg-Marquardt damping lambda whose step V diag(s / (s^2 + lambda)) ue has its largest
/// component at the radius (bisection in log lambda; the step shrinks as lambda grows).
double trustDamping(const Eigen::VectorXd& sigma, const Eigen::VectorXd& ue, const Eigen::MatrixXd& v,
                    double radius) {
  const auto largest = [&](double lambda) {
    Eigen::VectorXd gain(sigma.size());
    for (int i = 0; i < sigma.size(); ++i) gain[i] = sigma[i] / (sigma[i] * sigma[i] + lambda);
    return (v * (gain.asDiagonal() * ue)).cwiseAbs().maxCoeff();
  };
  double hi = sigma[0] * sigma[0];
  for (int i = 0; i < 60 && largest(hi) > radius; ++i) hi *= 4.0;
  double lo = hi * 1e-12;
  for (int i = 0; i < 50; ++i) {
    const double mid = std::sqrt(lo * hi);
    (largest(mid) > radius ? lo : hi) = mid;
  }
  return hi;
}

void Run::returnTo(StepRecord& rec, LearningResult& result, const Eigen::VectorXd& r,
                   const Eigen::VectorXd& p) {
  rec.r = r;
  rec.p = p;
  rec.e = target_ - p;
  rec.scaled_error = rec.e.cwiseQuotient(scales_);
  rec.messages.push_back(format("back to the point it left (error %.3g)", rec.scaled_error.norm()));
  rec.error_norm = rec.scaled_error.norm();
  result.r = r;
  result.p = p;
  result.error_norm = rec.error_norm;
}

bool Run::solveStep(StepRecord& rec, LearningResult& result, double radius) {
  // Work in scaled indices (e_i / scale_i) so m and rad weigh alike in the SVD and the damping.
  const Eigen::MatrixXd Ws = scales_.cwiseInverse().asDiagonal() * model_;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ws, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  rec.gradient = model_;
  const double smax = sigma.size() ? sigma[0] : 0.0;
  if (!(smax > 0.0) || !std::isfinite(smax))
    return fail(result, LearningStatus::NoSensitivity,
                "the performance does not respond to the coefficients (gradient matrix is zero)");
  const double smin = sigma[sigma.size() - 1];
  // Fewer indices than coefficients: min-norm step, the condition is over the rows' rank.
  rec.condition = smin > 0.0 ? smax / smin : std::numeric_limits<double>::infinity();
  Eigen::VectorXd gain(sigma.size());
  if (rec.condition > o_.max_condition || !std::isfinite(rec.condition)) {
    const double lambda = smax * smax / o_.max_condition;
    for (int i = 0; i < sigma.size(); ++i) gain[i] = sigma[i] / (sigma[i] * sigma[i] + lambda);
    rec.damped = true;
    rec.messages.push_back(
        format("gradient matrix ill-conditioned (condition %.3g > %.3g): damped least-squares step, "
               "lambda %.3g",
               rec.condition, o_.max_condition, lambda));
  } else {
    gain = sigma.cwiseInverse();  // eq. (10): Delta r = W^-1 e
  }
  const Eigen::VectorXd ue = svd.matrixU().transpose() * rec.scaled_error;
  Eigen::VectorXd dr = svd.matrixV() * (gain.asDiagonal() * ue);
  if (o_.trust_damping && radius > 0.0 && dr.cwiseAbs().maxCoeff() > radius) {
    const double lambda = trustDamping(sigma, ue, svd.matrixV(), radius);
    for (int i = 0; i < sigma.size(); ++i) gain[i] = sigma[i] / (sigma[i] * sigma[i] + lambda);
    dr = svd.matrixV() * (gain.asDiagonal() * ue);
    rec.damped = true;
    rec.messages.push_back(
        format("step damped into the trust region (lambda %.3g, sigma max %.3g)", lambda, smax));
  }
  const double largest = dr.cwiseAbs().maxCoeff();
  if (radius > 0.0 && largest > radius) {
    dr *= radius / largest;
    rec.clipped = true;
    rec.messages.push_back(
        format("step shortened to the trust region (largest component %.3g > %.3g)", largest, radius));
  }
  Eigen::VectorXd next = rec.r + dr;  // eq. (11)
  for (int j = 0; j < next.size(); ++j) {
    const double lo = o_.lower.size() ? o_.lower[j] : -INFINITY;
    const double hi = o_.upper.size() ? o_.upper[j] : INFINITY;
    if (next[j] < lo || next[j] > hi) {
      next[j] = std::min(std::max(next[j], lo), hi);
      rec.bounded = true;
      rec.messages.push_back("coefficient " + std::to_string(j) + " held at its bound");
    }
  }
  rec.delta_r = next - rec.r;
  if (!(rec.delta_r.cwiseAbs().maxCoeff() > 0.0))
    return fail(result, LearningStatus::Stalled, "the bounds on the coefficients leave no room for the step");
  return true;
}

void Run::finish(LearningResult& result, LearningStatus status, std::string message) {
  result.status = status;
  result.message = std::move(message);
}

LearningResult Run::learn(const Eigen::VectorXd& r0) {
  LearningResult result;
  Eigen::VectorXd r = r0;
  Eigen::VectorXd last_r, last_p, last_dr;
  double last_error = std::numeric_limits<double>::infinity();
  int backtracks = 0, retreats = 0;
  bool retreat_pending = false;
  double radius = o_.max_step;
  StepRecord rec;
  for (int step = 0;;) {
    rec.step = step;
    const bool explore_now = !o_.broyden || !have_model_;
    // The base trial runs alone: if it already meets the target, no exploration is spent.
    std::vector<TrialRecord> batch;
    if (retreat_pending) {
      // Back at a point measured before: its trial is not run again.
      TrialRecord known;
      known.context = {step, history_.back().trials.front().context.trial, TrialKind::Base, -1};
      known.r = r;
      known.p = history_.back().p;
      batch.push_back(known);
    } else {
      batch.push_back(makeTrial(step, explore_now ? TrialKind::Base : TrialKind::Broyden, -1, r));
      runTrials(batch);
      rec.trials.push_back(batch.front());
    }
    result.trials = next_trial_;
    const TrialRecord& base = batch.front();
    if (base.failed && step == 0) {
      // Nothing has run yet: retry halfway toward coefficients known to run, if any.
      if (o_.fallback.size() == r.size() && backtracks < o_.max_backtracks && r != o_.fallback) {
        ++backtracks;
        rec.messages.push_back("first trial failed (" + base.failure +
                               "): retrying halfway toward the fallback");
        r = 0.5 * (r + o_.fallback);
        continue;
      }
      rec.messages.push_back("trial at the current coefficients failed: " + base.failure);
      rec.r = r;
      rec.trials_so_far = next_trial_;
      history_.push_back(rec);
      finish(result, LearningStatus::BaseTrialFailed, rec.messages.back());
      break;
    }
    double jumped = 0.0;
    if (!base.failed && step > 0 && o_.jump_ratio > 1.0 && backtracks < o_.max_backtracks) {
      const double norm = (target_ - base.p).cwiseQuotient(scales_).norm();
      if (norm > o_.jump_ratio * last_error) jumped = norm;
    }
    if (base.failed || jumped > 0.0) {
      const std::string why = base.failed ? "trial failed (" + base.failure + ")"
                                          : format("error jumped (%.3g -> %.3g)", last_error, jumped);
      if (backtracks < o_.max_backtracks) {
        ++backtracks;
        last_dr *= 0.5;
        r = last_r + last_dr;
        history_.back().delta_r = last_dr;
        rec.messages.push_back(why + ": halving the previous step");
        continue;
      }
      if (!base.failed) {
        // Still jumping after the halvings: accept the trial as the new point.
      } else if (retreats < o_.max_retreats) {
        // Back to the last point that ran: explore afresh there, step within a smaller region.
        ++retreats;
        radius *= o_.retreat_radius;
        r = last_r;
        have_model_ = false;
        retreat_pending = true;
        StepRecord& prev = history_.back();
        prev.trials.insert(prev.trials.end(), rec.trials.begin(), rec.trials.end());
        prev.messages.insert(prev.messages.end(), rec.messages.begin(), rec.messages.end());
        prev.messages.push_back(why + " after " + std::to_string(backtracks) +
                                " halvings: back to this point, exploring afresh");
        backtracks = 0;
        --step;
        rec = StepRecord();
        continue;
      } else {
        rec.messages.push_back("trial at the current coefficients failed: " + base.failure);
        rec.r = r;
        rec.trials_so_far = next_trial_;
        history_.push_back(rec);
        finish(result, LearningStatus::BaseTrialFailed, rec.messages.back());
        break;
      }
    }
    rec.r = r;
    rec.p = base.p;
    rec.e = target_ - base.p;  // eq. (6)
    rec.scaled_error = rec.e.cwiseQuotient(scales_);
    rec.error_norm = rec.scaled_error.norm();
    if (retreat_pending) {
      // The point was measured before: its record is the previous one, replace it.
      retreat_pending = false;
      rec.messages = history_.back().messages;
      rec.trials = history_.back().trials;
      history_.pop_back();
      last_error = std::numeric_limits<double>::infinity();
    }
    if (o_.backtrack_on_increase && step > 0 && rec.error_norm >= last_error &&
        backtracks < o_.max_backtracks && rec.error_norm >= o_.tolerance) {
      // Reject the step. With Broyden the rejected trial still refines the model (secant
      // through the accepted point), and the step is re-solved within half the radius.
      ++backtracks;
      StepRecord& prev = history_.back();
      prev.messages.push_back(
          format("error rose (%.3g -> %.3g): step rejected, radius halved", last_error, rec.error_norm));
      prev.trials.push_back(base);
      const double rejected = 0.5 * last_dr.cwiseAbs().maxCoeff();
      if (o_.broyden && have_model_) {
        const Eigen::VectorXd anchor_r = model_r_, anchor_p = model_p_;
        broydenUpdate(r, base.p);
        model_r_ = anchor_r;
        model_p_ = anchor_p;
        if (!solveStep(prev, result, rejected)) break;
        last_dr = prev.delta_r;
      } else {
        last_dr *= 0.5;
        prev.delta_r = last_dr;
      }
      prev.trials_so_far = next_trial_;
      r = last_r + last_dr;
      rec = StepRecord();
      continue;
    }
    result.r = r;
    result.p = base.p;
    result.error_norm = rec.error_norm;
    result.steps = step;
    auto close = [&] {
      rec.trials_so_far = next_trial_;
      result.trials = next_trial_;
      history_.push_back(rec);
    };
    if (rec.error_norm < o_.tolerance) {
      close();
      finish(
          result, LearningStatus::Converged,
          format("converged after %.0f steps, %.0f trials (error %.3g)", step, next_trial_, rec.error_norm));
      break;
    }
    if (step >= o_.max_steps) {
      close();
      finish(result, LearningStatus::MaxSteps,
             format("not converged within %.0f steps (error %.3g)", step, rec.error_norm));
      break;
    }
    bool ok = true;
    double step_radius = radius;
    if (explore_now || rec.error_norm >= last_error) {
      if (!explore_now)
        rec.messages.push_back(
            format("error did not decrease (%.3g -> %.3g): re-exploring", last_error, rec.error_norm));
      if (!explore_now && o_.return_to_best) {
        // Within half the rejected step, so a smooth map does not repeat it.
        step_radius = 0.5 * last_dr.cwiseAbs().maxCoeff();
        if (radius > 0.0) step_radius = std::min(step_radius, radius);
        r = last_r;
        returnTo(rec, result, last_r, last_p);
      }
      std::vector<TrialRecord> pert = perturbations(step, r);  // independent: in parallel
      runTrials(pert);
      rec.trials.insert(rec.trials.end(), pert.begin(), pert.end());
      ok = explore(rec, pert, result);
      if (ok && o_.step_from_best) r = moveToBestTrial(rec, result);
    } else {
      broydenUpdate(r, base.p);
      rec.broyden_update = true;
    }
    ok = ok && solveStep(rec, result, step_radius);
    close();
    if (!ok) break;
    last_r = r;
    last_p = rec.p;
    last_dr = rec.delta_r;
    last_error = rec.error_norm;
    r = r + rec.delta_r;
    backtracks = 0;
    rec = StepRecord();
    ++step;
  }
  result.trials = next_trial_;
  result.history = std::move(history_);
  return result;
}

}  // namespace

NewtonRaphsonLearner::NewtonRaphsonLearner(LearnerOptions options) : options_(std::move(options)) {
  const auto& o = options_;
  auto bad = [](const std::string& field, const std::string& reason) {
    throw internalError(std::string(kField) + "." + field, reason);
  };
  if (!(o.alpha > 0.0) || !std::isfinite(o.alpha)) bad("alpha", "must be positive");
  if (o.max_steps < 0) bad("max_steps", "must not be negative");
  if (!(o.tolerance > 0.0)) bad("tolerance", "must be positive");
  if (!(o.max_condition > 1.0)) bad("max_condition", "must exceed 1");
  if (o.jobs < 1) bad("jobs", "must be at least 1");
  if (o.max_backtracks < 0) bad("max_backtracks", "must not be negative");
  if (o.exploration == Exploration::Rotated && o.model == GradientModel::Paper)
    bad("exploration", "rotated exploration needs the affine model");
  for (int i = 0; i < o.error_scales.size(); ++i)
    if (!(o.error_scales[i] > 0.0) || !std::isfinite(o.error_scales[i]))
      bad("error_scales", "entry " + std::to_string(i) + " must be positive and finite");
}

LearningResult NewtonRaphsonLearner::learn(const Eigen::VectorXd& r0, const Eigen::VectorXd& target,
                                           const TrialFunction& trial, const TrialProgress& progress) const {
  const auto& o = options_;
  auto bad = [](const std::string& field, const std::string& reason) {
    throw internalError(std::string(kField) + "." + field, reason);
  };
  const auto n = r0.size();
  if (n < 1) bad("initial coefficients", "empty");
  if (!r0.allFinite()) bad("initial coefficients", "not finite");
  if (target.size() < 1 || !target.allFinite()) bad("target", "empty or not finite");
  if (o.error_scales.size() && o.error_scales.size() != target.size())
    bad("error_scales", "has " + std::to_string(o.error_scales.size()) + " entries for " +
                            std::to_string(target.size()) + " performance indices");
  for (const auto* b : {&o.lower, &o.upper})
    if (b->size() && b->size() != n) bad("bounds", "size differs from the coefficient count");
  for (int j = 0; j < n; ++j) {
    if (o.lower.size() && r0[j] < o.lower[j]) bad("bounds", "initial coefficient below its bound");
    if (o.upper.size() && r0[j] > o.upper[j]) bad("bounds", "initial coefficient above its bound");
    if (o.lower.size() && o.upper.size() && o.upper[j] - o.lower[j] < o.alpha)
      bad("bounds", "coefficient " + std::to_string(j) + " range is narrower than alpha");
  }
  if (!trial) bad("trial", "no trial function");
  Run run(o, target, trial, progress);
  return run.learn(r0);
}

}  // namespace mloco::core
