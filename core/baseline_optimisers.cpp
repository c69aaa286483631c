#include "core/baseline_optimisers.hpp"

#include "core/check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/errors.hpp"
#include "core/thread_pool.hpp"

namespace mloco::core {
namespace {

/// Counts trials, tracks the best point and runs batches in parallel.
class Evaluator {
 public:
  Evaluator(const Eigen::VectorXd& target, const TrialFunction& trial, const BaselineOptions& o)
      : target_(target), trial_(trial), o_(o), pool_(o.jobs) {
    if (o.max_trials < 1) throw internalError("baseline.max_trials", "must be at least 1");
    if (!(o.tolerance > 0.0)) throw internalError("baseline.tolerance", "must be positive");
    if (o.error_scales.size() && o.error_scales.size() != target.size())
      throw internalError("baseline.error_scales", "size differs from the performance indices");
    scales_ = o.error_scales.size() ? o.error_scales : Eigen::VectorXd::Ones(target.size());
    result_.error_norm = std::numeric_limits<double>::infinity();
  }

  int remaining() const { return o_.max_trials - result_.trials; }
  bool done() const { return result_.converged || remaining() <= 0; }

  /// Scaled error norms of the points (inf for failed trials), at most remaining() of them;
  /// `scaled_errors` (if given) receives the scaled error vectors (empty for failed trials).
  std::vector<double> evaluate(int step, const std::vector<Eigen::VectorXd>& points,
                               std::vector<Eigen::VectorXd>* scaled_errors = nullptr) {
    const std::size_t count = std::min<std::size_t>(points.size(), std::max(0, remaining()));
    std::vector<double> errors(points.size(), std::numeric_limits<double>::infinity());
    std::vector<Eigen::VectorXd> vectors(points.size());
    const int first = result_.trials;
    pool_.run(count, [&](std::size_t i) {
      const TrialContext c{step, first + static_cast<int>(i),
                           i == 0 ? TrialKind::Base : TrialKind::Perturbation, -1};
      try {
        const Eigen::VectorXd p = trial_(points[i], c);
        if (p.size() != target_.size())
          throw internalError("performance", "trial returned " + std::to_string(p.size()) +
                                                 " indices, the target has " +
                                                 std::to_string(target_.size()));
        if (p.allFinite()) {
          vectors[i] = (target_ - p).cwiseQuotient(scales_);
          errors[i] = vectors[i].norm();
        }
      } catch (const TrialFailed&) {
      }
    });
    for (std::size_t i = 0; i < count; ++i) {
      ++result_.trials;
      if (errors[i] < result_.error_norm) {
        result_.error_norm = errors[i];
        result_.r = points[i];
      }
      result_.best_error.push_back(result_.error_norm);
      if (result_.error_norm < o_.tolerance) result_.converged = true;
    }
    if (scaled_errors) *scaled_errors = std::move(vectors);
    return errors;
  }

  BaselineResult finish(const std::string& name) {
    result_.message = name + (result_.converged ? " converged after " : " did not converge in ") +
                      std::to_string(result_.trials) + " trials (error " +
                      std::to_string(result_.error_norm) + ")";
    return result_;
  }

 private:
  const Eigen::VectorXd& target_;
  const TrialFunction& trial_;
  const BaselineOptions& o_;
  ThreadPool pool_;
  Eigen::VectorXd scales_;
  BaselineResult result_;
};

}  // namespace

BaselineResult finiteDifferenceDescent(const Eigen::VectorXd& r0, const Eigen::VectorXd& target,
                                       const TrialFunction& trial, const BaselineOptions& o) {
  if (!(o.alpha > 0.0)) throw internalError("baseline.alpha", "must be positive");
  Evaluator ev(target, trial, o);
  Eigen::VectorXd r = r0;
  std::vector<Eigen::VectorXd> e;
  double f = ev.evaluate(0, {r}, &e)[0];
  Eigen::VectorXd e_r = e[0];
  double rate = o.initial_rate;
  const int n = static_cast<int>(r.size());
  for (int step = 1; !ev.done() && std::isfinite(f); ++step) {
    std::vector<Eigen::VectorXd> probes(n, r);
    for (int j = 0; j < n; ++j) probes[j][j] += o.alpha;
    const auto fp = ev.evaluate(step, probes, &e);
    if (ev.done()) break;
    // Gradient of 0.5 |e|^2 is -J^T e, J from forward differences of the performance vector.
    Eigen::VectorXd g(n);
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(fp[j])) return ev.finish("finite-difference descent (a probe failed)");
      g[j] = -((e_r - e[j]) / o.alpha).dot(e_r);
    }
    if (g.norm() == 0.0) break;
    // Polyak step length 0.5 f^2 / |g|^2 (exact for a linear map with a root), backtracking.
    for (int tries = 0; tries < 20 && !ev.done(); ++tries) {
      const Eigen::VectorXd next = r - rate * (0.5 * f * f / g.squaredNorm()) * g;
      const double fn = ev.evaluate(step, {next}, &e)[0];
      if (fn < f) {
        r = next;
        f = fn;
        e_r = e[0];
        rate = std::min(2.0 * rate, 1.0);
        break;
      }
      rate *= 0.5;
    }
  }
  return ev.finish("finite-difference descent");
}

BaselineResult evolutionStrategy(const Eigen::VectorXd& r0, const Eigen::VectorXd& target,
                                 const TrialFunction& trial, const BaselineOptions& o) {
  if (o.mu < 1 || o.lambda < o.mu) throw internalError("baseline.mu", "need 1 <= mu <= lambda");
  if (!(o.sigma > 0.0)) throw internalError("baseline.sigma", "must be positive");
  Evaluator ev(target, trial, o);
  const int n = static_cast<int>(r0.size());
  const double tau = 1.0 / std::sqrt(2.0 * n);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal;
  Eigen::VectorXd mean = r0;
  double sigma = o.sigma;
  ev.evaluate(0, {mean});
  for (int generation = 1; !ev.done(); ++generation) {
    // Draw every offspring before evaluating, so the stream does not depend on jobs.
    std::vector<Eigen::VectorXd> points(o.lambda);
    std::vector<double> sigmas(o.lambda);
    for (int i = 0; i < o.lambda; ++i) {
      sigmas[i] = sigma * std::exp(tau * normal(rng));
      Eigen::VectorXd z(n);
      for (int j = 0; j < n; ++j) z[j] = normal(rng);
      points[i] = mean + sigmas[i] * z;
    }
    const auto errors = ev.evaluate(generation, points);
    std::vector<int> order(o.lambda);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return errors[a] < errors[b]; });
    if (!std::isfinite(errors[order[0]])) continue;  // a whole generation failed: resample
    Eigen::VectorXd next = Eigen::VectorXd::Zero(n);
    double log_sigma = 0.0;
    for (int k = 0; k < o.mu; ++k) {
      next += points[order[k]];
      log_sigma += std::log(sigmas[order[k]]);
    }
    mean = next / o.mu;
    sigma = std::exp(log_sigma / o.mu);
  }
  return ev.finish("evolution strategy");
}

}  // namespace mloco::core
